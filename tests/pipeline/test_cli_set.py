"""`seadeploy run / validate --set PATH=VALUE`: a scenario field changed for one run, checked like
the file, reported in the results; bad sets get one line naming the file and field, and nothing is
written."""

import json
import os
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seadeploy.cli import main
from seadeploy.scenario.errors import ScenarioError
from seadeploy.scenario.load import load_scenario
from seadeploy.sweep.paths import apply_sets, full_mapping

ROOT = Path(__file__).resolve().parents[2]
SEED_TUBE = ROOT / "scenarios" / "seed_tube.yaml"  # the lumped tier: ~1 s


def test_set_changes_the_run_and_the_results_say_so(tmp_path, capsys):
    """Twice the seed tube's 3 ml/s fills the same chambers in half the time (water: V = Q t), and
    the results and the summary name the field that was set."""
    out = {}
    for q in ("3e-6", "6e-6"):
        p = tmp_path / f"r{q}.json"
        assert main(["run", str(SEED_TUBE), "--results", str(p), "--set", f"inflow.flow_m3ps={q}"]) == 0
        out[q] = json.loads(p.read_text())
        assert f"set: inflow.flow_m3ps={float(q)!r}" in capsys.readouterr().out
    assert out["6e-6"]["scenario"]["set"] == {"inflow.flow_m3ps": 6e-6}
    t1, t2 = (out[q]["inflation"]["deploy_time_s"] for q in ("3e-6", "6e-6"))
    assert t2 / t1 == pytest.approx(0.5, abs=1e-3)
    # without --set, the results carry no "set"
    p = tmp_path / "plain.json"
    assert main(["run", str(SEED_TUBE), "--results", str(p)]) == 0
    plain = json.loads(p.read_text())
    assert "set" not in plain["scenario"]
    assert plain["inflation"]["deploy_time_s"] == pytest.approx(t1, rel=1e-12)


@pytest.mark.parametrize("sets, expect", [
    (["fidelity.inflation.dt_ss=0.1"], "did you mean 'dt_s'"),
    (["inflow.flow_m3ps=-1"], "inflow.flow_m3ps"),
    (["inflow.flow_m3ps=fast"], "the field is a number"),
    (["inflow.flow_m3ps"], "PATH=VALUE"),
    (["inflow=3"], "is a section, not a value"),
    (["tube.n_segments=2", "tube.n_segments=0"], "tube.n_segments"),
    (["effects=[gravity, warp]"], "warp"),
])
def test_bad_set_names_the_file_and_field_and_writes_nothing(tmp_path, capsys, sets, expect):
    f = tmp_path / "scene.yaml"
    shutil.copy(SEED_TUBE, f)
    before = set(os.listdir(tmp_path))
    args = [a for s in sets for a in ("--set", s)]
    code = main(["run", str(f), "--results", str(tmp_path / "r.json"), "--record", str(tmp_path / "r.rrd"), *args])
    cap = capsys.readouterr()
    err = " ".join(cap.err.split())
    assert code == 2 and "Traceback" not in cap.err + cap.out
    assert set(os.listdir(tmp_path)) == before, "nothing may be written on bad input"
    assert str(f) in cap.err.replace("\n", "") and expect in err


def test_a_new_variant_starts_from_its_defaults(capsys):
    """Setting the field that chooses a section's variant (a tier's `model`, a plan's `kind`)
    replaces the old variant's fields by the new one's defaults, and later sets in that section
    apply to the new variant."""
    scene = load_scenario(SEED_TUBE)
    new, done = apply_sets(scene, ["fidelity.inflation.model=membrane", "fidelity.inflation.element_size_m=8e-3"],
                           file=str(SEED_TUBE))
    assert new.fidelity.inflation.model == "membrane" and new.fidelity.inflation.element_size_m == 8e-3
    assert done == {"fidelity.inflation.model": "membrane", "fidelity.inflation.element_size_m": 8e-3}
    assert main(["validate", str(ROOT / "scenarios" / "udsn_transect.yaml"), "--set", "plan.kind=uicsa"]) == 0
    assert "plan.kind='uicsa'" in " ".join(capsys.readouterr().out.split())
    # the same value again is no change: the section keeps its fields
    same, _ = apply_sets(scene, ["fidelity.inflation.model=lumped"])
    assert full_mapping(same) == full_mapping(scene)


def test_a_plain_kind_is_only_a_value():
    """Only a field that chooses between models resets its section: a soil's `kind` is one field
    of one model, and its sibling fields stay as they were."""
    from seadeploy.sweep.paths import parse_path, selects_variant, set_path

    base = full_mapping(_TRANSECT)
    for path in ("fidelity.inflation.model", "fidelity.descent.model", "plan.kind", "ocean.current.kind",
                 "ocean.bathymetry.kind"):
        assert selects_variant(base, parse_path(path)), path
    for path in ("ocean.seabed.soil.kind", "payload.capsule.pump.kind", "payload.capsule.anchor.kind",
                 "payload.capsule.sensors[0].kind"):
        assert not selects_variant(base, parse_path(path)), path
    out = set_path(base, parse_path("ocean.seabed.soil.kind"), "clay")
    assert out["ocean"]["seabed"]["soil"] == {**base["ocean"]["seabed"]["soil"], "kind": "clay"}


@pytest.mark.parametrize("file", sorted((ROOT / "scenarios").glob("*.yaml")), ids=lambda f: f.stem)
def test_a_set_changes_only_its_field(file):
    """Over every leaf of every shipped scenario: a new value changes that field alone, unless the
    field is a union's discriminator (``scene``, a tier's ``model``, a profile's ``kind``), which
    starts its section afresh. A field that every member of a union has but that tells none apart
    (a current's ``direction_deg``, its ``uncertainty_model``) is only a value."""
    import copy

    from seadeploy.sweep.paths import get_path, parse_path, selects_variant, set_path

    base = full_mapping(load_scenario(file))
    tags = 0
    for path in _leaves(base):
        steps = parse_path(path)
        old = get_path(base, steps)
        new = (not old if isinstance(old, bool) else 1.5 * old + 1 if isinstance(old, (int, float))
               else f"{old}x" if isinstance(old, str) else 1.0)
        if selects_variant(base, steps):
            tags += 1
            assert steps[-1] in ("scene", "model", "kind"), path
            continue
        want = copy.deepcopy(base)
        parent = want
        for step in steps[:-1]:
            parent = parent[step]
        parent[steps[-1]] = new
        assert set_path(base, steps, new) == want, path
    assert tags >= 1  # the top level's ``scene`` at least


def _leaves(d, prefix=""):
    if isinstance(d, dict):
        for k, v in d.items():
            yield from _leaves(v, f"{prefix}.{k}" if prefix else k)
    elif isinstance(d, list) and d and all(isinstance(v, (dict, list)) for v in d):
        for i, v in enumerate(d):
            yield from _leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix


_TRANSECT = load_scenario(ROOT / "scenarios" / "udsn_transect.yaml")
_values = st.one_of(st.none(), st.booleans(), st.integers(-10, 10), st.floats(allow_nan=True),
                    st.text(max_size=6), st.lists(st.integers(-3, 3), max_size=3))


@settings(max_examples=int(os.environ.get("SEADEPLOY_FUZZ_EXAMPLES", "150")), deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_fuzz_sets_give_a_scene_or_one_clear_error(data):
    """Any field set to any value: a valid scene, or a ScenarioError naming the file."""
    path = data.draw(st.sampled_from(sorted(_leaves(full_mapping(_TRANSECT)))))
    value = data.draw(_values)
    text = f"{path}={json.dumps(value)}"
    try:
        apply_sets(_TRANSECT, [text], file="t.yaml")
    except ScenarioError as e:
        assert str(e).startswith("t.yaml")
