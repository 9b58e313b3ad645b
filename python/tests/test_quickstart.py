"""examples/python/quickstart.py runs headless with short horizons and writes its outputs."""

import os
import subprocess
import sys


def test_quickstart_runs_and_writes_its_figures_and_table(root, tmp_path):
    env = dict(os.environ, LACS_QUICKSTART_QUICK="1", LACS_QUICKSTART_OUT=str(tmp_path), MPLBACKEND="Agg")
    env.pop("DISPLAY", None)
    p = subprocess.run([sys.executable, str(root / "examples" / "python" / "quickstart.py")],
                       env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    for name in ["outputs.png", "sweep.png"]:
        data = (tmp_path / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000, name
    rows = (tmp_path / "sweep" / "results.csv").read_text().splitlines()
    assert rows[0] == "index,controller.gamma,controller.bandwidth_rad_s,status,rmsd_pct,max_abs_u"
    assert len(rows) == 1 + 4
    assert "critical delay" in p.stdout
