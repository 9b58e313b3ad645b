"""The opt-in peer timing scripts (bench/peers) at least parse: the Python files compile and
run.sh passes `bash -n`. They are not run here (they install and time Pinocchio, SciPy and
DDE-BIFTOOL under Octave; see docs/performance.md)."""

import pathlib
import py_compile
import shutil
import subprocess

import pytest

PEERS = pathlib.Path(__file__).resolve().parents[2] / "bench" / "peers"


def test_the_peer_python_scripts_compile(tmp_path):
    files = sorted(PEERS.glob("*.py"))
    assert {f.name for f in files} >= {
        "aba_pinocchio.py",
        "ship_step_scipy.py",
        "ship_arm_model.py",
        "table.py",
    }
    for f in files:
        py_compile.compile(str(f), cfile=str(tmp_path / (f.name + "c")), doraise=True)


@pytest.mark.skipif(shutil.which("bash") is None, reason="no bash")
def test_the_peer_driver_parses_and_refuses_unknown_arguments():
    run = PEERS / "run.sh"
    assert subprocess.run(["bash", "-n", str(run)]).returncode == 0
    bad = subprocess.run(["bash", str(run), "--no-such-flag"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--no-such-flag" in bad.stderr
