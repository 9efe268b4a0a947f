"""``seadeploy policy eval SCENARIO --policy naive|compensated|insitu|oracle|PATH.zip|module:callable --episodes N``.

Prints mean +- 95 % CI of the placement error (m) and of the episode reward;
``--record PATH.rrd`` writes the first episode as a rerun recording,
``--json PATH.json`` the summary; ``--set PATH=VALUE`` (repeatable) changes a scenario field
for the evaluation, as on ``seadeploy run``.
"""

from __future__ import annotations

__all__ = ["add_commands"]


def add_commands(subparsers) -> None:
    """Add the ``policy`` command group to the ``seadeploy`` CLI."""
    from seadeploy.cli import add_set_argument

    pol = subparsers.add_parser("policy", help="evaluate drop-timing policies in the gymnasium env")
    psub = pol.add_subparsers(dest="policy_command", required=True)
    e = psub.add_parser("eval", help="run a policy over N seeded episodes: mean +- 95% CI")
    e.add_argument("file", metavar="SCENARIO")
    e.add_argument("--policy", default="compensated",
                   help="naive | compensated | insitu | oracle | PATH.zip (a PPO policy saved by "
                        "seadeploy.envs.train_ppo --save) | module:callable (default compensated)")
    e.add_argument("--episodes", type=int, default=20, help="number of episodes (default 20)")
    e.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    e.add_argument("--action", choices=("discrete", "continuous"), default="discrete",
                   help="env variant (default discrete)")
    e.add_argument("--decision-interval", type=float, default=1.0, metavar="S",
                   help="discrete decision interval (s)")
    e.add_argument("--current-uncertainty", type=float, default=None, metavar="MPS",
                   help="1-sigma error of the forecast current per component (m/s); default scenario's")
    e.add_argument("--current-error", choices=("uniform", "sheared"), default="uniform",
                   help="forecast-error model: one offset at all depths, or linear in depth (default uniform)")
    e.add_argument("--feedback", choices=("landed", "release"), default="landed",
                   help="when a capsule's landing error is observed (default: once it has landed)")
    e.add_argument("--nav-drift", type=float, default=None, metavar="FRACTION",
                   help="navigation drift fraction of distance (default catalog/scenario)")
    e.add_argument("--uicsa", metavar="JSON", default=None,
                   help='targets from a UICSA layout, e.g. \'{"origin_m": [0, 300], "design_frequency_Hz": 500}\'')
    e.add_argument("--coarray-penalty", type=float, default=0.0, metavar="W",
                   help="(UICSA) end-of-episode weight of the lost contiguous co-array fraction")
    e.add_argument("--descent", choices=("terminal", "dynamic"), default=None, help="descent tier override")
    e.add_argument("--record", metavar="PATH.rrd", help="record the first episode")
    e.add_argument("--json", metavar="PATH.json", help="write the summary as JSON")
    add_set_argument(e)
    e.set_defaults(func=_cmd_eval)


def _cmd_eval(args, out, err) -> int:
    from seadeploy.cli import _check_output, _load
    from seadeploy.envs.baselines import make_policy
    from seadeploy.envs.drop_timing import DropTimingEnv
    from seadeploy.envs.evaluate import evaluate
    from seadeploy.scenario.errors import ScenarioError
    from seadeploy.scenario.schema import MissionScene

    if args.episodes < 1:
        raise ScenarioError("--episodes must be >= 1")
    record_path = _check_output(args.record, ".rrd", "--record")
    json_path = _check_output(args.json, ".json", "--json")
    scene, sets = _load(args)
    if not isinstance(scene, MissionScene):
        raise ScenarioError(f"policy eval needs a mission scene, got the {scene.scene} scene "
                            f"'{scene.name}'", file=args.file, field="scene")
    try:
        policy = make_policy(args.policy)
    except (ValueError, ImportError, AttributeError) as e:
        raise ScenarioError(f"--policy: {e}") from None
    if getattr(policy, "action_type", args.action) != args.action:
        raise ScenarioError(f"--policy {args.policy}: the policy acts on the {policy.action_type} env "
                            f"(--action {policy.action_type})")
    uicsa = None
    if args.uicsa is not None:
        import json

        from pydantic import ValidationError

        from seadeploy.sensing.layout import UicsaLayoutSpec

        try:
            uicsa = UicsaLayoutSpec.model_validate(json.loads(args.uicsa))
        except json.JSONDecodeError as e:
            raise ScenarioError(f"--uicsa: not JSON: {e}") from None
        except ValidationError as e:
            first = e.errors()[0]
            where = ".".join(str(x) for x in first["loc"])
            raise ScenarioError(f"--uicsa: {where + ': ' if where else ''}{first['msg']}") from None
    env = DropTimingEnv(scene, action_type=args.action, decision_interval_s=args.decision_interval,
                        current_uncertainty_mps=args.current_uncertainty, current_error=args.current_error,
                        landing_feedback=args.feedback, navigation_drift_fraction=args.nav_drift,
                        descent=args.descent, uicsa=uicsa, coarray_penalty=args.coarray_penalty)
    recorder = None
    if record_path is not None:
        from seadeploy.record.rerun_recorder import RecorderRerun

        recorder = RecorderRerun(record_path, recording_name=f"{env.params.scene.name}_{args.policy}")
    try:
        ev = evaluate(env, policy, args.episodes, seed=args.seed, recorder=recorder)
        if recorder is not None:
            recorder.close()
    except BaseException:
        if recorder is not None:
            recorder.abort()
        raise
    s = ev.summary()
    if sets:
        s["set"] = sets
    e, r = s["placement_error_m"], s["reward"]
    out.print(f"policy {s['policy']} on {env.params.scene.name} ({args.action}, {s['episodes']} episodes, "
              f"seeds {args.seed}..{args.seed + args.episodes - 1})")
    if sets:
        out.print("set: " + ", ".join(f"{k}={v!r}" for k, v in sets.items()), highlight=False)
    out.print(f"placement error: {e['mean']:.3f} ± {e['ci95']:.3f} m (95% CI)")
    out.print(f"episode reward:  {r['mean']:.4f} ± {r['ci95']:.4f} (95% CI)")
    out.print(f"capsules released: {s['capsules_released']}, left per episode: {s['capsules_left_mean']:.2f}")
    if "coarray_contiguous_mean" in s:
        out.print(f"co-array contiguous lags: {s['coarray_contiguous_mean']:.2f} of {s['coarray_contiguous_design']}")
    if json_path is not None:
        from seadeploy.io import write_json_atomic

        write_json_atomic(json_path, s)
        out.print(f"summary: {json_path}")
    if record_path is not None:
        out.print(f"recording: {record_path} (replay with: rerun {record_path})")
    return 0
