"""Sweep specification: distributions, grids, requirements, per-sample seeding, pre-flight checks."""

from __future__ import annotations

import numpy as np
import pytest

from seadeploy.scenario.errors import ScenarioError
from seadeploy.sweep.spec import (
    QUANTITIES,
    DistChoice,
    DistNormal,
    DistUniform,
    build_spec,
    parse_distribution,
    parse_requirement,
)

SPEED = "ocean.current.reference_speed_mps"


def test_distributions_parse():
    """normal/uniform/choice parse into their objects; choice keeps numbers as numbers."""
    assert parse_distribution("normal(0.15, 0.05)") == DistNormal(0.15, 0.05)
    assert parse_distribution(" uniform(1e-3,2) ") == DistUniform(0.001, 2.0)
    assert parse_distribution("choice(80, 100, lumped)") == DistChoice((80, 100, "lumped"))


@pytest.mark.parametrize("text, msg", [
    ("gauss(0, 1)", "unknown distribution 'gauss'"),
    ("normal(0)", "takes 2 numbers"),
    ("normal(0, -1)", "STD >= 0"),
    ("uniform(2, 1)", "LOW <= HIGH"),
    ("uniform(a, 1)", "not a finite number"),
    ("normal(0, nan)", "not a finite number"),
    ("0.3", "cannot read"),
    ("choice()", "at least one value"),
])
def test_bad_distributions_are_refused(text, msg):
    """Each malformed distribution raises ScenarioError with a message saying what is wrong."""
    with pytest.raises(ScenarioError, match=msg):
        parse_distribution(text)


def test_draws_follow_their_distribution():
    """Draws from normal/uniform/choice have the stated moments / support (seeded, 4-sigma bounds)."""
    rng = np.random.default_rng(1)
    n = 4000
    x = np.array([DistNormal(2.0, 0.5).draw(rng) for _ in range(n)])
    assert abs(x.mean() - 2.0) < 4 * 0.5 / np.sqrt(n)
    assert abs(x.std() - 0.5) < 4 * 0.5 / np.sqrt(2 * n)
    u = np.array([DistUniform(1.0, 3.0).draw(rng) for _ in range(n)])
    assert u.min() >= 1.0 and u.max() <= 3.0
    assert abs(u.mean() - 2.0) < 4 * (2 / np.sqrt(12)) / np.sqrt(n)
    c = [DistChoice(("a", "b")).draw(rng) for _ in range(n)]
    assert set(c) == {"a", "b"} and abs(c.count("a") / n - 0.5) < 4 * 0.5 / np.sqrt(n)


def test_grid_and_index_layout(transect):
    """Grids form a Cartesian product; index = grid_point * samples + replicate."""
    spec = build_spec(transect, scenario_file="t.yaml", samples=2,
                      grid=["plan.spacing_m=80:100:3", "platform.speed_mps=1.3,1.5"])
    assert spec.total == 12 and spec.n_grid_points == 6
    s = spec.sample(7)
    assert (s.grid_point, s.replicate) == (3, 1)
    assert s.values == {"plan.spacing_m": 90.0, "platform.speed_mps": 1.5}
    scene = spec.scene_for(s)
    assert scene.plan.spacing_m == 90.0 and scene.platform.speed_mps == 1.5


def test_sample_seeding_is_deterministic_and_distinct(transect):
    """Rebuilding a sample gives the same draws and seed; replicates differ; grid points share them."""
    spec = build_spec(transect, scenario_file="t.yaml", samples=5, seed=11,
                      vary=[f"{SPEED}=normal(0.15, 0.05)"], grid=["plan.spacing_m=80:100:2"])
    again = build_spec(transect, scenario_file="t.yaml", samples=5, seed=11,
                       vary=[f"{SPEED}=normal(0.15, 0.05)"], grid=["plan.spacing_m=80:100:2"])
    assert [spec.sample(i) for i in range(10)] == [again.sample(i) for i in range(10)]
    seeds = {spec.sample(i).seed for i in range(5)}
    assert len(seeds) == 5
    assert spec.sample(1).seed == spec.sample(6).seed  # common random numbers across grid points
    assert spec.sample(1).values[SPEED] == spec.sample(6).values[SPEED]
    other = build_spec(transect, scenario_file="t.yaml", samples=5, seed=12, vary=[f"{SPEED}=normal(0.15, 0.05)"])
    assert other.sample(1).seed != spec.sample(1).seed


def test_default_seed_is_the_scenarios(transect):
    """Without --seed the sweep seed is the scenario's seed."""
    assert build_spec(transect, scenario_file="t.yaml", samples=1).seed == transect.seed == 7


def test_preflight_refuses_values_outside_the_schema(transect):
    """A grid value or a uniform end the schema rejects fails before anything runs, naming the path."""
    with pytest.raises(ScenarioError, match=r"plan\.spacing_m.*greater than 0"):
        build_spec(transect, scenario_file="t.yaml", samples=1, grid=["plan.spacing_m=-10:100:3"])
    with pytest.raises(ScenarioError, match="the field is a number"):
        build_spec(transect, scenario_file="t.yaml", samples=1, vary=["plan.spacing_m=choice(a, b)"])
    with pytest.raises(ScenarioError, match="swept twice"):
        build_spec(transect, scenario_file="t.yaml", samples=1, vary=["plan.spacing_m=uniform(80, 90)"],
                   grid=["plan.spacing_m=80:90:2"])


def test_a_grid_over_a_sections_variant():
    """A grid over a section's `model` passes pre-flight: each sample's section starts from its
    variant's defaults (the lumped tier's fields do not belong to the membrane tier's)."""
    from pathlib import Path

    from seadeploy.scenario.load import load_scenario, parse_scenario
    from seadeploy.sweep.paths import full_mapping, set_path

    tube = load_scenario(Path(__file__).resolve().parents[2] / "scenarios" / "seed_tube.yaml")
    spec = build_spec(tube, scenario_file="t.yaml", samples=1, grid=["fidelity.inflation.model=lumped,membrane"])
    assert spec.grids[0].values == ("lumped", "membrane")
    steps = spec.grids[0].steps
    base = full_mapping(tube)
    for model in ("lumped", "membrane"):
        scene = parse_scenario(set_path(base, steps, model))
        assert scene.fidelity.inflation.model == model
        assert full_mapping(scene)["fidelity"]["inflation"] == full_mapping(
            parse_scenario({**base, "fidelity": {**base["fidelity"], "inflation": {"model": model}}})
        )["fidelity"]["inflation"]


def test_requirements_parse_and_evaluate():
    """QTY<=VALUE parses; NaN does not meet it; unknown quantities suggest the nearest."""
    r = parse_requirement("placement_error_max_m<=25", QUANTITIES)
    assert r.met(np.array([10.0, 25.0, 30.0, np.nan])).tolist() == [True, True, False, False]
    assert parse_requirement("deployed_fraction >= 0.9", QUANTITIES).met(np.array([0.95, 0.5])).tolist() == [
        True, False]
    with pytest.raises(ScenarioError, match="did you mean 'placement_error_max_m'"):
        parse_requirement("placement_error_max<=3", QUANTITIES)
    with pytest.raises(ScenarioError, match="expected QUANTITY<=VALUE"):
        parse_requirement("placement_error_max_m=3", QUANTITIES)


def test_extra_quantity_reads_results_path(transect):
    """--quantity NAME=PATH adds a column read from the results dict (list indices allowed)."""
    spec = build_spec(transect, scenario_file="t.yaml", samples=1,
                      quantities=["offset_e=ocean.true_current_offset_mps.0"])
    q = {q.name: q for q in spec.quantities}["offset_e"]
    assert q.extract({"ocean": {"true_current_offset_mps": [0.25, -0.1]}}) == 0.25
    assert np.isnan(q.extract({"ocean": {}}))


def test_sensing_quantities_read_results():
    """DOA RMSE (UICSA arrays) and network connectivity/coverage (UDSN) come from their result keys."""
    r = {"arrays": [{"doa_rmse_deg": {"planned": 0.5, "deployed": 1.25}}],
         "network": {"connected": True, "coverage_area_m2": 3.2e4}}
    assert QUANTITIES["doa_rmse_deg"].extract(r) == 1.25
    assert QUANTITIES["network_connected"].extract(r) == 1.0
    assert QUANTITIES["network_connected"].extract({"network": {"connected": False}}) == 0.0
    assert QUANTITIES["network_coverage_area_m2"].extract(r) == 3.2e4
    assert np.isnan(QUANTITIES["doa_rmse_deg"].extract({"network": {}}))
    assert QUANTITIES["deployed_fraction"].extract({"summary": {"capsules": 4, "deployed": 3}}) == 0.75


def test_vary_a_field_every_profile_has(transect):
    """A current's ``direction_deg`` is a field of every current profile but not what tells them
    apart: a sweep over it keeps the profile and its other fields (it used to reset the current
    and fail the pre-flight)."""
    spec = build_spec(transect, scenario_file="t.yaml", samples=3, seed=1,
                      vary=["ocean.current.direction_deg=uniform(0,90)"])
    base = transect.ocean.current.model_dump(mode="json")
    for i in range(3):
        s = spec.sample(i)
        cur = spec.scene_for(s).ocean.current.model_dump(mode="json")
        assert 0.0 <= cur["direction_deg"] <= 90.0
        assert cur == {**base, "direction_deg": s.values["ocean.current.direction_deg"]}
