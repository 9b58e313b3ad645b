"""`lacs run --format mat`: MATLAB's trajectory.mat reads back with scipy equal to trajectory.csv."""

import csv

import numpy as np
import pytest


def _csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


@pytest.mark.parametrize(
    "scenario, args",
    [
        ("ship-sine", ["--horizon", "2"]),
        # a divergence: the table ends at the stop, and the exit code says so
        ("ch4-3d", ["--input-delay", "0.08", "--horizon", "3"]),
        ("net-sync", ["--horizon", "0.3"]),
    ],
)
def test_mat_file_equals_the_csv(tmp_path, run_cli, scenario, args):
    scipy_io = pytest.importorskip("scipy.io")
    out = tmp_path / "o"
    run_cli("run", scenario, *args, "--format", "mat", "--out", out, ok_codes=(0, 1))
    header, table = _csv(out / "trajectory.csv")
    mat = scipy_io.loadmat(out / "trajectory.mat")
    assert mat["__header__"].startswith(b"MATLAB 5.0 MAT-file")
    names = [k for k in mat if not k.startswith("__")]
    assert names == header
    for j, name in enumerate(header):
        assert mat[name].dtype == np.float64
        assert mat[name].shape == (table.shape[0], 1), name
        np.testing.assert_array_equal(mat[name][:, 0], table[:, j], err_msg=name)


def test_csv_is_the_default_format(tmp_path, run_cli):
    out = tmp_path / "o"
    run_cli("run", "ch4-3d", "--horizon", "0.5", "--out", out)
    assert (out / "trajectory.csv").is_file()
    assert not (out / "trajectory.mat").exists()
