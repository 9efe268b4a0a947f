"""An effect the scene omits is never evaluated: its term function is made to raise (STYLE pattern 2)."""

import pytest

from seadeploy.effects import Effect
from seadeploy.mission.run import run_mission
from seadeploy.physics.descent import base as descent_base
from seadeploy.physics.inflation import lumped
from seadeploy.scenario.load import parse_scenario

TERMS = {
    Effect.BUOYANCY: [(descent_base, "term_buoyancy_N")],
    Effect.CURRENT: [(descent_base, "term_current_mps"), (descent_base, "term_mean_current_mps")],
    Effect.ADDED_MASS: [(descent_base, "term_added_mass_kg")],
    Effect.HYDROSTATIC: [(lumped, "hydrostatic_ambient_Pa")],
}


def _boom(*a, **k):
    raise AssertionError("an omitted effect's term was evaluated")


@pytest.mark.parametrize("tier", ["terminal", "dynamic"])
@pytest.mark.parametrize("effect", list(TERMS))
def test_omitted_effect_is_never_evaluated(udsn_dict, monkeypatch, effect, tier):
    """Leave ``effect`` out: its term function raises if called, and the mission still runs."""
    if effect == Effect.ADDED_MASS and tier == "terminal":
        pytest.skip("the terminal tier has no added mass")
    udsn_dict["payload"]["count"] = 2
    udsn_dict["fidelity"] = {"descent": {"model": tier}, "inflation": {"model": "lumped"},
                             "anchoring": {"model": "placeholder"}}
    effects = {"gravity", "drag", "buoyancy", "current", "hydrostatic"} | ({"added_mass"} if tier == "dynamic"
                                                                          else set())
    udsn_dict["effects"] = sorted(effects - {effect.value})
    scene = parse_scenario(udsn_dict)
    for mod, name in TERMS[effect]:
        monkeypatch.setattr(mod, name, _boom)
    res = run_mission(scene).results
    assert res["summary"]["capsules"] == 2


@pytest.mark.parametrize("effect", list(TERMS))
def test_named_effect_is_evaluated(udsn_dict, monkeypatch, effect):
    """The converse: when the scene names the effect its term runs (the gating test can fail)."""
    udsn_dict["payload"]["count"] = 1
    udsn_dict["fidelity"] = {"descent": {"model": "dynamic"}, "inflation": {"model": "lumped"},
                             "anchoring": {"model": "placeholder"}}
    udsn_dict["effects"] = ["gravity", "drag", "buoyancy", "current", "hydrostatic", "added_mass"]
    scene = parse_scenario(udsn_dict)
    for mod, name in TERMS[effect]:
        monkeypatch.setattr(mod, name, _boom)
    with pytest.raises(AssertionError, match="omitted effect"):
        run_mission(scene)


@pytest.mark.parametrize("named", [False, True])
def test_leakage_gated_in_the_pump_circuit(udsn_dict, monkeypatch, named):
    """The seam leak (effect 'leakage') is evaluated only when the scene names it."""
    from seadeploy.physics.anchor import network

    udsn_dict["payload"]["count"] = 1
    udsn_dict["effects"] = ["gravity", "buoyancy", "drag", "current", "hydrostatic"] + (["leakage"] if named else [])
    scene = parse_scenario(udsn_dict)
    monkeypatch.setattr(network, "laminar_seam_flow_m3ps", _boom)
    if named:
        with pytest.raises(AssertionError, match="omitted effect"):
            run_mission(scene)
    else:
        assert run_mission(scene).results["summary"]["deployed"] == 1


def test_capability_doc_matches_the_tier_declarations():
    """docs/capabilities.md is what the tiers declare (regenerate with tools/make_capability_doc.py)."""
    import importlib.util
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    spec = importlib.util.spec_from_file_location("make_capability_doc", root / "tools" / "make_capability_doc.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert (root / "docs" / "capabilities.md").read_text() == mod.render()
