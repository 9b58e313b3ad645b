"""Analyses of linear delay systems: spectrum, Hopf curves, Padé bound equal the CLI's --json."""

import csv
import json
import threading
import time

import numpy as np
import pytest

import lacs


def test_spectrum_equals_the_cli(run_cli):
    py = lacs.spectrum("scalar-l1", gamma=500.0, tau=0.3, count=6)
    cli = json.loads(run_cli("analyze", "spectrum", "scalar-l1", "--gamma", "500", "--tau", "0.3",
                             "--count", "6", "--json"))
    values = py.pop("values")
    assert py == cli
    assert len(values) == 6 and values.dtype == complex
    assert values[0] == complex(cli["roots"][0]["re"], cli["roots"][0]["im"])
    # a parameter change moves the roots
    other = lacs.spectrum("scalar-l1", {"gamma": 2000.0}, tau=0.3, count=6)
    assert other["roots"] != cli["roots"]


def test_spectrum_of_system_text_and_located_errors():
    text = "a0 = [[-1.0]]\n[[delayed]]\ntau = 0.5\na = [[-0.5]]\n"
    roots = lacs.spectrum(text, count=3)["roots"]
    # z' = -z - 0.5 z(t - 0.5): all roots in the left half plane, the residuals tiny
    assert all(r["re"] < 0 for r in roots)
    assert all(r["residual"] < 1e-8 for r in roots)
    with pytest.raises(lacs.ScenarioError) as e:
        lacs.spectrum("a0 = [[0.0, 1.0]]\n")
    assert e.value.line == 1 and "a0" in str(e.value)
    with pytest.raises(lacs.AnalysisError, match="kappa"):
        lacs.spectrum("scalar-l1", kappa=1.0)
    with pytest.raises(lacs.AnalysisError, match="count"):
        lacs.spectrum("scalar-l1", count=0)


def test_hopf_equals_the_cli_and_its_branches_csv(run_cli, tmp_path):
    args = dict(param="gamma", range=(100.0, 2000.0), tau_max=0.5, seeds=6, roots=12, at=800.0)
    py = lacs.hopf("scalar-l1", **args)
    out = tmp_path / "hopf"
    cli = json.loads(run_cli("analyze", "hopf", "scalar-l1", "--param", "gamma", "--range", "100..2000",
                             "--tau-max", "0.5", "--seeds", "6", "--roots", "12", "--at", "800",
                             "--out", out, "--json"))
    points = py.pop("branch_points")
    assert py == cli
    assert py["branches"] >= 1 and py["intervals"][0]["from_s"] == 0.0
    # the interval counts from the cuts agree with the spectrum (no missed curve)
    assert [iv["unstable_roots"] for iv in py["intervals"]] == py["spectrum_unstable_roots"]
    with open(out / "branches.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["branch", "gamma", "tau_s", "omega_hopf_rad_s"]
    np.testing.assert_array_equal(points, np.array([[float(x) for x in r] for r in rows[1:]]))
    with pytest.raises(lacs.AnalysisError, match="outside"):
        lacs.hopf("scalar-l1", **{**args, "at": 5000.0})


def test_pade_bound_equals_the_cli(run_cli):
    py = lacs.pade_bound("ch4-unbounded", [20, 60], order=2)
    cli = json.loads(run_cli("analyze", "pade-bound", "ch4-unbounded", "--k", "20,60", "--order", "2",
                             "--json"))
    assert py == cli
    assert [r["k"] for r in py["eps_l"]] == [20.0, 60.0]
    for r in py["eps_l"]:
        assert r["eps_l"] is None or r["eps_l"] <= r["eps_us"]
    with pytest.raises(lacs.AnalysisError, match="order"):
        lacs.pade_bound("ch4-unbounded", [20], order=0)
    with pytest.raises(lacs.AnalysisError, match="ch4-finite"):
        lacs.pade_bound("no-such-example")


def test_the_gil_is_released_during_an_analysis():
    box = {}
    worker = threading.Thread(
        # 48 seeds: about 0.2 s, long enough to see the main thread run meanwhile
        target=lambda: box.setdefault(
            "r", lacs.hopf("scalar-l1", range=(100.0, 5000.0), tau_max=1.0, seeds=48, roots=24)
        )
    )
    ticks = 0
    start = time.perf_counter()
    worker.start()
    while worker.is_alive():
        ticks += 1
        time.sleep(0)
    elapsed = time.perf_counter() - start
    worker.join()
    assert box["r"]["branches"] >= 1
    assert elapsed > 0.05 and ticks > 100, (ticks, elapsed)
