"""Analyses: the same documents as the CLI's --json."""

import json

import pytest

import lacs


def test_critical_delay_equals_the_cli(run_cli):
    sc = lacs.Scenario.preset("ch4-3d")
    py = lacs.critical_delay(sc, max_delay=0.2, bound=100, scan=10, tol=2e-3, horizon=5)
    cli = json.loads(
        run_cli("delay", "critical", "ch4-3d", "--max-delay", "0.2", "--bound", "100",
                "--scan", "10", "--tol", "2e-3", "--horizon", "5", "--json")
    )
    assert py == cli
    d = py["critical_delay_s"]
    assert 0.02 < d < 0.2
    assert py["result"]["first_unstable_s"] > d
    assert py["result"]["simulations"] >= 10
    # both readings of Sec 2.5.5: the scan of ch4-3d is monotone, so they coincide
    assert py["largest_bounded_delay_s"] == d
    assert py["bounded_pockets"] == []


def test_critical_delay_the_interface_others_rely_on():
    d = lacs.critical_delay(lacs.Scenario.preset("ch4-3d"), max_delay=0.2, bound=100)["critical_delay_s"]
    assert 0.02 < d < 0.2


def test_critical_delay_follows_overrides():
    sc = lacs.Scenario.preset("ch4-3d")
    a = lacs.critical_delay(sc, max_delay=0.2, bound=100, scan=8, tol=5e-3, horizon=5)
    b = lacs.critical_delay(sc.with_(controller__bandwidth_rad_s=5.0), max_delay=0.2, bound=100,
                            scan=8, tol=5e-3, horizon=5)
    assert a["options"] == b["options"]
    assert a["critical_delay_s"] != b["critical_delay_s"]


def test_bad_options_raise_analysis_error():
    with pytest.raises(lacs.AnalysisError):
        lacs.critical_delay(lacs.Scenario.preset("ch4-3d"), max_delay=-1.0)


def test_lti_margin_equals_the_cli(run_cli):
    py = lacs.lti_margin(lacs.Scenario.preset("fixed-arm"), points=300)
    out = run_cli("analyze", "lti-margin", "fixed-arm", "--points", "300", "--json", ok_codes=(0, 1))
    cli = json.loads(out)
    cli.pop("output_dir", None)
    assert py == cli
    assert py["tau_m_s"] > 0 and py["omega_gc_rad_s"] > 0
    with pytest.raises(lacs.AnalysisError, match="input_form"):
        lacs.lti_margin(lacs.Scenario.preset("fixed-arm"), input_form="sideways")
