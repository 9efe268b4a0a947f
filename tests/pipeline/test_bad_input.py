"""Bad scenario input: one clear line naming file and field, exit code 2, no traceback, nothing written."""

import copy
import os

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seadeploy.cli import main
from seadeploy.scenario.errors import ScenarioError
from seadeploy.scenario.load import parse_scenario


def _run_bad(tmp_path, capsys, text, *extra):
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    before = set(os.listdir(tmp_path))
    code = main(["run", str(f), "--results", str(tmp_path / "r.json"), "--record", str(tmp_path / "r.rrd"), *extra])
    cap = capsys.readouterr()
    assert code == 2
    assert "Traceback" not in cap.err and "Traceback" not in cap.out
    assert set(os.listdir(tmp_path)) == before, "nothing may be written on bad input"
    assert str(f) in cap.err.replace("\n", "")
    return " ".join(cap.err.split())


def _dump(d):
    return yaml.safe_dump(d, sort_keys=False)


def test_malformed_yaml(tmp_path, capsys):
    """Malformed YAML: the line and column are named."""
    msg = _run_bad(tmp_path, capsys, "scene: mission\nplatform: {name: [\n")
    assert "malformed YAML" in msg and "line" in msg


def test_not_a_mapping(tmp_path, capsys):
    """A YAML list is not a scenario."""
    assert "mapping" in _run_bad(tmp_path, capsys, "- 1\n- 2\n")


def test_lone_surrogate(tmp_path, capsys, udsn_dict):
    """A YAML escape that is no character (``"\\ud800"``), in the file or through ``--set``: one line
    naming the field (pydantic itself cannot encode it to report it)."""
    text = _dump(udsn_dict).replace("name: bluefin_12d", 'name: "\\ud800"', 1)
    assert "platform.name: not Unicode text" in _run_bad(tmp_path, capsys, text)
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict), "--set", 'platform.name="\\ud800\\udc00"')
    assert "platform.name: not Unicode text" in msg


def test_unknown_key(tmp_path, capsys, udsn_dict):
    """Unknown key: named with a suggestion and the allowed keys."""
    udsn_dict["platform"]["sped_mps"] = 1.0
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "platform.sped_mps" in msg and "did you mean 'speed_mps'" in msg


def test_wrong_type(tmp_path, capsys, udsn_dict):
    """Wrong type: field path and the offending value."""
    udsn_dict["payload"]["count"] = "many"
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "payload.count" in msg and "'many'" in msg


def test_negative_size(tmp_path, capsys, udsn_dict):
    """Negative size: the bound is stated."""
    udsn_dict["payload"]["capsule"]["diameter_m"] = -0.1
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "payload.capsule.diameter_m" in msg and "greater than 0" in msg


def test_unknown_effect_did_you_mean(tmp_path, capsys, udsn_dict):
    """Unknown effect name: did you mean + the closed set."""
    udsn_dict["effects"] = ["gravity", "drag", "buoyency"]
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "did you mean 'buoyancy'" in msg and "known effects" in msg


def test_effect_not_supported_by_tier(tmp_path, capsys, udsn_dict):
    """An effect no chosen tier supports is refused, naming the tiers that support it."""
    udsn_dict["effects"] = ["gravity", "buoyancy", "drag", "added_mass"]
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "effects[3]" in msg and "added_mass" in msg and "descent: dynamic" in msg


def test_required_effect_missing(tmp_path, capsys, udsn_dict):
    """The descent model needs drag: leaving it out is an error, not a silent guess."""
    udsn_dict["effects"] = ["gravity", "buoyancy"]
    assert "needs effect(s) drag" in _run_bad(tmp_path, capsys, _dump(udsn_dict))


def test_unknown_tier(tmp_path, capsys, udsn_dict):
    """A fidelity tier outside the union: the allowed tags are listed."""
    udsn_dict["fidelity"]["descent"] = {"model": "magic"}
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "fidelity.descent" in msg and "terminal" in msg and "dynamic" in msg


def test_payload_over_platform_limit(tmp_path, capsys, udsn_dict):
    """15 x 3 kg on a Bluefin-12D (43 kg): refused with both numbers."""
    udsn_dict["payload"]["count"] = 15
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "payload.count" in msg and "45 kg" in msg and "43 kg" in msg


def test_a_mesh_beyond_max_elements_is_refused_before_it_runs(tmp_path, capsys, udsn_dict):
    """0.1 mm elements (a typo for 1 mm) would mesh the transect's tube into 2.2 M triangles: the
    run took 9 GB in its first minute, with no output. Refused at once, naming the field, the
    count (4 L W / h^2 cells' triangles, counted as the mesher lays them) and the size allowed."""
    from seadeploy.physics.inflation.membrane.mesh import bladder_element_count, mesh_bladder

    udsn_dict["fidelity"]["inflation"] = {"model": "membrane", "element_size_m": 1.0e-4}
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "fidelity.inflation.element_size_m" in msg and "2181200 elements" in msg
    assert "max_elements = 200000" in msg and "element_size_m >= 0.000331 m" in msg
    # the count is the mesher's, and the size allowed is the smallest within the limit
    scene = parse_scenario({**udsn_dict, "fidelity": {"inflation": {"model": "membrane"}}})
    tube = scene.payload.capsule.tube
    for h in (4.5e-3, 8e-3, 2.3e-3):
        assert bladder_element_count(tube.flat_width_m, tube.segments_m(), h) == \
            len(mesh_bladder(tube.flat_width_m, tube.segments_m(), h).triangles)
    assert bladder_element_count(tube.flat_width_m, tube.segments_m(), 3.31e-4) <= 200_000
    assert bladder_element_count(tube.flat_width_m, tube.segments_m(), 3.30e-4) > 200_000
    # a per-capsule override is checked too, and max_elements lets a user go further on purpose
    udsn_dict["fidelity"] = {"inflation": {"model": "lumped"}, "inflation_overrides": [
        {"capsules": [0], "inflation": {"model": "membrane", "element_size_m": 1.0e-4}}]}
    udsn_dict["effects"] = [e for e in udsn_dict["effects"] if e not in ("leakage", "added_mass", "contact", "wrinkling")]
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "fidelity.inflation_overrides[0].inflation.element_size_m" in msg
    udsn_dict["fidelity"]["inflation_overrides"][0]["inflation"]["max_elements"] = 3_000_000
    parse_scenario(udsn_dict)


def test_seabed_deeper_than_depth_rating(tmp_path, capsys, udsn_dict):
    """Bluefin-12D (1500 m) at 50 m altitude over a 2000 m seabed: refused."""
    udsn_dict["ocean"]["bathymetry"] = {"kind": "flat", "depth_m": 2000.0}
    udsn_dict["platform"].pop("depth_m")
    udsn_dict["platform"]["altitude_m"] = 50.0
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "ocean.bathymetry" in msg and "depth rating of 1500 m" in msg


def test_battery_cannot_fly_the_path(tmp_path, capsys, udsn_dict):
    """A 100 km path on a 1 kWh battery: refused with the energy needed."""
    udsn_dict["path"]["waypoints_m"] = [[0.0, 0.0], [0.0, 100000.0]]
    udsn_dict["platform"]["overrides"] = {"energy_J": 3.6e6}
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "path.waypoints_m" in msg and "kWh" in msg


def test_unknown_platform(tmp_path, capsys, udsn_dict):
    """Unknown platform: did you mean + the catalog."""
    udsn_dict["platform"]["name"] = "bluefin_12"
    msg = _run_bad(tmp_path, capsys, _dump(udsn_dict))
    assert "platform.name" in msg and "bluefin_12" in msg and "spray" in msg


def test_missing_file(tmp_path, capsys):
    """A missing file is named."""
    code = main(["validate", str(tmp_path / "nope.yaml")])
    assert code == 2 and "file not found" in capsys.readouterr().err


def test_validate_ok(capsys):
    """validate on a shipped scenario prints ok and exits 0."""
    from pathlib import Path

    f = Path(__file__).resolve().parents[2] / "scenarios" / "udsn_transect.yaml"
    assert main(["validate", str(f)]) == 0 and "ok" in capsys.readouterr().out


# --- fuzz: mutate a valid scenario; the loader either accepts it or raises ScenarioError ---------

_values = st.one_of(st.none(), st.booleans(), st.integers(-10, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=8), st.lists(st.integers(-5, 5), max_size=3),
                    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2))


def _paths(d, prefix=()):
    if isinstance(d, dict):
        for k, v in d.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield prefix + (i,)
            yield from _paths(v, prefix + (i,))


@settings(max_examples=int(__import__("os").environ.get("SEADEPLOY_FUZZ_EXAMPLES", "150")), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_fuzz_loader_never_tracebacks(udsn_dict, data):
    """Random replacements/insertions/deletions anywhere in the scenario: ScenarioError or a valid scene."""
    d = copy.deepcopy(udsn_dict)
    paths = list(_paths(d))
    path = data.draw(st.sampled_from(paths))
    op = data.draw(st.sampled_from(["replace", "delete", "add"]))
    parent = d
    for p in path[:-1]:
        parent = parent[p]
    key = path[-1]
    if op == "replace":
        parent[key] = data.draw(_values)
    elif op == "delete":
        del parent[key]
    elif isinstance(parent, dict):
        parent[data.draw(st.text(min_size=1, max_size=6))] = data.draw(_values)
    try:
        parse_scenario(d, file="fuzz.yaml")
    except ScenarioError as e:
        assert str(e).startswith("fuzz.yaml")
