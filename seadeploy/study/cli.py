"""``seadeploy study accuracy FILE [--out DIR] [--repeats N] [--quick] [--recommend QTY=TOL ...]
[--set PATH=VALUE ...]``."""

from __future__ import annotations

__all__ = ["add_commands"]


def _cmd_accuracy(args, out, err) -> int:
    from rich.progress import Progress

    from seadeploy.cli import _load
    from seadeploy.scenario.errors import ScenarioError
    from seadeploy.study.accuracy import QUANTITIES, default_ladder, recommend, run_study
    from seadeploy.study.report import study_table, write_study

    scene, sets = _load(args)
    if scene.scene not in ("inflation", "mission"):
        raise ScenarioError("the accuracy study runs inflation and mission scenes", file=args.file, field="scene")
    budget = {}
    for item in args.recommend or []:
        q, _, tol = item.partition("=")
        if q not in QUANTITIES:
            raise ScenarioError(f"--recommend: unknown quantity '{q}'; allowed: {', '.join(QUANTITIES)}")
        try:
            budget[q] = float(tol)
        except ValueError:
            raise ScenarioError(f"--recommend {item}: the tolerance must be a number") from None
    rungs = default_ladder(quick=args.quick, tiers=tuple(args.tiers.split(",")))
    if not rungs:
        raise ScenarioError(f"--tiers {args.tiers}: no rungs (available tiers: lumped, membrane)")
    with Progress(console=err, transient=True) as prog:
        task = prog.add_task("accuracy study", total=len(rungs))

        def progress(i, n, label):
            prog.update(task, completed=i, description=label)

        study = run_study(scene, rungs=rungs, repeats=args.repeats, progress=progress)
    study.set = sets
    out.print(study_table(study))
    for fam, orders in study.orders.items():
        out.print(f"observed order, {fam}: " + ", ".join(
            f"{q} {'-' if v is None else f'{v:.2f}'}" for q, v in orders.items()))
    if budget:
        best = recommend(study, budget)
        out.print("recommended: " + (best.label + f" ({best.wall_s:.4f} s)" if best else
                                     "no rung meets the budget"))
    if args.out:
        paths = write_study(study, args.out)
        out.print("wrote " + ", ".join(str(p) for p in paths.values()))
    return 0


def add_commands(sub) -> None:
    st = sub.add_parser("study", help="studies across fidelities")
    ss = st.add_subparsers(dest="study", required=True)
    a = ss.add_parser("accuracy", help="error vs wall time across the fidelity ladder")
    a.add_argument("file")
    a.add_argument("--out", metavar="DIR", help="write accuracy.{json,csv,png} here")
    a.add_argument("--repeats", type=int, default=2, help="timed repeats per rung after the first (default 2)")
    a.add_argument("--quick", action="store_true", help="a shorter ladder")
    a.add_argument("--tiers", default="lumped",
                   help="tiers on the ladder, e.g. lumped,membrane (default lumped; the membrane rungs are slow)")
    a.add_argument("--recommend", action="append", metavar="QTY=TOL",
                   help="pick the cheapest rung meeting this error budget (repeatable)")
    from seadeploy.cli import add_set_argument

    add_set_argument(a)
    a.set_defaults(func=_cmd_accuracy)
