# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # lacs quickstart
#
# Load the ship-mounted arm tracking a sine (`ship-sine`), run it, plot it, make the sea
# rougher, search the critical input delay, and sweep the adaptive gain Γ against the filter
# bandwidth k on a Dask cluster. Runs as a script (`python examples/python/quickstart.py`) or,
# through jupytext, as a notebook. `LACS_QUICKSTART_QUICK=1` shortens every horizon (what CI
# does); `LACS_QUICKSTART_OUT` is the output directory (default `out/quickstart`).

# %%
import os
import pathlib
import sys

import matplotlib

if "ipykernel" not in sys.modules:  # a script writes files; a notebook shows the figures inline
    matplotlib.use("Agg")
import matplotlib.pyplot as plt

import lacs

QUICK = os.environ.get("LACS_QUICKSTART_QUICK") == "1"
OUT = pathlib.Path(os.environ.get("LACS_QUICKSTART_OUT", "out/quickstart"))
HORIZON = 4.0 if QUICK else 20.0
# Dask's worker processes import this file as `__mp_main__`: only the main process runs the cells.
MAIN = __name__ == "__main__"

# %% [markdown]
# ## Load and run a preset

# %%
if MAIN:
    OUT.mkdir(parents=True, exist_ok=True)
    sc = lacs.Scenario.preset("ship-sine").with_({"simulation.horizon_s": HORIZON})
    print(sc, "— Γ =", sc["controller.gamma"], ", k =", sc["controller.bandwidth_rad_s"], "rad/s")
    calm = lacs.run(sc)
    print(calm.status, "RMSD % per joint:", calm.metrics["rmsd_pct"])

# %% [markdown]
# ## A rougher sea
# `plant.ship.sea_roll` is the roll excitation as `[amplitude, ω, φ]` terms; double it.

# %%
if MAIN:
    sea = sc["plant.ship.sea_roll"]
    rough_sc = sc.with_({"plant.ship.sea_roll": [[2 * a, w, p] for a, w, p in sea]})
    rough = lacs.run(rough_sc)
    print("rough sea:", rough.status, "RMSD % per joint:", rough.metrics["rmsd_pct"])

    fig, axes = plt.subplots(calm.y.shape[1], 1, sharex=True, figsize=(7, 5), squeeze=False)
    for j, ax in enumerate(axes[:, 0]):
        ax.plot(calm.t, calm.y_d[:, j], "k--", label="y_d")
        ax.plot(calm.t, calm.y[:, j], label="calm sea")
        ax.plot(rough.t, rough.y[:, j], label="rough sea")
        ax.set_ylabel(f"y{j + 1}")
    axes[0, 0].legend(loc="upper right")
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(OUT / "outputs.png", dpi=100)

# %% [markdown]
# ## Critical input delay
# The largest input delay for which the joint angles stay inside the bound over the horizon.

# %%
if MAIN:
    cd = lacs.critical_delay(sc, max_delay=0.1 if QUICK else 0.3, bound=10.0,
                             scan=5 if QUICK else 30, tol=5e-3 if QUICK else 5e-4, horizon=HORIZON)
    print(f"critical delay {cd['critical_delay_s']:.4f} s ({cd['result']['simulations']} simulations)")

# %% [markdown]
# ## A Γ × k sweep on a Dask cluster
# The same table as `lacs sweep ship-sine --param gamma=… --param bandwidth=… --metric rmsd`.

# %%
if MAIN:
    from distributed import Client, LocalCluster

    gammas = [1e5, 1e6] if QUICK else [1e4, 1e5, 1e6, 1e7]
    bandwidths = [5, 10] if QUICK else [5, 10, 20, 40]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        table = lacs.sweep(sc, {"gamma": gammas, "bandwidth": bandwidths}, ["rmsd", "max-u"],
                           executor=client.get_executor())
    table.write(OUT / "sweep")
    print(table.csv)

    fig, ax = plt.subplots(figsize=(6, 4))
    for k in bandwidths:
        rows = [r for r in table.rows if r["controller.bandwidth_rad_s"] == k]
        ax.semilogx([r["controller.gamma"] for r in rows],
                    [r["rmsd_pct"] if r["rmsd_pct"] is not None else float("nan") for r in rows],
                    "o-", label=f"k = {k} rad/s")
    ax.set_xlabel("Γ")
    ax.set_ylabel("max RMSD (%)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(OUT / "sweep.png", dpi=100)
    print("wrote", OUT / "outputs.png", OUT / "sweep.png", OUT / "sweep" / "results.csv")
