"""Forward dynamics of the 6-DOF ship arm with Pinocchio's `aba`, timed per call.

    python3 bench/peers/aba_pinocchio.py [--calls N] [--reps R] [--ours QDD_JSON]

The state is the one of `cargo bench -p lacs-multibody --bench dynamics`
(forward_dynamics_ship_arm_6dof) and of `cargo run --release -p lacs-multibody --example
aba_timing`, in tree order [x_b, z_b, φ_b, q3, q1, q2]. Each repetition times N calls of
`pin.aba(model, data, q, v, tau)` from Python (so the binding's call overhead is included; the
cost of an empty Python call through the same binding, `pin.neutral(model)`, is reported
beside it). Prints one JSON object: per-call CPU and wall ns of every repetition, their medians,
q̈, and (with --ours, the JSON of the Rust example) the largest difference from our q̈.
"""

import argparse
import json
import sys
import time

import numpy as np
import pinocchio as pin

from ship_arm_model import ship_arm

Q = np.array([0.3, -0.2, 0.4, 0.5, 0.6, -0.7])
QD = np.array([0.1, 0.2, -0.3, 0.4, -0.5, 0.6])
TAU = np.array([1.0, -2.0, 3.0, 0.5, -0.5, 0.25])


def per_call(fn, calls):
    c0, w0 = time.process_time(), time.perf_counter()
    for _ in range(calls):
        fn()
    return (
        1e9 * (time.process_time() - c0) / calls,
        1e9 * (time.perf_counter() - w0) / calls,
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=200_000)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--ours", help="JSON written by the aba_timing example (its qdd is compared)")
    a = ap.parse_args()
    if a.calls < 1 or a.reps < 1:
        print("aba_pinocchio.py: --calls and --reps must be at least 1", file=sys.stderr)
        sys.exit(2)
    model = ship_arm()
    data = model.createData()
    qdd = pin.aba(model, data, Q, QD, TAU).copy()
    cpu, wall, floor = [], [], []
    for _ in range(a.reps):
        c, w = per_call(lambda: pin.aba(model, data, Q, QD, TAU), a.calls)
        cpu.append(c)
        wall.append(w)
        floor.append(per_call(lambda: pin.neutral(model), a.calls)[0])
    out = {
        "peer": f"pinocchio {pin.__version__} aba",
        "calls_per_rep": a.calls,
        "cpu_ns": cpu,
        "wall_ns": wall,
        "median_cpu_ns": float(np.median(cpu)),
        "median_wall_ns": float(np.median(wall)),
        "median_binding_call_cpu_ns": float(np.median(floor)),
        "qdd": qdd.tolist(),
    }
    if a.ours:
        try:
            with open(a.ours) as f:
                ours = np.array(json.load(f)["qdd"])
        except (OSError, KeyError, ValueError) as e:
            print(f"aba_pinocchio.py: {a.ours}: {e}", file=sys.stderr)
            sys.exit(2)
        out["max_abs_diff_from_ours"] = float(np.max(np.abs(ours - qdd)))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
