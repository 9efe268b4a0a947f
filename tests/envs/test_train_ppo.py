"""The PPO example (extra ``rl``) runs end to end; skipped where stable-baselines3 is not installed."""

from __future__ import annotations

import re

import pytest

from .conftest import SCENARIO


def test_train_ppo_smoke(capsys):
    """A tiny PPO run trains, evaluates and prints one line per policy with mean +- CI."""
    pytest.importorskip("stable_baselines3")
    from seadeploy.envs.train_ppo import main

    assert main([str(SCENARIO), "--timesteps", "256", "--envs", "2", "--eval-episodes", "2"]) == 0
    out = capsys.readouterr().out
    rows = {m.group(1): float(m.group(2)) for m in
            re.finditer(r"^(\w+)\s+placement error\s+([\d.]+) ±", out, flags=re.M)}
    assert set(rows) == {"naive", "compensated", "ppo", "insitu", "oracle"}
    assert rows["oracle"] <= rows["compensated"] <= rows["naive"]


def test_saved_ppo_policy_evaluates_again(tmp_path, capsys):
    """``--save`` keeps the policy whole (model and normalisation): ``seadeploy policy eval --policy
    PATH.zip`` on the same scene and seeds gives the PPO row train_ppo printed. Without its
    normalisation, or on the discrete env, it is refused in one line."""
    pytest.importorskip("stable_baselines3")
    import json

    from seadeploy.cli import main as cli
    from seadeploy.envs.train_ppo import main, norm_path

    model = tmp_path / "ppo.zip"
    assert main([str(SCENARIO), "--timesteps", "512", "--envs", "2", "--eval-episodes", "3",
                 "--save", str(model)]) == 0
    out = capsys.readouterr().out
    ppo_row = float(re.search(r"^ppo\s+placement error\s+([\d.]+) ±", out, flags=re.M).group(1))
    assert model.is_file() and json.loads(norm_path(model).read_text())["tau_max_s"] == 150.0
    js = tmp_path / "ev.json"
    assert cli(["policy", "eval", str(SCENARIO), "--policy", str(model), "--action", "continuous",
                "--episodes", "3", "--seed", "1000000", "--set", "ocean.current.direction_deg=0",
                "--current-error", "sheared", "--current-uncertainty", "0.05", "--json", str(js)]) == 0
    assert json.loads(js.read_text())["placement_error_m"]["mean"] == pytest.approx(ppo_row, abs=0.006)
    capsys.readouterr()
    assert cli(["policy", "eval", str(SCENARIO), "--policy", str(model), "--episodes", "1"]) == 2
    assert "--action continuous" in capsys.readouterr().err
    good = model.read_bytes()
    model.write_bytes(b"not a zip")
    assert cli(["policy", "eval", str(SCENARIO), "--policy", str(model), "--action", "continuous",
                "--episodes", "1"]) == 2
    assert "not a saved SB3 model" in capsys.readouterr().err
    model.write_bytes(good)
    norm_path(model).write_text("{}")
    assert cli(["policy", "eval", str(SCENARIO), "--policy", str(model), "--action", "continuous",
                "--episodes", "1"]) == 2
    assert "trained on another observation" in capsys.readouterr().err
    norm_path(model).write_text("not json")
    assert cli(["policy", "eval", str(SCENARIO), "--policy", str(model), "--action", "continuous",
                "--episodes", "1"]) == 2
    assert "is not a saved normalisation" in capsys.readouterr().err
    norm_path(model).unlink()
    assert cli(["policy", "eval", str(SCENARIO), "--policy", str(model), "--action", "continuous",
                "--episodes", "1"]) == 2
    assert "ppo.norm.json is missing" in capsys.readouterr().err
