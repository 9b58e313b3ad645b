"""Python call overhead on a 20 s ship-sine run, and a Dask sweep on 1 against 2 workers.

    python python/bench/overhead.py [--cli target/release/lacs] [--points 40]

Overhead, in the call: each `lacs.run` call's wall time against the Rust run's own wall time
measured inside the same call (the difference is argument/result conversion), median of the
per-call percentages. Overhead against the CLI: the median of `lacs.run(sc)` from Python (result arrays and metrics included) against
the median wall time per simulation of the same run inside the CLI (a one-point `lacs sweep` on
one thread, which reports it in timing.json, with no Python anywhere). Speed-up: a sweep of
`--points` simulations of ship-sine (5 s horizon) on a LocalCluster of 1 and of 2 worker
processes (one thread each); both tables must be identical.
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import lacs


def median_time(f, n):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), ts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default="target/release/lacs")
    ap.add_argument("--points", type=int, default=40)
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args()

    sc = lacs.Scenario.preset("ship-sine")
    assert sc["simulation.horizon_s"] == 20.0
    py_med, py_all = median_time(lambda: lacs.run(sc), a.repeats)
    # the same calls, each split into its Rust run and the Python around it
    calls = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        r = lacs.run(sc)
        calls.append((time.perf_counter() - t0, r.rust_wall_s))
    per_call = sorted(100 * (total - inner) / inner for total, inner in calls)
    print(json.dumps({"in_call_overhead_pct_median": statistics.median(per_call),
                      "in_call_overhead_pct": per_call,
                      "in_call_python_s": [total - inner for total, inner in calls]}, indent=1))

    # the same simulation inside Rust: a one-point sweep of the CLI on one thread reports its
    # wall time per simulation in timing.json (no Python anywhere)
    rust = []
    for _ in range(a.repeats):
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([a.cli, "sweep", "ship-sine", "--param", "controller.gamma=1e6",
                            "--metric", "rmsd", "--out", d, "--quiet"], check=True,
                           capture_output=True, env=dict(os.environ, RAYON_NUM_THREADS="1"))
            with open(os.path.join(d, "timing.json")) as f:
                rust.append(json.load(f)["wall_s_per_simulation"])
    rust_med = statistics.median(rust)
    print(json.dumps({
        "python_run_median_s": py_med, "python_runs_s": py_all,
        "rust_run_median_s": rust_med, "rust_runs_s": rust,
        "overhead_pct": 100 * (py_med - rust_med) / rust_med,
    }, indent=1))

    from distributed import Client, LocalCluster

    n_g = a.points // 4
    grid = {"controller.gamma": [float(10 ** (4 + 3 * i / (n_g - 1))) for i in range(n_g)],
            "controller.bandwidth_rad_s": [5, 10, 20, 40]}
    short = sc.with_(simulation__horizon_s=5.0)
    walls = {}
    tables = {}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=":0") as cluster, Client(cluster) as client:
            ex = client.get_executor()
            lacs.sweep(short, {"controller.gamma": [1e5]}, "rmsd", executor=ex)  # warm the workers
            t0 = time.perf_counter()
            tables[workers] = lacs.sweep(short, grid, "rmsd", executor=ex)
            walls[workers] = time.perf_counter() - t0
    assert tables[1].csv == tables[2].csv
    print(json.dumps({"simulations": tables[1].simulations, "wall_1_worker_s": walls[1],
                      "wall_2_workers_s": walls[2], "speedup": walls[1] / walls[2]}, indent=1))


if __name__ == "__main__":
    main()
