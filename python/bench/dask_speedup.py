"""Speed-up of a Dask sweep on 2 worker processes against 1, in wall time and in CPU time.

    python python/bench/dask_speedup.py [--points 40] [--chunk 2] [--repeats 3] [--horizon 5]

The sweep: `--points` simulations of ship-sine (Γ log-spaced over 1e4..1e7 × k ∈ {5, 10, 20,
40} rad/s, `--horizon` s each) through `lacs.sweep(..., executor=client.get_executor())` on a
`LocalCluster` of 1 and of 2 worker processes with one thread each (and one Rust thread each:
`RAYON_NUM_THREADS=1` is set before the workers start), `--chunk` points per task so that the
scheduler's cost per task is small against the simulations in it. Every configuration runs
`--repeats` times; the best wall time counts (the least disturbed by other work on the machine).

Reported:
- wall speed-up: best 1-worker wall time / best 2-worker wall time;
- CPU speed-up: the 1-worker run's CPU time over the busiest worker's CPU time in the
  2-worker run (each task's `time.process_time()` difference, summed per worker) — the speed-up
  two otherwise idle cores would give, whatever else the machine is running; and the balance
  figure of the 2-worker run alone (its total CPU time over its busiest worker's), which does
  not depend on the CPU time per simulation changing between runs;
- per worker, the CPU share it got (CPU time / wall time of its tasks): 1.0 means a core to
  itself, less means other processes took part of it;
- the load average before and after, and the core count.

The tables of every run are checked to be byte-identical.
"""

import argparse
import json
import os
import time
import uuid

import lacs


def _timed(nonce, fn, *args):
    """Runs one task on a worker and reports its wall and CPU time and the worker's pid;
    ``nonce`` makes every submission a new task (Dask would reuse an identical task's result)."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn(*args)
    return out, time.perf_counter() - w0, time.process_time() - c0, os.getpid()


class _Timed:
    """A future whose result is the task's own; its timing goes to `log`."""

    def __init__(self, fut, log):
        self._fut, self._log = fut, log

    def result(self, timeout=None):
        out, wall, cpu, pid = self._fut.result(timeout)
        self._log.append((pid, wall, cpu))
        return out


class TimedExecutor:
    """An executor wrapper that times every task inside the worker."""

    def __init__(self, inner):
        self.inner, self.log = inner, []

    def submit(self, fn, *args):
        return _Timed(self.inner.submit(_timed, uuid.uuid4().hex, fn, *args), self.log)


def one_run(client, sc, grid, chunk):
    ex = TimedExecutor(client.get_executor())
    t0 = time.perf_counter()
    table = lacs.sweep(sc, grid, "rmsd", executor=ex, chunk_size=chunk)
    wall = time.perf_counter() - t0
    per_worker = {}
    for pid, w, c in ex.log:
        pw = per_worker.setdefault(pid, {"tasks": 0, "wall_s": 0.0, "cpu_s": 0.0})
        pw["tasks"] += 1
        pw["wall_s"] += w
        pw["cpu_s"] += c
    for pw in per_worker.values():
        pw["cpu_share"] = pw["cpu_s"] / pw["wall_s"] if pw["wall_s"] > 0 else None
    return table, wall, per_worker


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=40)
    ap.add_argument("--chunk", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--horizon", type=float, default=5.0)
    a = ap.parse_args()
    os.environ["RAYON_NUM_THREADS"] = "1"
    from distributed import Client, LocalCluster

    n_g = max(a.points // 4, 2)
    grid = {"controller.gamma": [float(10 ** (4 + 3 * i / (n_g - 1))) for i in range(n_g)],
            "controller.bandwidth_rad_s": [5, 10, 20, 40]}
    sc = lacs.Scenario.preset("ship-sine").with_(simulation__horizon_s=a.horizon)
    load_before = os.getloadavg()
    results = {}
    csv = None
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=":0") as cluster, Client(cluster) as client:
            lacs.sweep(sc, {"controller.gamma": [1e5]}, "rmsd",
                       executor=client.get_executor())  # import lacs in the workers
            runs = []
            for _ in range(a.repeats):
                table, wall, per_worker = one_run(client, sc, grid, a.chunk)
                if csv is None:
                    csv = table.csv
                assert table.csv == csv, "tables differ between runs"
                cpu_total = sum(p["cpu_s"] for p in per_worker.values())
                cpu_busiest = max(p["cpu_s"] for p in per_worker.values())
                runs.append({"wall_s": wall, "cpu_total_s": cpu_total,
                             "cpu_busiest_worker_s": cpu_busiest,
                             "workers": list(per_worker.values())})
            results[workers] = {"simulations": table.simulations, "runs": runs,
                                "best_wall_s": min(r["wall_s"] for r in runs)}
    load_after = os.getloadavg()
    one, two = results[1], results[2]
    cpu_serial = min(r["cpu_total_s"] for r in one["runs"])
    cpu_critical = min(r["cpu_busiest_worker_s"] for r in two["runs"])
    balance = max(r["cpu_total_s"] / r["cpu_busiest_worker_s"] for r in two["runs"])
    print(json.dumps({
        "cores": os.cpu_count(),
        "load_average_before": load_before,
        "load_average_after": load_after,
        "simulations": one["simulations"],
        "tasks": -(-one["simulations"] // a.chunk),
        "chunk": a.chunk,
        "wall_1_worker_s": one["best_wall_s"],
        "wall_2_workers_s": two["best_wall_s"],
        "wall_speedup": one["best_wall_s"] / two["best_wall_s"],
        "cpu_1_worker_s": cpu_serial,
        "cpu_busiest_of_2_workers_s": cpu_critical,
        "cpu_speedup": cpu_serial / cpu_critical,
        "cpu_balance_speedup_2_workers": balance,
        "details": results,
    }, indent=1))


if __name__ == "__main__":
    main()
