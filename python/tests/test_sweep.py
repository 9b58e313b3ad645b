"""Sweeps: byte-identical to `lacs sweep` whatever runs the points (Rust threads, any executor)."""

import concurrent.futures as cf

import numpy as np
import pytest

import lacs

GRID = ["gamma=1e3..1e5:log:3", "bandwidth=10,20"]
CLI_GRID = ["--param", GRID[0], "--param", GRID[1]]


def cli_sweep(run_cli, tmp_path, name, *args):
    out = tmp_path / name
    run_cli("sweep", *args, "--out", out, "--quiet")
    return (out / "results.csv").read_text(), (out / "results.json").read_text()


def test_rust_pool_sweep_equals_the_cli_byte_for_byte(run_cli, tmp_path):
    sc = lacs.Scenario.preset("ch4-3d").with_(controller__variant="model-reference")
    r = lacs.sweep(sc, GRID, ["final-error", "max-u"], horizon=2.0)
    csv, js = cli_sweep(run_cli, tmp_path, "cli", "ch4-3d", *CLI_GRID, "--metric", "final-error",
                        "--metric", "max-u", "--set", "controller.variant=model-reference",
                        "--horizon", "2.0")
    assert r.csv == csv
    assert r.json == js
    assert r.spec["base_overrides"] == ["controller.variant=model-reference"]
    assert r.columns == ["index", "controller.gamma", "controller.bandwidth_rad_s", "status",
                         "max_abs_final_error", "max_abs_u"]
    assert [row["index"] for row in r.rows] == list(range(6))
    assert len(r) == 6 and r.simulations == 6
    np.testing.assert_array_equal(r["controller.gamma"], [1e3, 1e3, 1e4, 1e4, 1e5, 1e5])


@pytest.mark.parametrize("make", [lambda: cf.ThreadPoolExecutor(3), lambda: cf.ProcessPoolExecutor(2)])
def test_any_executor_gives_the_same_table(make):
    sc = lacs.Scenario.preset("ch4-3d")
    ref = lacs.sweep(sc, GRID, "rmsd", horizon=1.0)
    with make() as ex:
        one = lacs.sweep(sc, {"gamma": "1e3..1e5:log:3", "bandwidth": [10, 20]}, "rmsd",
                         executor=ex, horizon=1.0)
        chunked = lacs.sweep(sc, GRID, "rmsd", executor=ex, horizon=1.0, chunk_size=4)
    assert one.csv == ref.csv and one.json == ref.json
    assert chunked.csv == ref.csv and chunked.json == ref.json


def test_numpy_values_are_written_as_the_cli_writes_ranges():
    sc = lacs.Scenario.preset("ch4-3d")
    a = lacs.sweep(sc, {"gamma": np.array([1e3, 1e-5 * 1e9])}, "max-u", horizon=0.5)
    b = lacs.sweep(sc, ["gamma=1000.0,10000.0"], "max-u", horizon=0.5)
    assert a.csv == b.csv


def test_sweep_to_pandas_and_write(tmp_path):
    pd = pytest.importorskip("pandas")
    r = lacs.sweep(lacs.Scenario.preset("ch4-3d"), ["gamma=1e3,1e4"], "max-u", horizon=0.5)
    df = r.to_pandas()
    assert list(df.columns) == r.columns and len(df) == 2
    r.write(tmp_path / "w")
    assert (tmp_path / "w" / "results.csv").read_text() == r.csv


def test_bad_sweeps_raise():
    sc = lacs.Scenario.preset("ch4-3d")
    with pytest.raises(lacs.AnalysisError, match="unknown metric"):
        lacs.sweep(sc, GRID, "rms")
    with pytest.raises(lacs.AnalysisError, match="both set and swept"):
        lacs.sweep(sc.with_(controller__gamma=1e4), GRID, "rmsd")
    with pytest.raises(lacs.AnalysisError):
        lacs.sweep(sc, ["controller.gamma=-5,1"], "rmsd")


def test_continuation_sweep_equals_the_cli_on_any_executor(run_cli, tmp_path):
    grid = ["bandwidth=10,20", "gamma=1e3..1e5:log:4"]
    opts = dict(max_delay=0.2, scan=10, tol=1e-3, horizon=5.0)
    sc = lacs.Scenario.preset("ch4-3d")
    pooled = lacs.sweep(sc, grid, "critical-delay", continuation=True, **opts)
    with cf.ThreadPoolExecutor(2) as ex:
        shipped = lacs.sweep(sc, grid, "critical-delay", executor=ex, continuation=True, **opts)
    csv, js = cli_sweep(run_cli, tmp_path, "cli", "ch4-3d", "--param", grid[0], "--param", grid[1],
                        "--max-delay", "0.2", "--scan", "10", "--tol", "1e-3", "--horizon", "5",
                        "--continuation")
    assert pooled.csv == csv and pooled.json == js
    assert shipped.csv == csv and shipped.json == js
    # only each chain's first point scanned
    assert [row["non_monotone"] is None for row in pooled.rows] == [False, True, True, True] * 2
    scanned = lacs.sweep(sc, grid, "critical-delay", **opts)
    assert pooled.simulations < scanned.simulations
