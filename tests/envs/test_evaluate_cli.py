"""Seeded evaluation (mean +- 95 % CI), ``seadeploy policy eval`` and the episode recording."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from seadeploy.cli import main
from seadeploy.envs.baselines import PolicyNaive, make_policy
from seadeploy.envs.drop_timing import DropTimingEnv
from seadeploy.envs.evaluate import evaluate, mean_ci
from seadeploy.envs.recording import record_episode
from seadeploy.record.memory import RecorderMemory
from seadeploy.record.rerun_recorder import read_rrd

from .conftest import SCENARIO


def test_mean_ci_student_t():
    """The 95 % half-width is t_{0.975, n-1} s / sqrt(n) (t_{0.975,2} = 4.303 from the t table)."""
    m, h = mean_ci([1.0, 2.0, 3.0])
    assert m == 2.0
    assert h == pytest.approx(4.303 * 1.0 / math.sqrt(3.0), rel=1e-4)
    assert mean_ci([5.0]) == (5.0, 0.0)


def test_evaluate_is_seeded_and_paired():
    """Evaluations with the same seed repeat exactly; per-episode errors match single runs."""
    env = DropTimingEnv(SCENARIO, action_type="continuous", current_uncertainty_mps=0.05)
    a = evaluate(env, make_policy("compensated"), 4, seed=10)
    b = evaluate(env, make_policy("compensated"), 4, seed=10)
    assert a.summary() == b.summary()
    assert [e.seed for e in a.episodes] == [10, 11, 12, 13]
    s = a.summary()
    errs = [np.mean(e.errors_m) for e in a.episodes]
    assert s["placement_error_m"]["mean"] == pytest.approx(np.mean(errs))
    assert s["placement_error_m"]["ci95"] > 0 and s["capsules_released"] == 48


def test_policy_spec_module_callable(tmp_path, monkeypatch):
    """``module:callable`` specs load a policy class or a plain obs -> action function."""
    assert isinstance(make_policy("seadeploy.envs.baselines:PolicyNaive"), PolicyNaive)
    (tmp_path / "my_hold_policy.py").write_text("def hold(obs):\n    return 0\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    hold = make_policy("my_hold_policy:hold")
    env = DropTimingEnv(SCENARIO)
    res = evaluate(env, hold, 1)
    assert res.episodes[0].capsules_left == 12
    with pytest.raises(ValueError, match="unknown policy"):
        make_policy("clever")


def test_cli_policy_eval_prints_ci_and_records(tmp_path, capsys):
    """``seadeploy policy eval`` prints mean +- CI, writes the JSON summary and a readable .rrd."""
    rrd, js = tmp_path / "ep.rrd", tmp_path / "ep.json"
    rc = main(["policy", "eval", str(SCENARIO), "--policy", "oracle", "--episodes", "3", "--action",
               "continuous", "--current-uncertainty", "0.05", "--record", str(rrd), "--json", str(js)])
    out = capsys.readouterr().out
    assert rc == 0
    assert "placement error:" in out and "±" in out and "(95% CI)" in out
    summary = json.loads(js.read_text())
    env = DropTimingEnv(SCENARIO, action_type="continuous", current_uncertainty_mps=0.05)
    ref = evaluate(env, make_policy("oracle"), 3).summary()
    assert summary["placement_error_m"]["mean"] == pytest.approx(ref["placement_error_m"]["mean"], rel=1e-12)
    assert f"{ref['placement_error_m']['mean']:.3f}" in out
    ents = read_rrd(rrd)
    for path in ("/world/seabed", "/world/path", "/world/targets", "/world/platform",
                 "/world/capsules/landed", "/world/capsules/c000/fall", "/plots/placement/error_m",
                 "/plots/reward/total"):
        assert path in ents, path
    errs = ents["/plots/placement/error_m"].scalar_values
    assert len(errs) == 12
    np.testing.assert_allclose(np.sort(errs), np.sort(evaluate(env, make_policy("oracle"), 1)
                                                      .episodes[0].errors_m))


def test_cli_policy_eval_bad_input(tmp_path, capsys):
    """An unknown policy or a wrong --record suffix is a one-line error with exit code 2."""
    assert main(["policy", "eval", str(SCENARIO), "--policy", "clever", "--episodes", "1"]) == 2
    assert main(["policy", "eval", str(SCENARIO), "--episodes", "1", "--record", str(tmp_path / "x.txt")]) == 2
    err = capsys.readouterr().err
    assert "unknown policy" in err and ".rrd" in err


def test_record_episode_memory():
    """The memory recorder gets the platform track, one fall per released capsule and the errors."""
    env = DropTimingEnv(SCENARIO)
    res = evaluate(env, make_policy("naive"), 1)
    rec = RecorderMemory()
    record_episode(rec, env, rewards=res.episodes[0].rewards)
    falls = [p for p in rec.entries if p.startswith("world/capsules/c")]
    assert len(falls) == 12
    t, v = rec.scalars("plots/placement/error_m")
    np.testing.assert_allclose(np.sort(v), np.sort(res.episodes[0].errors_m))
    tr, total = rec.scalars("plots/reward/total")
    assert total[-1] == pytest.approx(res.episodes[0].reward)


def test_cli_policy_eval_uicsa(capsys):
    """``--uicsa JSON`` targets a co-prime layout and reports the co-array; a bad layout is refused."""
    rc = main(["policy", "eval", str(SCENARIO), "--episodes", "2", "--action", "continuous", "--nav-drift", "0",
               "--uicsa", '{"origin_m": [0, 300], "design_frequency_Hz": 500}'])
    out = capsys.readouterr().out
    assert rc == 0 and "capsules released: 4" in out and "co-array contiguous lags: 7.00 of 7" in out
    assert main(["policy", "eval", str(SCENARIO), "--episodes", "1", "--uicsa", '{"M": 4, "N": 6}']) == 2
    assert "not co-prime" in capsys.readouterr().err


def test_cli_policy_eval_set(tmp_path, capsys, udsn_dict):
    """``--set PATH=VALUE`` evaluates the changed scene: the same episodes as the env built from the
    edited scenario, every capsule of the new count accounted for, the fields recorded."""
    js = tmp_path / "ev.json"
    rc = main(["policy", "eval", str(SCENARIO), "--policy", "oracle", "--episodes", "2",
               "--set", "payload.count=5", "--set", "platform.speed_mps=2.0", "--json", str(js)])
    out = capsys.readouterr().out
    assert rc == 0 and "set: payload.count=5, platform.speed_mps=2.0" in out
    s = json.loads(js.read_text())
    assert s["set"] == {"payload.count": 5, "platform.speed_mps": 2.0}
    assert s["capsules_released"] + 2 * s["capsules_left_mean"] == 2 * 5
    udsn_dict["payload"]["count"] = 5
    udsn_dict["platform"]["speed_mps"] = 2.0
    ref = evaluate(DropTimingEnv(udsn_dict), make_policy("oracle"), 2).summary()
    assert s["placement_error_m"]["mean"] == pytest.approx(ref["placement_error_m"]["mean"], rel=1e-12)
    assert s["reward"]["mean"] == pytest.approx(ref["reward"]["mean"], rel=1e-12)


def test_cli_policy_eval_set_refused(tmp_path, capsys):
    """A bad ``--set`` or a scene that is not a mission: one line naming the file and the field,
    exit code 2, nothing written."""
    js = tmp_path / "ev.json"
    assert main(["policy", "eval", str(SCENARIO), "--episodes", "1", "--set", "payload.cont=5",
                 "--json", str(js)]) == 2
    err = capsys.readouterr().err
    assert str(SCENARIO) in err and "payload.cont" in err and "did you mean 'count'" in err
    assert len(err.strip().splitlines()) == 1
    assert main(["policy", "eval", str(SCENARIO), "--episodes", "1", "--set", "payload.count=-1",
                 "--json", str(js)]) == 2
    assert "payload.count" in capsys.readouterr().err
    tube = SCENARIO.parent / "seed_tube.yaml"
    assert main(["policy", "eval", str(tube), "--episodes", "1", "--json", str(js)]) == 2
    err = capsys.readouterr().err
    assert str(tube) in err and "mission scene" in err
    assert not js.exists()
