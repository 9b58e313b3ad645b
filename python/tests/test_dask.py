"""A real dask.distributed LocalCluster (2 worker processes) computes the same bytes as `lacs sweep`."""

import logging

import pytest

import lacs

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.ERROR)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_sweep_equals_the_cli_byte_for_byte(client, run_cli, tmp_path):
    assert len(client.scheduler_info()["workers"]) == 2
    grid = ["gamma=1e4..1e6:log:3", "bandwidth=10,30"]
    sc = lacs.Scenario.preset("ch4-3d")
    r = lacs.sweep(sc, grid, ["critical-delay", "rmsd"], executor=client.get_executor(),
                   bound=100, max_delay=0.2, scan=8, tol=5e-3, horizon=4.0)
    out = tmp_path / "cli"
    run_cli("sweep", "ch4-3d", "--param", grid[0], "--param", grid[1], "--metric", "critical-delay",
            "--metric", "rmsd", "--bound", "100", "--max-delay", "0.2", "--scan", "8", "--tol",
            "5e-3", "--horizon", "4.0", "--out", out, "--quiet")
    assert r.csv.encode() == (out / "results.csv").read_bytes()
    assert r.json.encode() == (out / "results.json").read_bytes()
    d = r["critical_delay_s"]
    assert len(d) == 6 and (d > 0).all() and (d < 0.2).all()
    # the points really ran on the workers: each worker process reports its own pid
    import os

    pids = set(client.run(os.getpid).values())
    assert len(pids) == 2 and os.getpid() not in pids


def test_dask_and_the_rust_pool_agree_on_a_preset_with_overrides(client):
    sc = lacs.Scenario.preset("ship-sine").with_(simulation__horizon_s=1.0)
    grid = {"controller.gamma": [1e5, 1e6], "plant.arm.m_e": [0.5, 1.0, 2.0]}
    a = lacs.sweep(sc, grid, ["rmsd", "max-u"], executor=client.get_executor())
    b = lacs.sweep(sc, grid, ["rmsd", "max-u"])
    assert a.csv == b.csv and a.json == b.json
    assert len(set(a["max_abs_u"])) == 6
