"""Scenarios: presets, TOML text and files, overrides on any key, errors with their location."""

import pickle

import pytest

import lacs


def test_presets_list_the_built_in_scenarios_with_descriptions():
    names = dict(lacs.presets())
    assert {"ship-sine", "ch4-3d", "fixed-arm"} <= set(names)
    assert all(isinstance(d, str) for d in names.values())
    assert names["ship-sine"], "ship-sine has a description"


def test_preset_name_source_and_unknown_preset():
    sc = lacs.Scenario.preset("ship-sine")
    assert sc.name == "ship-sine"
    assert sc.source_name == "preset:ship-sine"
    assert sc.overrides == []
    with pytest.raises(lacs.ScenarioError) as e:
        lacs.Scenario.preset("no-such-preset")
    assert "no such preset" in e.value.message
    assert e.value.file == "no-such-preset"


def test_item_access_reads_written_keys_and_default_plant_parameters():
    sc = lacs.Scenario.preset("ship-sine")
    assert isinstance(sc["controller.gamma"], float)
    # written in the preset or not, every plant parameter can be read
    params = sc.plant_parameters()
    assert "plant.arm.m_e" in params and "plant.ship.sea_roll" in params
    value, unit, doc = params["plant.arm.m_e"]
    assert sc["plant.arm.m_e"] == value and unit == "kg" and doc
    with pytest.raises(KeyError):
        sc["controller.no_such_key"]
    assert sc.get("controller.no_such_key", 7) == 7


def test_with_both_spellings_agree_and_leave_the_original_alone():
    sc = lacs.Scenario.preset("ship-sine")
    g0 = sc["controller.gamma"]
    a = sc.with_({"controller.gamma": 1e5})
    b = sc.with_(controller__gamma=1e5)
    assert a["controller.gamma"] == b["controller.gamma"] == 1e5
    assert a == b and a.to_toml() == b.to_toml()
    assert sc["controller.gamma"] == g0
    assert a.overrides == ["controller.gamma=100000.0"]
    assert "gamma = 100000.0" in a.to_toml()
    # overrides accumulate, a later value of a key replaces the earlier one
    c = a.with_(controller__gamma=2e5, simulation__horizon_s=3)
    assert c["controller.gamma"] == 2e5 and c["simulation.horizon_s"] == 3
    assert [o.split("=")[0] for o in c.overrides] == ["controller.gamma", "simulation.horizon_s"]
    assert c.overrides[0] == "controller.gamma=200000.0"


def test_plant_parameter_overrides_change_the_plant():
    sc = lacs.Scenario.preset("ship-sine").with_(simulation__horizon_s=2.0)
    heavy = sc.with_({"plant.arm.m_e": sc["plant.arm.m_e"] * 4})
    assert heavy["plant.arm.m_e"] == pytest.approx(sc["plant.arm.m_e"] * 4)
    rough = sc.with_({"plant.ship.sea_roll": [[0.2, 0.5, 0.0]]})
    assert rough["plant.ship.sea_roll"] == [[0.2, 0.5, 0.0]]
    u0 = lacs.run(sc)["u1"]
    assert (lacs.run(heavy)["u1"] != u0).any()
    assert (lacs.run(rough)["u1"] != u0).any()


def test_equation_plant_parameters(root):
    path = root / "examples" / "cart-pole.toml"
    if not path.exists():
        pytest.skip("no cart-pole example")
    sc = lacs.Scenario.from_toml(path)
    keys = [k for k in sc.plant_parameters() if k.startswith("plant.parameters.")]
    assert keys, "an equation plant has a parameters table"
    k = keys[0]
    v = sc[k]
    changed = sc.with_({k: v * 2 + 1})
    assert changed[k] == pytest.approx(v * 2 + 1)


def test_from_toml_text_and_file_round_trip(tmp_path):
    sc = lacs.Scenario.preset("ch4-3d").with_(controller__gamma=5e4)
    text = sc.to_toml()
    from_text = lacs.Scenario.from_toml(text, name="mine")
    assert from_text.source_name == "mine" and from_text["controller.gamma"] == 5e4
    f = tmp_path / "s.toml"
    f.write_text(text)
    from_file = lacs.Scenario.from_toml(f)
    assert from_file.source_name == str(f)
    assert from_file.to_toml() == text
    assert lacs.run(from_file, horizon_s=1).metrics == lacs.run(sc, horizon_s=1).metrics


def test_errors_carry_file_line_column_key(tmp_path):
    text = lacs.Scenario.preset("ch4-3d").to_toml()
    lines = text.splitlines()
    k = next(i for i, l in enumerate(lines) if l.strip().startswith("gamma"))
    lines[k] = "gamma = -1.0"
    f = tmp_path / "bad.toml"
    f.write_text("\n".join(lines) + "\n")
    with pytest.raises(lacs.ScenarioError) as e:
        lacs.Scenario.from_toml(f)
    err = e.value
    assert err.file == str(f)
    assert err.line == k + 1
    assert err.column == lines[k].index("-1.0") + 1
    assert err.key == "controller.gamma"
    assert err.message and str(f) in str(err)
    # a bad override value reports the key too
    with pytest.raises(lacs.ScenarioError) as e:
        lacs.Scenario.preset("ship-sine").with_(controller__gamma="fast")
    assert e.value.key == "controller.gamma" and e.value.line > 0


def test_scenarios_pickle():
    sc = lacs.Scenario.preset("ship-sine").with_(controller__gamma=3e5)
    back = pickle.loads(pickle.dumps(sc))
    assert back == sc and back.overrides == sc.overrides
