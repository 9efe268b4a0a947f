"""The accuracy study: order fitting, convergence of the lumped tier in dt, recommend, CLI outputs."""

import json
from pathlib import Path

import numpy as np
import pytest

from seadeploy.cli import main
from seadeploy.scenario.load import load_scenario
from seadeploy.study.accuracy import default_ladder, fit_order, recommend, run_study

ROOT = Path(__file__).resolve().parents[2]


def test_fit_order_recovers_a_power_law():
    """err = C h^p sampled at several h gives back p (least squares in log-log)."""
    h = np.array([0.1, 0.05, 0.025, 0.0125])
    assert fit_order(h, 3.0 * h**2) == pytest.approx(2.0, abs=1e-12)
    assert fit_order(h, [1e-16] * 4) is None  # round-off is not a rate


def test_lumped_tie_release_converges_first_order_in_dt():
    """Tie release is detected at the end of a taut step: error O(dt) (observed order 1 +- 0.35),
    while the deploy time (slack steps land on the fill event) is exact to round-off."""
    scene = load_scenario(ROOT / "scenarios" / "seed_tube.yaml")
    study = run_study(scene, rungs=default_ladder(tiers=("lumped",)), repeats=0)
    order = study.orders["lumped dt"]["tie_release_times_s"]
    assert order == pytest.approx(1.0, abs=0.35)
    assert all(r.errors["deploy_time_s"] < 1e-12 for r in study.rungs)
    # closed form of the reference: tie 1 at chamber-1 fill + pressure rise (see tests/pipeline/test_lumped.py)
    ref = study.rungs[-1]
    assert ref.tie_release_times_s[0] == pytest.approx(13.109e-6 / 3e-6, rel=5e-3)


def test_recommend_picks_the_cheapest_rung_within_budget():
    """recommend() returns the fastest rung meeting every budget, or None."""
    scene = load_scenario(ROOT / "scenarios" / "seed_tube.yaml")
    study = run_study(scene, rungs=default_ladder(tiers=("lumped",)), repeats=0)
    best = recommend(study, {"tie_release_times_s": 2.5e-3})
    ok = [r for r in study.rungs if r.errors["tie_release_times_s"] <= 2.5e-3]
    assert best is not None and best.wall_s == min(r.wall_s for r in ok)
    assert recommend(study, {"tie_release_times_s": -1.0}) is None


def test_study_cli_writes_table_csv_json_png(tmp_path, capsys):
    """`seadeploy study accuracy` prints the table and writes accuracy.{json,csv,png}."""
    code = main(["study", "accuracy", str(ROOT / "scenarios" / "seed_tube.yaml"), "--tiers", "lumped",
                 "--repeats", "0", "--out", str(tmp_path), "--recommend", "tie_release_times_s=0.01"])
    out = capsys.readouterr().out
    assert code == 0 and "accuracy study" in out and "recommended:" in out
    data = json.loads((tmp_path / "accuracy.json").read_text())
    assert data["reference"].startswith("lumped") and len(data["rungs"]) == 4
    assert (tmp_path / "accuracy.png").stat().st_size > 1000
    assert (tmp_path / "accuracy.csv").read_text().count("\n") == 5


def test_study_cli_takes_set_fields(tmp_path, capsys):
    """`--set` changes the studied scene: twice the flow fills the same chambers in half the time
    on every rung (water: V = Q t), and accuracy.json names the field set. A bad set is one clear
    error, and nothing is written."""
    deploy = {}
    for q in ("3e-6", "6e-6"):
        out_dir = tmp_path / q
        code = main(["study", "accuracy", str(ROOT / "scenarios" / "seed_tube.yaml"), "--tiers", "lumped",
                     "--quick", "--repeats", "0", "--out", str(out_dir), "--set", f"inflow.flow_m3ps={q}"])
        assert code == 0
        data = json.loads((out_dir / "accuracy.json").read_text())
        assert data["set"] == {"inflow.flow_m3ps": float(q)}
        deploy[q] = [r["deploy_time_s"] for r in data["rungs"]]
    assert all(b / a == pytest.approx(0.5, abs=2e-3) for a, b in zip(deploy["3e-6"], deploy["6e-6"]))
    capsys.readouterr()
    code = main(["study", "accuracy", str(ROOT / "scenarios" / "seed_tube.yaml"), "--out", str(tmp_path / "bad"),
                 "--set", "inflow.flow_m3pss=1e-6"])
    assert code == 2 and "did you mean 'flow_m3ps'" in " ".join(capsys.readouterr().err.split())
    assert not (tmp_path / "bad").exists()


def test_study_cli_rejects_unknown_quantity(capsys):
    """A bad --recommend quantity is one clear error, exit 2."""
    code = main(["study", "accuracy", str(ROOT / "scenarios" / "seed_tube.yaml"), "--tiers", "lumped",
                 "--recommend", "speed=1"])
    assert code == 2 and "unknown quantity" in capsys.readouterr().err


@pytest.mark.parametrize("quick", [True, False])
def test_the_newton_tolerance_rung_differs_from_its_sibling_only_in_the_tolerances(quick):
    """The ladder's loose-Newton rung sits beside a rung with the very same spec at the default
    tolerances, and loosens both 10x: the table's comparison is of the tolerances alone."""
    from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec

    rungs = default_ladder(quick=quick, tiers=("lumped", "membrane"))
    loose = [r for r in rungs if r.family == "membrane bdf2 tol"]
    assert len(loose) == 1
    keys = {"newton_force_rtol", "newton_pressure_tol_Pa"}
    strip = {k: v for k, v in loose[0].spec.items() if k not in keys}
    assert [r.spec for r in rungs].count(strip) == 1
    d = InflationMembraneSpec()
    assert loose[0].spec["newton_force_rtol"] == pytest.approx(10 * d.newton_force_rtol)
    assert loose[0].spec["newton_pressure_tol_Pa"] == pytest.approx(10 * d.newton_pressure_tol_Pa)
