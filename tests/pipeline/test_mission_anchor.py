"""The pump / valve / caisson circuit inside missions: sequence, clay, rock, validation of the valve window."""

import pytest

from seadeploy.mission.run import run_mission
from seadeploy.physics.anchor.caisson import Caisson
from seadeploy.scenario.errors import ScenarioError
from seadeploy.scenario.load import parse_scenario


def test_anchor_results_match_houlsby_byrne(udsn_dict):
    """The mission's anchor numbers are the caisson model's: required and critical suction at the skirt tip,
    self-weight penetration; the caisson installs to its skirt length on the default sand."""
    res = run_mission(parse_scenario(udsn_dict)).results
    a = res["capsules"][0]["anchor"]
    scene = parse_scenario(udsn_dict)
    cap, soil = scene.payload.capsule, scene.ocean.seabed.soil
    depth = -res["capsules"][0]["landing_position_m"][2]
    w = scene.ocean.water.seawater()
    cs = Caisson(cap.anchor, soil, float(w.density_kgpm3(depth) * w.gravity_mps2(depth)))
    L = cap.anchor.skirt_length_m
    assert a["installed"] and a["penetration_m"] == pytest.approx(L)
    assert a["required_suction_Pa"] == pytest.approx(cs.required_suction_Pa(L), rel=2e-3)
    assert a["critical_suction_Pa"] == pytest.approx(cs.critical_suction_Pa(L), rel=2e-3)
    assert a["max_suction_Pa"] < a["critical_suction_Pa"]


def test_rock_refusal_reported(udsn_dict):
    """On rock every capsule fails with anchor_refusal (a simulated outcome, not bad input), at
    landing (the circuit refuses there: tests/anchor), and no inflation is run: nothing is pumped."""
    udsn_dict["ocean"]["seabed"] = {"soil": {"kind": "rock"}}
    res = run_mission(parse_scenario(udsn_dict)).results
    assert res["summary"]["deployed"] == 0
    assert res["summary"]["inflation_runs"] == 0 and res["summary"]["inflation_shared"] == 0
    for c in res["capsules"]:
        assert c["state"] == "failed" and c["failure"].startswith("anchor_refusal")
        assert c["anchor"]["installed"] is False and c["pump"]["pumped_volume_m3"] == 0.0
        assert c["inflation"] is None
        landed = next(e["t_s"] for e in c["events"] if e["state"] == "landed")
        assert [e["state"] for e in c["events"]][-2:] == ["landed", "failed"]
        assert c["events"][-1]["t_s"] == landed


def test_valve_outside_suction_window_refused(udsn_dict):
    """Clay with the sand valve (cracks at 2 kPa, below clay's required suction): refused at validation."""
    udsn_dict["ocean"]["seabed"] = {"soil": {"kind": "clay", "submerged_unit_weight_Npm3": 6000.0}}
    with pytest.raises(ScenarioError) as e:
        parse_scenario(udsn_dict)
    assert e.value.field == "payload.capsule.pump.intake_valve.cracking_pressure_Pa"
    assert "between the suction required" in e.value.message


def test_clay_installs_with_a_clay_valve(udsn_dict):
    """Clay + an intake cracking inside clay's window: installs; with the seam leak to make up, the sea
    intake opens after the caisson is in."""
    udsn_dict["effects"] = sorted(set(udsn_dict["effects"]) | {"leakage"})
    udsn_dict["ocean"]["seabed"] = {"soil": {"kind": "clay", "submerged_unit_weight_Npm3": 6000.0}}
    udsn_dict["payload"]["capsule"]["pump"] = {"intake_valve": {
        "cracking_pressure_Pa": 10e3, "full_open_pressure_Pa": 12e3, "reseat_pressure_Pa": 5e3}}
    res = run_mission(parse_scenario(udsn_dict)).results
    c = res["capsules"][0]
    assert c["state"] == "deployed" and c["anchor"]["soil"] == "clay" and c["anchor"]["installed"]
    assert c["pump"]["valve_switch_time_s"] >= c["anchor"]["install_time_s"]
