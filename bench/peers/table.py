"""Times each workload of docs/performance.md's peer table, peer and ours back to back.

Called by bench/peers/run.sh (which checks the tools and builds ours); see there. Each
repetition runs the peer and ours in turn (alternating which goes first), records CPU time
(user + sys) and wall time, and the load average before and after; the table holds medians.
Writes OUT/results.json and OUT/table.md and prints the table.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def run(cmd, env=None, cwd=None):
    """Runs cmd; returns (stdout, cpu_s of the child (user + sys), wall_s)."""
    w0 = time.perf_counter()
    p = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, cwd=cwd, text=True
    )
    out, err = [], []
    # read both pipes without deadlock, then reap with wait4 for the child's own rusage
    t = threading.Thread(target=lambda: err.append(p.stderr.read()))
    t.start()
    out.append(p.stdout.read())
    t.join()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - w0
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.stderr.write(err[0])
        raise SystemExit(f"table.py: `{' '.join(cmd)}` exited with {p.returncode}")
    return out[0], ru.ru_utime + ru.ru_stime, wall


def last_json(text):
    return json.loads(text.strip().splitlines()[-1])


def lines(text, tag):
    return [l.split(",")[1:] for l in text.splitlines() if l.startswith(tag + ",")]


class Workloads:
    def __init__(self, a):
        self.a = a
        self.lacs = os.path.join(ROOT, "target", "release", "lacs")
        self.ex = os.path.join(ROOT, "target", "release", "examples")
        self.out = os.path.abspath(a.out)
        self.env = dict(os.environ, DDE_BIFTOOL_DIR=a.ddebiftool or "")
        self.octave = ["octave", "--no-gui", "-q", "--no-window-system"]

    # each returns {"cpu_s", "wall_s", ...}: the time of the workload itself

    def aba_ours(self):
        o, _, _ = run([os.path.join(self.ex, "aba_timing"), str(self.a.aba_calls * 5), "1"])
        d = last_json(o)
        with open(os.path.join(self.out, "aba_ours.json"), "w") as f:
            f.write(o)
        return {"cpu_s": d["median_cpu_ns"] * 1e-9, "wall_s": d["median_wall_ns"] * 1e-9}

    def aba_peer(self):
        ours = os.path.join(self.out, "aba_ours.json")
        cmd = ["python3", os.path.join(HERE, "aba_pinocchio.py"), "--calls",
               str(self.a.aba_calls), "--reps", "1"]
        if os.path.exists(ours):
            cmd += ["--ours", ours]
        o, _, _ = run(cmd)
        d = last_json(o)
        return {"cpu_s": d["median_cpu_ns"] * 1e-9, "wall_s": d["median_wall_ns"] * 1e-9,
                "binding_call_cpu_s": d["median_binding_call_cpu_ns"] * 1e-9,
                "max_abs_diff_qdd": d.get("max_abs_diff_from_ours"), "version": d["peer"]}

    def ship_ours(self):
        o, cpu, wall = run([self.lacs, "run", "ship-step", "--set", "reference.alpha=1",
                            "--horizon", "20", "--json", "--out",
                            os.path.join(self.out, "ship-step")])
        d = last_json(o)
        integ = d.get("integrator", {})
        return {"cpu_s": cpu, "wall_s": wall, "steps": integ.get("accepted_steps"),
                "rejected": integ.get("rejected_steps"),
                "rhs_evaluations": integ.get("rhs_evaluations")}

    def ship_peer(self):
        traj = os.path.join(self.out, "ship-step", "trajectory.csv")
        cmd = ["python3", os.path.join(HERE, "ship_step_scipy.py"), "--horizon", "20"]
        if os.path.exists(traj):
            cmd += ["--compare", traj]
        o, cpu, wall = run(cmd, cwd=HERE)
        d = last_json(o)
        return {"cpu_s": cpu, "wall_s": wall, "steps": d["steps"],
                "rhs_evaluations": d["rhs_evaluations"], "status": d["status"],
                "max_abs_diff_rad": d.get("max_abs_diff_from_ours_rad"), "version": d["peer"]}

    def sine_ours(self):
        o, cpu, wall = run([self.lacs, "run", "ship-sine", "--json", "--out",
                            os.path.join(self.out, "ship-sine")])
        return {"cpu_s": cpu, "wall_s": wall}

    def dde_ours(self):
        o, _, _ = run([os.path.join(self.ex, "dde_roots"), "10", "40", "24"])
        n, count, err, res, cpu_us, wall_us = o.strip().splitlines()[-1].split(",")
        return {"cpu_s": float(cpu_us) * 1e-6, "wall_s": float(wall_us) * 1e-6,
                "collocation_n": int(n), "max_error": float(err), "max_residual": float(res)}

    def dde_peer(self):
        env = dict(self.env, REPS=str(self.a.dde_reps + 1))
        o, _, _ = run(self.octave + [os.path.join(HERE, "dde_roots.m")], env=env, cwd=self.out)
        reps = lines(o, "rep")[1:]  # the first call reads and parses the m-files
        roots = [complex(float(r), float(i)) for r, i in lines(o, "root")]
        return {"cpu_s": statistics.median(float(r[1]) for r in reps),
                "wall_s": statistics.median(float(r[2]) for r in reps),
                "roots": [[z.real, z.imag] for z in roots],
                "version": "DDE-BIFTOOL p_stabil, " + lines(o, "version")[0][0]}

    def hopf_ours(self):
        o, cpu, wall = run([self.lacs, "analyze", "hopf", "scalar-l1", "--param", "gamma",
                            "--range", "1..5000", "--tau-max", "1", "--omega", "10",
                            "--seeds", "12", "--roots", "20", "--json", "--out",
                            os.path.join(self.out, "hopf")])
        with open(os.path.join(self.out, "hopf", "branches.csv")) as f:
            points = sum(1 for _ in f) - 1
        return {"cpu_s": cpu, "wall_s": wall, "points": points,
                "branches": last_json(o).get("branches")}

    def hopf_peer(self):
        seeds = os.path.join(self.out, "hopf", "branches.csv")
        if not os.path.exists(seeds):
            self.hopf_ours()
        env = dict(self.env, SEEDS=seeds)
        o, _, _ = run(self.octave + [os.path.join(HERE, "hopf_branch.m")], env=env, cwd=self.out)
        total = lines(o, "total")[0]
        return {"cpu_s": float(total[1]), "wall_s": float(total[2]), "points": int(total[0]),
                "curves": lines(o, "curve"),
                "version": "DDE-BIFTOOL br_contn, " + lines(o, "version")[0][0]}


ROWS = [
    ("aba", "ship-arm forward dynamics, 6 DOF", "Pinocchio `aba` (PyPI, called from Python)",
     "keep ≥ 2.5×"),
    ("ship", "ship step α = 1, 20 s, rtol 1e-6 / atol 1e-8, whole process",
     "SciPy RK45 + Pinocchio `aba`", "≥ 100×"),
    ("sine", "ship sinusoid 20 s (`ship-sine`), whole process", None, "≤ 0.4 s"),
    ("dde", "DDE rightmost roots (800, 0.4, 10), 10 roots, in process",
     "DDE-BIFTOOL `p_stabil` (Octave)", "≥ 150× at equal accuracy"),
    ("hopf", "Hopf curves ω = 10, Γ ∈ [1, 5000], τ ≤ 1",
     "DDE-BIFTOOL `br_contn` (Octave)", "keep ≥ 100×"),
]


def fmt(s):
    if s is None:
        return "—"
    for scale, unit in ((1e-6, "ns"), (1e-3, "µs"), (1.0, "ms")):
        if s < scale:
            return f"{s * 1e3 / scale:.3g} {unit}"
    return f"{s:.3g} s"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--only", default="aba,ship,sine,dde,hopf")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "peers"))
    ap.add_argument("--ddebiftool", default=os.environ.get("DDE_BIFTOOL_DIR"))
    ap.add_argument("--aba-calls", type=int, default=200_000)
    ap.add_argument("--dde-reps", type=int, default=10)
    a = ap.parse_args()
    only = a.only.split(",")
    unknown = [k for k in only if k not in {r[0] for r in ROWS}]
    if unknown or a.reps < 1:
        raise SystemExit(f"table.py: unknown workload(s) {unknown} (aba, ship, sine, dde, hopf) or --reps < 1")
    w = Workloads(a)
    os.makedirs(w.out, exist_ok=True)
    results = {"load_average": [], "reps": a.reps, "rows": {}}
    for rep in range(a.reps):
        for key, *_ in ROWS:
            if key not in only:
                continue
            peer = getattr(w, f"{key}_peer", None)
            ours = getattr(w, f"{key}_ours")
            order = [("ours", ours), ("peer", peer)]
            if rep % 2 == 1:
                order.reverse()
            for side, fn in order:
                if fn is None:
                    continue
                load0 = os.getloadavg()[0]
                r = fn()
                r["load_average"] = [load0, os.getloadavg()[0]]
                results["load_average"] += r["load_average"]
                results["rows"].setdefault(key, {}).setdefault(side, []).append(r)
                print(f"rep {rep + 1} {key} {side}: {fmt(r['cpu_s'])} CPU, {fmt(r['wall_s'])} wall,"
                      f" load {load0:.1f}", file=sys.stderr, flush=True)
    table = ["| workload | peer | peer CPU | ours CPU | ratio | target |",
             "|---|---|---|---|---|---|"]
    for key, name, peer_name, target in ROWS:
        row = results["rows"].get(key)
        if not row:
            continue
        med = {s: statistics.median(r["cpu_s"] for r in v) for s, v in row.items()}
        ratio = f"{med['peer'] / med['ours']:.0f}×" if "peer" in med else "—"
        if "peer" in med and med["peer"] / med["ours"] < 10:
            ratio = f"{med['peer'] / med['ours']:.1f}×"
        table.append(f"| {name} | {peer_name or '—'} | {fmt(med.get('peer'))} | "
                     f"{fmt(med['ours'])} | {ratio} | {target} |")
        row["median_cpu_s"] = med
    la = results["load_average"]
    table.append("")
    table.append(f"Medians of {a.reps} repetition(s); load average (1 min) "
                 f"{min(la):.1f}–{max(la):.1f} during the runs.")
    text = "\n".join(table)
    with open(os.path.join(w.out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    with open(os.path.join(w.out, "table.md"), "w") as f:
        f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
