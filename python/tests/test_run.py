"""Runs: NumPy columns named and valued as the CLI's trajectory.csv, metrics as metrics.json."""

import csv
import threading
import time

import numpy as np
import pytest

import lacs
from conftest import read_json


def test_the_interface_others_rely_on():
    r = lacs.run(lacs.Scenario.preset("ch4-3d"))
    assert r.status == "completed"
    assert "rmsd_pct" in r.metrics
    assert r.reason and r.at_s is None


def test_columns_and_values_equal_the_cli_trajectory(tmp_path, run_cli):
    sc = lacs.Scenario.preset("ship-sine").with_(simulation__horizon_s=2.0)
    r = lacs.run(sc)
    run_cli("run", "ship-sine", "--set", "simulation.horizon_s=2.0", "--out", tmp_path / "o")
    with open(tmp_path / "o" / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert r.columns == header
    table = np.array([[float(x) for x in row] for row in body])
    for j, name in enumerate(header):
        assert r[name].dtype == np.float64
        np.testing.assert_array_equal(r[name], table[:, j], err_msg=name)
    np.testing.assert_array_equal(r.t, table[:, 0])
    cli_summary = read_json(tmp_path / "o" / "metrics.json")
    assert r.summary == cli_summary
    assert r.metrics == cli_summary["metrics"]
    assert r.integrator["rhs_evaluations"] == cli_summary["integrator"]["rhs_evaluations"]
    assert r.integrator["accepted_steps"] > 0 and "peak_history_steps" in r.integrator


def test_signal_blocks_and_pandas():
    r = lacs.run(lacs.Scenario.preset("ch4-3d"), horizon_s=1.0)
    n = len(r.t)
    assert r.t[-1] == pytest.approx(1.0)
    assert r.y.shape == (n, 3) and r.y_d.shape == (n, 3)
    np.testing.assert_array_equal(r.y[:, 1], r["y2"])
    assert r.u.shape[0] == n
    pd = pytest.importorskip("pandas")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == r.columns and len(df) == n


def test_a_divergence_is_a_result():
    sc = lacs.Scenario.preset("ch4-3d").with_(delay__input_s=0.08)
    assert sc.input_delay_s == 0.08
    r = lacs.run(sc)
    assert r.status == "diverged"
    assert r.at_s is not None and 0 < r.at_s < 20
    assert r.metrics["diverged_at_s"] == r.at_s
    assert r.t[-1] <= r.at_s + 1e-9


def test_the_gil_is_released_while_rust_runs():
    sc = lacs.Scenario.preset("ship-sine").with_(simulation__horizon_s=10.0)
    box = {}
    worker = threading.Thread(target=lambda: box.setdefault("r", lacs.run(sc)))
    ticks = 0
    start = time.perf_counter()
    worker.start()
    while worker.is_alive():
        ticks += 1
        time.sleep(0)
    elapsed = time.perf_counter() - start
    worker.join()
    assert box["r"].status == "completed"
    # with the GIL held by the run this loop could not advance until the run returned
    assert elapsed > 0.05 and ticks > 100, (ticks, elapsed)
