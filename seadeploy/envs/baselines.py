"""Baseline drop-timing policies: naive, drift-compensated and oracle.

A policy has ``reset(env)`` (called after each ``env.reset``, with the
unwrapped :class:`~seadeploy.envs.drop_timing.DropTimingEnv`) and
``act(obs) -> action``. The three baselines differ only in the along-track
offset ``ds_k`` between target ``k`` and its release point, chosen at reset:

- :class:`PolicyNaive`: ``ds = 0``, release when the carrier believes it is
  abeam the target (for a UDSN line: a fixed interval, spacing / ground speed).
- :class:`PolicyCompensated`: ``ds`` from the *forecast* current and the
  scene's descent model (the mission planner's fixed point,
  :func:`seadeploy.envs.core.release_arcs`), i.e. what the carrier can know.
- :class:`PolicyInSitu`: the compensated baseline corrected by the current the
  carrier measures where it is: its ground speed minus the forecast's gives the
  along-track error of the forecast at its depth, taken as the error of the
  whole fall column (exact for the depth-uniform forecast error the mission
  model draws; this is what a learned policy can find in the observation).
- :class:`PolicyOracle`: the same with the episode's *true* current: an upper
  bound for any policy that, like the carrier, cannot see its navigation drift
  or leave its path (the cross-track drift remains).

From the observation they read the arc to the next target, the ground speed
and the capsules left; the discrete variant releases at the decision step
nearest the release point (``along - ds < g dt / 2``), the continuous one
asks for ``tau = (along - ds) / g``.
"""

from __future__ import annotations

import math

import numpy as np

from seadeploy.envs import core

__all__ = ["PolicyNaive", "PolicyCompensated", "PolicyInSitu", "PolicyOracle", "BASELINES", "make_policy"]

_I = {n: i for i, n in enumerate(core.OBS_NAMES)}


class _PolicyOffsets:
    name = "offsets"

    def __init__(self):
        self.offsets_m = np.zeros(0)
        self.params = None

    def _offsets(self, env) -> np.ndarray:
        raise NotImplementedError

    def reset(self, env) -> None:
        env = env.unwrapped
        self.params = env.params
        self.offsets_m = np.asarray(self._offsets(env), dtype=float)

    def act(self, obs):
        p = self.params
        left = int(round(float(obs[_I["capsules_left"]])))
        k = p.n_capsules - left
        if k >= p.n_capsules:
            return 0 if p.action_type == "discrete" else np.zeros(1, dtype=np.float32)
        d = float(obs[_I["along_track_m"]]) - self.offsets_m[k]
        g = math.hypot(float(obs[_I["vx_mps"]]), float(obs[_I["vy_mps"]]))
        if p.action_type == "discrete":
            return int(d < 0.5 * g * p.decision_interval_s)
        tau = min(max(d / g, 0.0), p.tau_max_s) if g > 0 else 0.0
        return np.array([tau], dtype=np.float32)

    __call__ = act


class PolicyNaive(_PolicyOffsets):
    """Release abeam each target (no drift compensation)."""

    name = "naive"

    def _offsets(self, env):
        return np.zeros(env.params.n_capsules)


class PolicyCompensated(_PolicyOffsets):
    """Release where the forecast drift (descent model) carries the capsule onto the target."""

    name = "compensated"

    def _offsets(self, env):
        p = env.params
        return p.targets_s_m - core.release_arcs(p, p.world.forecast)


class PolicyOracle(_PolicyOffsets):
    """Like :class:`PolicyCompensated` with the true current of the episode."""

    name = "oracle"

    def _offsets(self, env):
        p = env.params
        return p.targets_s_m - core.release_arcs(p, env.episode.truth)


class PolicyInSitu(PolicyCompensated):
    """Drift-compensated, with the along-track forecast error measured from the ground speed."""

    name = "insitu"

    def act(self, obs):
        p = self.params
        left = int(round(float(obs[_I["capsules_left"]])))
        k = p.n_capsules - left
        if k >= p.n_capsules:
            return super().act(obs)
        w = p.world
        v = np.array([float(obs[_I["vx_mps"]]), float(obs[_I["vy_mps"]])])
        g = float(np.hypot(*v))
        t = v / g
        depth = float(obs[_I["depth_m"]])
        seabed = float(w.bathymetry.depth_at(np.array([float(obs[_I["x_m"]]), float(obs[_I["y_m"]])])))
        cf = w.forecast.velocity_at(np.array([depth]), seabed)[0]
        cross = cf[0] * t[1] - cf[1] * t[0]
        g_forecast = float(cf @ t) + math.sqrt(w.speed_mps**2 - cross**2)
        # the forecast's along-track error at the carrier's depth, carried over the whole column
        shift = (g - g_forecast) * float(obs[_I["fall_time_s"]])
        saved = self.offsets_m[k]
        self.offsets_m[k] = saved + shift
        try:
            return super().act(obs)
        finally:
            self.offsets_m[k] = saved


BASELINES = {"naive": PolicyNaive, "compensated": PolicyCompensated, "insitu": PolicyInSitu,
             "oracle": PolicyOracle}


class _PolicyCallable:
    """Wrap a plain ``obs -> action`` callable."""

    def __init__(self, fn, name):
        self.fn = fn
        self.name = name

    def reset(self, env):
        if hasattr(self.fn, "reset"):
            self.fn.reset(env)

    def act(self, obs):
        return self.fn(obs)


def make_policy(spec: str):
    """A baseline by name, a saved PPO policy (``PATH.zip``), or ``module:attr``: a class/factory
    returning a policy (``reset``/``act``), or a plain ``obs -> action`` callable."""
    if spec in BASELINES:
        return BASELINES[spec]()
    if spec.endswith(".zip"):  # a PPO policy saved by ``python -m seadeploy.envs.train_ppo --save``
        from seadeploy.envs.train_ppo import PolicySB3

        return PolicySB3.load(spec)
    if ":" not in spec:
        raise ValueError(f"unknown policy '{spec}': use one of {', '.join(BASELINES)} or module:callable")
    import importlib

    mod, _, attr = spec.partition(":")
    obj = importlib.import_module(mod)
    for part in attr.split("."):
        obj = getattr(obj, part)
    if isinstance(obj, type):
        obj = obj()
    if hasattr(obj, "act") and hasattr(obj, "reset"):
        return obj
    if callable(obj):
        return _PolicyCallable(obj, spec)
    raise ValueError(f"{spec} is neither a policy (reset/act) nor a callable")
