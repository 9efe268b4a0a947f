"""Train PPO (stable-baselines3, extra ``rl``) on the continuous drop-timing env and place it
between the baselines.

Usage (``pip install -e .[rl]``; torch 2.13.0 CPU)::

    python -m seadeploy.envs.train_ppo [SCENARIO] --timesteps 200000 --eval-episodes 50

The example scene is the given scenario (default the shipped transect) with
its current turned to flow *along* the path (``--current-direction``, deg), so
the timing decides most of the placement error, and an uncertain forecast
(``--current-uncertainty`` m/s per component) whose error varies with depth
(``--current-error sheared``, :mod:`seadeploy.envs.currents`; with ``uniform``
the ground speed gives the column's error away and the ``insitu`` baseline is
the oracle): the naive policy misses by the whole drift, the drift-compensated
one by the forecast error, ``insitu`` by the part of it its own depth does not
show, the oracle only by the cross-track part of the true current (and
navigation drift). PPO sees
the same observation as the baselines (normalised with ``VecNormalize``), acts
through ``RescaleAction`` on ``[-1, 1]``, and is evaluated deterministically on
held-out seeds (``--eval-seed``, the same seeds for every policy: a paired
comparison). ``--feedback release`` lets the carrier know each capsule's
landing error at release (an acoustic fix on the falling capsule), which is
what a learned policy can exploit to correct the forecast; the default
``landed`` reveals it only after the fall (~10 minutes, ~10 capsules later).

Prints one line per policy: placement error and episode reward, mean ± 95 % CI.
``--save PATH.zip`` keeps the trained policy: the SB3 model, and beside it ``PATH.norm.json``
(the observation's normalisation and the action's ``tau`` range, without which the model's
actions mean nothing). ``seadeploy policy eval SCENARIO --policy PATH.zip --action continuous``
evaluates it again (:meth:`PolicySB3.load`).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

__all__ = ["PolicySB3", "example_scene", "main", "norm_path", "save_policy"]


def example_scene(scenario, direction_deg: float):
    """The scenario with its current turned to ``direction_deg`` (deg clockwise from north)."""
    from seadeploy.envs.core import load_mission_scene
    from seadeploy.scenario.load import parse_scenario

    scene = load_mission_scene(scenario)
    data = scene.model_dump(mode="json")
    data["ocean"]["current"]["direction_deg"] = direction_deg
    return parse_scenario(data)


class PolicySB3:
    """A trained SB3 model as a drop-timing policy (``reset``/``act``): normalises the observation
    with the training statistics and maps the ``[-1, 1]`` action back to ``tau`` seconds (over the
    training env's ``tau`` range when given, else the env's own), within the env's range."""

    name = "ppo"
    action_type = "continuous"

    def __init__(self, model, obs_rms, *, clip_obs: float = 10.0, epsilon: float = 1e-8,
                 tau_max_s: float | None = None):
        self.model = model
        self.mean = np.asarray(obs_rms.mean, dtype=np.float64)
        self.std = np.sqrt(np.asarray(obs_rms.var, dtype=np.float64) + epsilon)
        self.clip_obs = clip_obs
        self.trained_tau_max = tau_max_s
        self.tau_max = None
        self.tau_env = None

    @classmethod
    def load(cls, path) -> PolicySB3:
        """The policy ``--save`` wrote: ``PATH.zip`` and its ``PATH.norm.json``."""
        try:
            from stable_baselines3 import PPO
        except ImportError:
            raise ImportError("a saved PPO policy needs the 'rl' extra: pip install -e .[rl]") from None
        from seadeploy.envs.core import OBS_NAMES

        p, n = Path(path), norm_path(path)
        if not p.is_file():
            raise ValueError(f"{path}: no such model file")
        if not n.is_file():
            raise ValueError(f"{path}: its normalisation {n.name} is missing (train_ppo --save writes both)")
        try:
            d = json.loads(n.read_text())
            if d.get("obs_names") != list(OBS_NAMES):
                raise ValueError(f"{path}: trained on another observation ({n.name}: obs_names)")
            rms = SimpleNamespace(mean=d["obs_mean"], var=d["obs_var"])
            kw = dict(clip_obs=float(d["clip_obs"]), epsilon=float(d["epsilon"]), tau_max_s=float(d["tau_max_s"]))
        except (json.JSONDecodeError, KeyError, TypeError, AttributeError) as e:
            raise ValueError(f"{path}: {n.name} is not a saved normalisation ({type(e).__name__}: {e})") from None
        try:
            model = PPO.load(str(p), device="cpu")
        except Exception as e:  # SB3 raises what its zip and torch readers raise
            raise ValueError(f"{path}: not a saved SB3 model ({type(e).__name__}: {e})") from None
        return cls(model, rms, **kw)

    def reset(self, env) -> None:
        p = env.unwrapped.params
        if p.action_type != "continuous":
            raise ValueError("a PPO policy acts on the continuous env (action_type='continuous')")
        self.tau_env = p.tau_max_s
        self.tau_max = self.trained_tau_max or p.tau_max_s

    def act(self, obs):
        x = np.clip((np.asarray(obs, np.float64) - self.mean) / self.std, -self.clip_obs, self.clip_obs)
        a, _ = self.model.predict(x.astype(np.float32), deterministic=True)
        u = float(np.clip(np.asarray(a).reshape(-1)[0], -1.0, 1.0))
        return np.array([min(0.5 * (u + 1.0) * self.tau_max, self.tau_env)], dtype=np.float32)


def norm_path(model_path) -> Path:
    """``run/ppo.zip`` -> ``run/ppo.norm.json``: where a saved model's normalisation lies."""
    p = Path(model_path)
    return p.with_name((p.name[:-4] if p.name.endswith(".zip") else p.name) + ".norm.json")


def save_policy(model, vec, path, *, tau_max_s: float, meta: dict) -> None:
    """The model at ``path`` (``.zip``) and its normalisation beside it, both whole or neither."""
    from seadeploy.envs.core import OBS_NAMES
    from seadeploy.io import write_json_atomic

    p = Path(path)
    if p.suffix != ".zip":
        raise ValueError(f"--save {path}: expected a .zip path")
    tmp = p.with_name(f".{p.name}.part.zip")
    try:
        model.save(str(tmp))
        write_json_atomic(norm_path(p), {
            "obs_names": list(OBS_NAMES), "obs_mean": np.asarray(vec.obs_rms.mean).tolist(),
            "obs_var": np.asarray(vec.obs_rms.var).tolist(), "clip_obs": float(vec.clip_obs),
            "epsilon": float(vec.epsilon), "tau_max_s": float(tau_max_s), **meta})
        os.replace(tmp, p)
    finally:
        if tmp.exists():
            tmp.unlink()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Train PPO on seadeploy/DropTimingContinuous-v0 and compare.")
    ap.add_argument("scenario", nargs="?", default=None, help="scenario file (default: shipped transect)")
    ap.add_argument("--timesteps", type=int, default=200_000)
    ap.add_argument("--envs", type=int, default=8, help="parallel envs (SyncVectorEnv)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--eval-episodes", type=int, default=50)
    ap.add_argument("--eval-seed", type=int, default=1_000_000)
    ap.add_argument("--current-direction", type=float, default=0.0)
    ap.add_argument("--current-uncertainty", type=float, default=0.05)
    ap.add_argument("--current-error", choices=("uniform", "sheared"), default="sheared")
    ap.add_argument("--feedback", choices=("landed", "release"), default="landed")
    ap.add_argument("--tau-max", type=float, default=150.0, help="largest tau (s)")
    ap.add_argument("--save", metavar="PATH.zip", default=None,
                    help="save the trained policy (PATH.zip and PATH.norm.json; evaluate with "
                         "seadeploy policy eval SCENARIO --policy PATH.zip --action continuous)")
    args = ap.parse_args(argv)
    if args.save and not args.save.endswith(".zip"):
        print(f"--save {args.save}: expected a .zip path", file=sys.stderr)
        return 2

    try:
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
    except ImportError:  # pragma: no cover - optional extra
        print("this example needs the 'rl' extra: pip install -e .[rl]", file=sys.stderr)
        return 2
    import gymnasium as gym
    import torch

    from seadeploy.envs.baselines import make_policy
    from seadeploy.envs.drop_timing import DropTimingEnv, default_scenario_path
    from seadeploy.envs.evaluate import evaluate

    torch.set_num_threads(1)
    scene = example_scene(args.scenario or default_scenario_path(), args.current_direction)
    opts = dict(action_type="continuous", current_uncertainty_mps=args.current_uncertainty,
                current_error=args.current_error,
                landing_feedback=args.feedback, tau_max_s=args.tau_max)

    def make():
        env = DropTimingEnv(scene, **opts)
        env = gym.wrappers.TimeLimit(env, max_episode_steps=1000)
        # float32 bounds, as the env's action space (Python floats make gymnasium warn of a cast)
        return gym.wrappers.RescaleAction(env, np.float32(-1.0), np.float32(1.0))

    vec = VecNormalize(DummyVecEnv([make for _ in range(args.envs)]), norm_obs=True, norm_reward=False)
    vec.seed(args.seed)
    model = PPO("MlpPolicy", vec, seed=args.seed, n_steps=256, batch_size=256, learning_rate=3e-4,
                gamma=0.99, gae_lambda=0.95, ent_coef=0.0, policy_kwargs=dict(net_arch=[64, 64]), verbose=0,
                device="cpu")
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.timesteps)
    train_s = time.perf_counter() - t0
    if args.save:
        save_policy(model, vec, args.save, tau_max_s=args.tau_max, meta={
            "scenario": scene.name, "current_direction_deg": args.current_direction,
            "current_uncertainty_mps": args.current_uncertainty, "current_error": args.current_error,
            "landing_feedback": args.feedback, "timesteps": args.timesteps, "seed": args.seed})
    ppo = PolicySB3(model, vec.obs_rms, clip_obs=vec.clip_obs, epsilon=vec.epsilon)

    env = DropTimingEnv(scene, **opts)
    print(f"scene {scene.name}, current toward {args.current_direction:g} deg, {args.current_error} error "
          f"{args.current_uncertainty:g} m/s, feedback {args.feedback}; PPO {args.timesteps} steps in "
          f"{train_s:.0f} s; eval {args.eval_episodes} episodes from seed {args.eval_seed}")
    rows = []
    for name, pol in (("naive", make_policy("naive")), ("compensated", make_policy("compensated")),
                      ("ppo", ppo), ("insitu", make_policy("insitu")), ("oracle", make_policy("oracle"))):
        s = evaluate(env, pol, args.eval_episodes, seed=args.eval_seed).summary()
        rows.append(s)
        e, r = s["placement_error_m"], s["reward"]
        print(f"{name:12s} placement error {e['mean']:7.2f} ± {e['ci95']:5.2f} m   "
              f"reward {r['mean']:8.3f} ± {r['ci95']:.3f}   capsules left {s['capsules_left_mean']:.2f}")
    naive, oracle = rows[0]["placement_error_m"]["mean"], rows[4]["placement_error_m"]["mean"]
    p = rows[2]["placement_error_m"]["mean"]
    if naive > oracle:
        print(f"PPO closes {(naive - p) / (naive - oracle):.0%} of the naive -> oracle error gap")
    return 0


if __name__ == "__main__":
    sys.exit(main())
