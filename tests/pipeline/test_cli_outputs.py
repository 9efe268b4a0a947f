"""End to end through the CLI: results.json keys, the .rrd read back, schema and catalog commands."""

import json
from pathlib import Path

import numpy as np
import pytest

from seadeploy.cli import main
from seadeploy.record.rerun_recorder import read_rrd

ROOT = Path(__file__).resolve().parents[2]


def test_run_writes_results_and_recording(tmp_path, capsys):
    """`seadeploy run` writes results.json and a .rrd whose entities and energy values read back."""
    res_p, rrd_p = tmp_path / "results.json", tmp_path / "run.rrd"
    code = main(["run", str(ROOT / "scenarios" / "udsn_transect.yaml"), "--results", str(res_p),
                 "--record", str(rrd_p)])
    out = capsys.readouterr().out
    assert code == 0 and "deployed 12/12" in out
    res = json.loads(res_p.read_text())
    _check_shipped("udsn_transect", res, tmp_path)
    assert res["summary"]["deployed"] == 12
    # flat seabed: the recorded first capsule's run is shared with the other eleven
    assert res["summary"]["inflation_runs"] == 1 and res["summary"]["inflation_shared"] == 11
    ents = read_rrd(rrd_p)
    for path in ("/world/seabed", "/world/path", "/world/platform", "/world/capsules/landed", "/world/sensors",
                 "/world/capsules/c000/fall", "/plots/energy/used_j", "/plots/depth/platform_m"):
        assert path in ents, path
    e = ents["/plots/energy/used_j"]
    # energy logged at the end equals results' energy used; the series is P * t (constant power AUV)
    assert e.scalar_values[-1] == pytest.approx(res["platform"]["energy_used_J"], rel=1e-9)
    p = res["platform"]["energy_used_J"] / res["platform"]["duration_s"]
    assert np.allclose(e.scalar_values, p * np.asarray(e.scalar_times_s), rtol=1e-9)
    assert ents["/world/seabed"].static


def test_seed_flag_changes_the_draws(tmp_path):
    """--seed overrides the scenario's seed (navigation drift is drawn from it)."""
    import yaml

    from .conftest import on_lumped

    scene = tmp_path / "udsn_lumped.yaml"  # the draws are the carrier's: the lumped tier keeps it quick
    scene.write_text(yaml.safe_dump(on_lumped(yaml.safe_load((ROOT / "scenarios" / "udsn_transect.yaml").read_text()))))
    outs = []
    for seed in ("1", "2"):
        p = tmp_path / f"r{seed}.json"
        assert main(["run", str(scene), "--results", str(p), "--seed", seed]) == 0
        outs.append(json.loads(p.read_text())["capsules"][5]["landing_position_m"])
    assert outs[0] != outs[1]


def test_schema_is_json_schema(capsys):
    """`seadeploy schema` prints a JSON Schema documenting units in descriptions."""
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    text = json.dumps(schema)
    assert "oneOf" in text or "discriminator" in text
    assert "(m/s)" in text and "speed_mps" in text


def test_catalog_lists_platforms_and_corrections(capsys):
    """`seadeploy catalog` lists every platform and the seed corrections."""
    assert main(["catalog"]) == 0
    out = capsys.readouterr().out
    for name in ("bluefin_9", "bluefin_12s", "bluefin_12d", "bluefin_21", "spray"):
        assert name in out
    assert "corrected" in out


def test_python_dash_m_entry_point():
    """`python -m seadeploy catalog` works."""
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "seadeploy", "catalog"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "Bluefin-21" in r.stdout


# shipped scenarios that another test here runs (with a recording) and checks as below: not run twice
_RUN_WITH_RECORDING = ("udsn_transect", "uicsa_coprime")
# bluefin21_deep's ten distinct membrane landings take ~3 min here; four take the same path (the file
# itself still validates as shipped: the sets are applied to it)
_SETS = {"bluefin21_deep": ["--set", "payload.count=4"]}


@pytest.mark.parametrize("name", sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml")
                                        if p.stem not in _RUN_WITH_RECORDING))
def test_shipped_scenario_runs(name, tmp_path):
    """Every shipped scenario validates and runs; missions deploy every capsule."""
    p = tmp_path / "r.json"
    assert main(["run", str(ROOT / "scenarios" / f"{name}.yaml"), "--results", str(p), *_SETS.get(name, [])]) == 0
    _check_shipped(name, json.loads(p.read_text()), tmp_path)


def _check_shipped(name, res, tmp_path):
    if name == "udsn_rock":
        assert res["summary"]["deployed"] == 0
        assert all(c["failure"].startswith("anchor_refusal") for c in res["capsules"])
    elif res["scenario"]["scene"] == "mission":
        assert res["summary"]["deployed"] == res["summary"]["capsules"]
        # every capsule ran the full membrane inflation (the missions' default; the UICSA scene's long
        # sub-array tubes choose lumped) and its tube came out of the packed Z-fold to at least 90 % of
        # its length
        models = {c["inflation"]["model"] for c in res["capsules"]}
        assert models == ({"lumped"} if name == "uicsa_coprime" else {"membrane"})
        assert all(c["inflation"]["unfolded_time_s"] is not None for c in res["capsules"])
    elif res["scenario"]["scene"] == "anchor":
        assert res["anchor"]["installed"] and res["failure"] is None
    elif name == "seed_tube_membrane":
        # the seed's tube 1 on the membrane tier: deployed in 15-16 s +-10 % (REFERENCE 1), the first tie
        # when the first chamber holds its static volume at the tie pressure (tests/membrane/test_seed_tube.py)
        inf = res["inflation"]
        assert inf["model"] == "membrane" and inf["deployed"] and inf["failure"] is None
        assert 13.5 <= inf["deploy_time_s"] <= 17.6
        assert len(inf["tie_release_times_s"]) == 2 and 2.9 < inf["tie_release_times_s"][0] < 3.6
        assert inf["mass_balance_rel_error"] < 1e-9
        # and it has unfolded: the far end at least 90 % of the 19 cm tube from the inlet (the packed fold:
        # 5 cm), no face of the film through another (barrier contact; winding number)
        assert 0.9 * 0.19 <= inf["extension_m"] <= 0.19 * 1.01 and inf["unfolded_time_s"] is not None
        assert inf["penetrated_faces"] == 0
        # the membrane's energy balance closes once the film's stretch released at each tie is booked
        # (tests/membrane/test_dynamics.py: that loss is the elastic energy the film held)
        assert inf["energy_balance_rel_error"] < 0.02 and inf["tie_release_dissipation_J"] > 0.0
        # the lumped tier on the same tube (scenarios/seed_tube.yaml) deploys later, within a stated bound:
        # it fills round-cylinder chambers (49.8 cm^3) where the membrane's pinched ends and folds hold
        # ~46 cm^3 (static straight tube at 4.5 mm, -8 %); measured +11.5 % at 4.5 mm, +13.6 % at 6 mm
        q = tmp_path / "lumped.json"
        assert main(["run", str(ROOT / "scenarios" / "seed_tube.yaml"), "--results", str(q)]) == 0
        lumped = json.loads(q.read_text())["inflation"]
        assert 0.0 < lumped["deploy_time_s"] / inf["deploy_time_s"] - 1.0 < 0.20
    elif res["scenario"]["scene"] == "verification":
        v = res["verification"]
        # REFERENCE 3 tolerances: disk 1 % (Foppl-Hencky), cylinder 0.5 %, airbag 217 +- 3 mm
        tol = {"disk": 0.01, "cylinder": 0.005, "airbag": 3.0 / 217.0}[v["shape"]]
        assert v["converged"] and v["rel_error"] < tol


def test_uicsa_recording_has_arrays_and_anchor_series(tmp_path):
    """The UICSA mission's .rrd holds the array analysis and the first capsule's anchor time series."""
    rrd = tmp_path / "u.rrd"
    assert main(["run", str(ROOT / "scenarios" / "uicsa_coprime.yaml"), "--results", str(tmp_path / "r.json"),
                 "--record", str(rrd)]) == 0
    ents = read_rrd(rrd)
    assert any(p.startswith("/world/arrays/a0") for p in ents)
    assert any(p.startswith("/plots/arrays/a0") for p in ents)
    pen = ents["/plots/capsules/c000/anchor/penetration_m"]
    res = json.loads((tmp_path / "r.json").read_text())
    _check_shipped("uicsa_coprime", res, tmp_path)
    assert max(pen.scalar_values) == pytest.approx(res["capsules"][0]["anchor"]["penetration_m"], rel=1e-9)


def test_anchor_scene_results_have_time_series(tmp_path):
    """The anchor scene writes the issue's anchor/pump keys at top level and the time series."""
    p = tmp_path / "a.json"
    assert main(["run", str(ROOT / "scenarios" / "anchor_sand.yaml"), "--results", str(p)]) == 0
    res = json.loads(p.read_text())
    for k in ("soil", "installed", "penetration_m", "target_penetration_m", "required_suction_Pa",
              "max_suction_Pa", "critical_suction_Pa", "holding_capacity_N", "install_time_s", "failure"):
        assert k in res["anchor"]
    h = res["history"]
    assert len(h["penetration_m"]) == len(h["time_s"]) > 10
    assert max(h["penetration_m"]) == pytest.approx(res["anchor"]["penetration_m"])


@pytest.mark.parametrize("scene, sets, entity, default_s", [
    ("seed_tube.yaml", [], "/world/inflation/tube", 0.25),
    ("seed_tube_membrane.yaml", ["fidelity.inflation.element_size_m=0.014", "duration_s=2"],
     "/world/inflation/membrane", 0.1),
    ("udsn_transect.yaml", ["payload.count=2", "fidelity.inflation.model=lumped",
                            "effects=[gravity, buoyancy, drag, current, hydrostatic]"],
     "/world/capsules/c000/inflation/tube", 0.25),
])
def test_recording_inflation_cadence_sets_the_frames(tmp_path, capsys, scene, sets, entity, default_s):
    """``recording.inflation_cadence_s`` spaces a recorded inflation's frames (it was read by
    nothing: the frames kept the tier's own interval whatever it said); unset, the tier's own
    interval (lumped ``record_every_s`` 0.25 s, membrane ``record_interval_s`` 0.1 s). The
    results do not change. A frame falls at the first step end at or after its time. (An
    inflation scene alone, lumped and membrane; a mission's recorded capsule.)"""
    args = [a for s in sets for a in ("--set", s)]
    runs = {}
    for name, cadence in (("default", None), ("set", 0.5)):
        extra = [] if cadence is None else ["--set", f"recording.inflation_cadence_s={cadence}"]
        rrd, res = tmp_path / f"{name}.rrd", tmp_path / f"{name}.json"
        assert main(["run", str(ROOT / "scenarios" / scene), "--record", str(rrd), "--results", str(res),
                     *args, *extra]) == 0
        t = np.array(sorted(set(read_rrd(rrd)[entity].times_s)))
        out = json.loads(res.read_text())
        runs[name] = t, out["inflation"] if "inflation" in out else out["capsules"][0]["inflation"]
        want = default_s if cadence is None else cadence
        assert t[0] == 0.0 and len(t) >= 4
        assert abs(len(t) - (t[-1] / want + 1)) <= 2  # one frame per interval, and one at the end
        assert np.median(np.diff(t)) == pytest.approx(want, rel=0.2)
    capsys.readouterr()
    (_, a), (_, b) = runs["default"], runs["set"]
    for k in ("deploy_time_s", "tie_release_times_s", "final_pressure_Pa", "final_volume_m3", "newton_iterations"):
        assert a.get(k) == b.get(k), k
