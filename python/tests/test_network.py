"""Network scenarios: presets, files, overrides, runs named like the network trajectory.csv,
graph facts and the Chapter 6 conditions equal to the CLI's --json."""

import csv
import json

import numpy as np
import pytest

import lacs
from conftest import read_json


def test_network_preset_and_overrides():
    sc = lacs.Scenario.preset("net-sync")
    assert sc.kind == "network"
    assert "net-sync" in [name for name, _ in lacs.presets()]
    faster = sc.with_({"controller.bandwidth_rad_s": 30.0}, delay__communication_s=0.5)
    assert faster["controller.bandwidth_rad_s"] == 30.0
    assert faster.overrides == ["controller.bandwidth_rad_s=30.0", "delay.communication_s=0.5"]
    with pytest.raises(lacs.ScenarioError) as e:
        sc.with_(controller__no_such_key=1.0)
    assert "no_such_key" in e.value.key or "no_such_key" in e.value.message
    with pytest.raises(lacs.AnalysisError, match="network"):
        lacs.critical_delay(sc)


def test_network_run_equals_the_cli_trajectory(tmp_path, run_cli):
    sc = lacs.Scenario.preset("net-sync").with_(simulation__horizon_s=2.0)
    r = lacs.run(sc)
    run_cli("run", "net-sync", "--set", "simulation.horizon_s=2.0", "--out", tmp_path / "o")
    with open(tmp_path / "o" / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert r.columns == header
    assert r.kind == "network" and r.arms == 4
    table = np.array([[float(x) for x in row] for row in body])
    for j, name in enumerate(header):
        np.testing.assert_array_equal(r[name], table[:, j], err_msg=name)
    assert r.arm(2, "q").shape == (len(r.t), 3)
    np.testing.assert_array_equal(r.arm(2, "u")[:, 0], r["arm2_u1"])
    cli = read_json(tmp_path / "o" / "metrics.json")
    assert r.summary == cli
    assert r.status == "completed" and r.metrics == cli["metrics"]


def test_network_file_runs(tmp_path, root):
    text = lacs.Scenario.preset("net-sync").to_toml()
    path = tmp_path / "net.toml"
    path.write_text(text)
    sc = lacs.Scenario.from_toml(str(path))
    assert sc.kind == "network" and sc.source_name == str(path)
    r = lacs.run(sc, horizon_s=0.5)
    assert r.t[-1] == pytest.approx(0.5)


def test_graph_info_equals_the_cli(run_cli):
    py = lacs.graph_info("fig7-1a")
    assert py == json.loads(run_cli("graph", "info", "fig7-1a", "--json"))
    assert py["strongly_connected"] and not py["balanced"]
    lnv = np.array(py["left_null_vector"])
    assert np.all(lnv > 0) and np.linalg.norm(lnv) == pytest.approx(1.0)
    assert lacs.graph_info(lacs.Scenario.preset("net-sync"))["nodes"] == 4
    with pytest.raises(lacs.ScenarioError, match="no such graph"):
        lacs.graph_info("no-such-graph")


def test_network_conditions_equal_the_cli(run_cli):
    sc = lacs.Scenario.preset("net-sync").with_(conditions__omega_h=13.0)
    py = lacs.network_conditions(sc)
    cli = json.loads(run_cli("network", "conditions", "net-sync", "--set", "conditions.omega_h=13",
                             "--json"))
    assert py == cli
    c = py["conditions"]
    assert c["razumikhin"]["holds"] == (c["razumikhin"]["margin"] > 0)
    with pytest.raises(lacs.AnalysisError, match="single-robot"):
        lacs.network_conditions(lacs.Scenario.preset("ch4-3d"))
