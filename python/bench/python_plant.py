"""Cost of a plant written in Python against the same plant written as equations.

    python python/bench/python_plant.py [--repeats 5] [--horizon 20]

The plant: the Chapter 4 3-D example (4.102) of `examples/ch4-3d-state-space.toml`, once as
the file's `model = "state-space"` equations and once as a Python function
`f(t, x, u)` (plain `math`, no NumPy arithmetic) through `lacs.Plant.from_callable`. Each is run
`--repeats` times over `--horizon` s; the Rust run's own wall time (`rust_wall_s`) is divided
by the right-hand-side evaluations of the run. Reported: the median time per evaluation of
each, and the extra cost of one Python evaluation (Python minus equations, per evaluation).
"""

import argparse
import json
import math
import os
import pathlib
import statistics

import numpy as np

import lacs

ROOT = pathlib.Path(__file__).resolve().parents[2]
W = [[1.8, 0.3, 0.5], [0.3, 0.6, 0.2], [0.5, 0.2, 1.2]]


def ch4_3d(t, x, u):
    """ẋ of (4.102) with the printed A(t), as in examples/ch4-3d-state-space.toml."""
    r1, r2, r3 = x
    u1, u2, u3 = u
    return [
        math.sin(t) * r1 + W[0][0] * u1 + W[0][1] * u2 + W[0][2] * u3 + r1 * r1 + r2 * r2 + r3 * r3
        + math.sin(r1) * r1 * r2 + r3,
        math.cos(t) * r2 + W[1][0] * u1 + W[1][1] * u2 + W[1][2] * u3 + r3 * r3 + r1 * r2 + 1
        - math.exp(-3 * t),
        math.cos(2 * t) * r3 + W[2][0] * u1 + W[2][1] * u2 + W[2][2] * u3 + r2**3
        + 0.1 * r3 * math.cos(2 * t),
    ]


def per_eval(sc, repeats):
    costs, evals = [], None
    for _ in range(repeats):
        r = lacs.run(sc)
        assert r.status == "completed", r.reason
        evals = r.integrator["rhs_evaluations"]
        costs.append(r.rust_wall_s / evals)
    return statistics.median(costs), evals, r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--horizon", type=float, default=20.0)
    a = ap.parse_args()
    base = lacs.Scenario.from_toml(str(ROOT / "examples" / "ch4-3d-state-space.toml")).with_(
        simulation__horizon_s=a.horizon
    )
    plant = lacs.Plant.from_callable(ch4_3d, 3, 3, state_names=["r1", "r2", "r3"],
                                     output_matrix=np.eye(3), input_matrix=np.eye(3))
    py_sc = base.with_plant(plant, [0.0, 0.0, 0.0])
    load_before = os.getloadavg()
    eq, eq_evals, eq_run = per_eval(base, a.repeats)
    py, py_evals, py_run = per_eval(py_sc, a.repeats)
    print(json.dumps({
        "cores": os.cpu_count(),
        "load_average_before": load_before,
        "load_average_after": os.getloadavg(),
        "horizon_s": a.horizon,
        "rhs_evaluations": {"equations": eq_evals, "python": py_evals},
        "equations_us_per_evaluation": 1e6 * eq,
        "python_us_per_evaluation": 1e6 * py,
        "python_extra_us_per_evaluation": 1e6 * (py - eq),
        "slowdown": py / eq,
        "max_abs_y_difference": float(np.max(np.abs(py_run.y - eq_run.y))),
    }, indent=1))


if __name__ == "__main__":
    main()
