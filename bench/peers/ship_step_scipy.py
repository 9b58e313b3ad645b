"""The ship-step closed loop (Sec 2.5.3, Fig 2.4) in Python: SciPy's RK45 on Pinocchio's `aba`.

    python3 bench/peers/ship_step_scipy.py [--alpha 1] [--horizon 20] [--compare trajectory.csv]

The same loop as `lacs run ship-step --set reference.alpha=ALPHA --horizon H` (the preset
crates/scenario/presets/ship-step.toml): the ship-mounted arm of SPEC 2.1 with the sea forces
(2.92)–(2.93) (springs K, dampers C, D_uu(t) on φ_b, x_b, z_b, and the buoyancy that makes
z_b = 0 the floating equilibrium), driven by the filtered adaptive controller (2.72)–(2.75):

    r   = q̇_a + λ (q_a − q_d),           q_d = α (1, 1, 1), λ = 2
    r̂'  = A_m r + A_sp (r̂ − r) + u + θ̂ m + σ̂,        A_m = −diag(30, 20, 15), A_sp = −0.1√Γ I
    θ̂'  = Γ Proj(θ̂, −BᵀP r̃ m; θ_b, ε),  σ̂' = Γ Proj(σ̂, −BᵀP r̃; σ_b, ε),  P = −(2 A_sp)⁻¹
    x_f' = −k x_f − (θ̂ m + σ̂),   u = k x_f,        Γ = 1e6, θ_b = σ_b = 100, ε = 0.1, k = 10

with m the running maximum ‖r_t‖∞, raised only after accepted steps (every stage uses
max(m, ‖r‖∞)), as in crates/sim/src/closed_loop.rs. Integrated by `scipy.integrate.RK45` step by
step (rtol 1e-6, atol 1e-8, max_step 5 ms as in the preset). Prints one JSON object with the CPU
and wall seconds of the whole process, the step and evaluation counts, the state at a few
times, and (with --compare, the trajectory.csv of the lacs run) the largest differences of
q1, q2, q3 and φ_b from ours at those times.
"""

import argparse
import csv
import json
import resource
import sys
import time

import numpy as np

T_START_CPU = time.process_time()
T_START_WALL = time.perf_counter()

import pinocchio as pin  # noqa: E402
from scipy.integrate import RK45  # noqa: E402

from ship_arm_model import G, PLANT_TO_TREE, ship_arm  # noqa: E402

# sea (Sec 2.5.1, `ShipParams::sec_2_5`)
K_PHI, K_X, K_Z = 1e7, 3e5, 3e5
C_PHI, C_X, C_Z = 1e8, 2e5, 2e5
W_SEA = 0.5
# controller (the preset)
GAMMA = 1e6
A_M = np.array([-30.0, -20.0, -15.0])
A_SP = -0.1 * np.sqrt(GAMMA)
P_LYAP = -1.0 / (2.0 * A_SP)  # A_spᵀP + P A_sp = −I with A_sp scalar × I
THETA_B = SIGMA_B = 100.0
EPS = 0.1
K_F = 10.0
LAMBDA = 2.0
SAMPLE_TIMES = [0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0]


def proj(x, y, bound, eps):
    """Proj(x, y; x_b, ε) of (2.33) (crates/control/src/projection.rs)."""
    s2 = x @ x
    yx = x @ y
    inner = bound - eps
    f = (s2 - inner * inner) / (2.0 * eps * bound - eps * eps)
    if f > 0.0 and yx > 0.0:
        return y - (f * yx / s2) * x
    return y


class Loop:
    """State [q (plant order, 6) | q̇ (6) | r̂ (3) | θ̂ (3) | σ̂ (3) | x_f (3)]; m kept aside."""

    def __init__(self, alpha):
        self.model = ship_arm()
        self.data = self.model.createData()
        self.q_d = alpha * np.ones(3)
        self.buoyancy = sum(i.mass for i in self.model.inertias) * G
        self.m = 0.0
        self.nfev = 0
        self.tree = np.array(PLANT_TO_TREE)
        self.qt = np.zeros(6)
        self.vt = np.zeros(6)
        self.taut = np.zeros(6)

    def r_of(self, x):
        return x[6:9] + LAMBDA * (x[0:3] - self.q_d)

    def x0(self):
        x = np.zeros(24)
        r = self.r_of(x)
        x[12:15] = r  # r̂(0) = r(0)
        self.m = np.max(np.abs(r))
        return x

    def rhs(self, t, x):
        self.nfev += 1
        q, qd = x[0:6], x[6:12]
        r_hat, theta, sigma, xf = x[12:15], x[15:18], x[18:21], x[21:24]
        r = self.r_of(x)
        m = max(self.m, np.max(np.abs(r)))
        u = K_F * xf
        # plant: tree order, joint torques + platform forces
        qt, vt, taut = self.qt, self.vt, self.taut
        qt[self.tree] = q
        vt[self.tree] = qd
        s, c = np.sin(W_SEA * t), np.cos(W_SEA * t)
        taut[4], taut[5], taut[3] = u  # q1, q2, q3
        taut[2] = -K_PHI * qt[2] - C_PHI * vt[2] + 3e7 * s
        taut[0] = -K_X * qt[0] - C_X * vt[0] + 3e5 * s
        taut[1] = -K_Z * qt[1] - C_Z * vt[1] - 3e5 * c + self.buoyancy
        qdd_t = pin.aba(self.model, self.data, qt, vt, taut)
        dx = np.empty(24)
        dx[0:6] = qd
        dx[6:12] = qdd_t[self.tree]
        # controller
        r_tilde = r_hat - r
        dx[12:15] = A_M * r + A_SP * r_tilde + u + theta * m + sigma
        g = P_LYAP * r_tilde
        dx[15:18] = GAMMA * proj(theta, -g * m, THETA_B, EPS)
        dx[18:21] = GAMMA * proj(sigma, -g, SIGMA_B, EPS)
        dx[21:24] = -K_F * xf - (theta * m + sigma)
        return dx


def read_ours(path):
    """Columns t_s, x_q1_rad, x_q2_rad, x_q3_rad, x_phi_b_rad of a lacs trajectory.csv."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        cols = ["x_q1_rad", "x_q2_rad", "x_q3_rad", "x_phi_b_rad"]
        t = np.array([float(r["t_s"]) for r in rows])
        y = np.array([[float(r[c]) for c in cols] for r in rows])
    except (OSError, KeyError, ValueError) as e:
        print(f"ship_step_scipy.py: {path}: {e}", file=sys.stderr)
        sys.exit(2)
    return t, y


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--alpha", type=float, default=1.0)
    ap.add_argument("--horizon", type=float, default=20.0)
    ap.add_argument("--compare", help="trajectory.csv of `lacs run ship-step` with the same alpha and horizon")
    a = ap.parse_args()
    if not (a.horizon > 0 and np.isfinite(a.horizon) and np.isfinite(a.alpha)):
        print("ship_step_scipy.py: --horizon must be positive and --alpha finite", file=sys.stderr)
        sys.exit(2)
    loop = Loop(a.alpha)
    solver = RK45(loop.rhs, 0.0, loop.x0(), a.horizon, rtol=1e-6, atol=1e-8, max_step=0.005)
    samples = [t for t in SAMPLE_TIMES if t <= a.horizon]
    at = {}
    steps = 0
    status = "reached the horizon"
    while solver.status == "running":
        t_prev = solver.t
        solver.step()
        steps += 1
        if solver.status == "failed":
            status = "step size too small"
            break
        # raise the running maximum after the accepted step
        loop.m = max(loop.m, np.max(np.abs(loop.r_of(solver.y))))
        pending = [t for t in samples if t_prev < t <= solver.t and t not in at]
        if pending:
            dense = solver.dense_output()
            for t in pending:
                at[t] = dense(t)
        if np.max(np.abs(solver.y[0:3])) > 10.0:
            status = "diverged"
            break
    ru = resource.getrusage(resource.RUSAGE_SELF)
    out = {
        "peer": f"scipy RK45 + pinocchio {pin.__version__} aba",
        "status": status,
        "cpu_s": time.process_time() - T_START_CPU,
        "user_s": ru.ru_utime,
        "sys_s": ru.ru_stime,
        "wall_s": time.perf_counter() - T_START_WALL,
        "steps": steps,
        "rhs_evaluations": loop.nfev,
        "samples": {f"{t:g}": at[t][[0, 1, 2, 3]].tolist() for t in samples if t in at},
    }
    if a.compare:
        t_ours, y_ours = read_ours(a.compare)
        diffs = []
        for t in samples:
            if t not in at:
                continue
            ours = np.array([np.interp(t, t_ours, y_ours[:, k]) for k in range(4)])
            diffs.append(np.abs(ours - at[t][[0, 1, 2, 3]]))
        d = np.max(np.array(diffs), axis=0)
        out["max_abs_diff_from_ours_rad"] = {
            "q1": d[0], "q2": d[1], "q3": d[2], "phi_b": d[3]
        }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
