"""Command line: ``seadeploy validate | run | schema | catalog`` (also ``python -m seadeploy``).

``validate`` and ``run`` take ``--set PATH=VALUE`` (repeatable): a scenario field changed for this
run only, checked against the schema like the file, and reported in the results' ``scenario.set``.

Bad scenario input prints one line ``FILE: FIELD: what is wrong / allowed`` to
stderr and exits with code 2, writing nothing. Ctrl-C (SIGINT), SIGTERM (``kill``, ``timeout``, a
batch system's job limit) and SIGHUP (a closed terminal; not under ``nohup``) stop a command
within a second, with exit code 128 + the signal's number: its worker processes are terminated,
and no partial result or recording is left behind.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import signal
import sys
import threading
from pathlib import Path

from rich.console import Console

__all__ = ["main", "add_set_argument"]

EXIT_BAD_INPUT = 2


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised as an interrupt so that every clean-up an interrupt runs runs
    for it too."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


_STOP_SIGNALS = tuple(getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n))


@contextlib.contextmanager
def _stop_signals_interrupt():
    """SIGTERM and SIGHUP raise :class:`Terminated` in the main thread while this is active
    (Python's default is to die at once, leaving temporary files and orphaned worker processes).
    A signal the caller set to be ignored (``nohup``) stays ignored."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        raise Terminated(signum)

    previous = {}
    for sig in _STOP_SIGNALS:
        if signal.getsignal(sig) is signal.SIG_DFL:
            previous[sig] = signal.signal(sig, handler)
    try:
        yield
    finally:
        for sig, h in previous.items():
            signal.signal(sig, h)


def _err(console: Console, text: str) -> None:
    from rich.markup import escape

    console.print(f"[red]error:[/red] {escape(text)}", highlight=False, soft_wrap=True, emoji=False)


def _load(args):
    """The scenario file with the command line's ``--set PATH=VALUE`` fields written over it:
    ``(scene, {path: value})``."""
    from seadeploy.scenario.load import load_scenario
    from seadeploy.sweep.paths import apply_sets

    return apply_sets(load_scenario(args.file), args.set, file=args.file)


def _cmd_validate(args, out, err) -> int:
    scene, sets = _load(args)
    given = f" with {', '.join(f'{k}={v!r}' for k, v in sets.items())}" if sets else ""
    out.print(f"{args.file}: ok ({scene.scene} scene '{scene.name}'{given})")
    return 0


def _check_output(path: str | None, suffix: str, flag: str):
    if path is None:
        return None
    from seadeploy.scenario.errors import ScenarioError

    p = Path(path)
    if p.suffix != suffix:
        raise ScenarioError(f"{flag} must end in {suffix}", file=path)
    if not p.parent.exists():
        raise ScenarioError(f"directory {p.parent} does not exist", file=path)
    return p


def _cmd_run(args, out, err) -> int:
    from rich.progress import Progress

    from seadeploy.io import write_json_atomic
    from seadeploy.runner import run_scene
    from seadeploy.summary import print_summary

    scene, sets = _load(args)
    results_path = _check_output(args.results, ".json", "--results")
    record_path = _check_output(args.record, ".rrd", "--record")
    recording = contextlib.nullcontext()
    if record_path is not None:
        from seadeploy.record.rerun_recorder import RecorderRerun

        recording = RecorderRerun(record_path, recording_name=scene.name)  # closes whole, or aborts
    with recording as recorder, Progress(console=err, transient=True, disable=not err.is_terminal) as prog:
        task = prog.add_task("simulating", total=None)

        def progress(i, n):
            prog.update(task, completed=i, total=n)

        results = run_scene(scene, seed=args.seed, recorder=recorder, progress=progress)
    if sets:  # the fields the command line changed: the results say which scenario they are of
        results["scenario"]["set"] = sets
    if results_path is not None:
        write_json_atomic(results_path, results)
    print_summary(results, out)
    if results_path is not None:
        out.print(f"results: {results_path}")
    if record_path is not None:
        out.print(f"recording: {record_path} (replay with: rerun {record_path})")
    return 0


def _cmd_schema(args, out, err) -> int:
    from seadeploy.scenario.schema import SCENARIO

    schema = SCENARIO.json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "seadeploy scenario"
    sys.stdout.write(json.dumps(schema, indent=2) + "\n")
    return 0


def _cmd_catalog(args, out, err) -> int:
    from rich.table import Table

    from seadeploy.platforms.catalog import CATALOG

    t = Table("name", "carrier", "kind", "payload (kg)", "energy (kWh)", "speed (m/s)", "cruise (m/s)",
              "depth rating (m)", "endurance (h)", "hotel (W)", "nav drift", title="platform catalog")
    for col in t.columns[:2]:
        col.no_wrap = True
    for e in CATALOG.values():
        t.add_row(e.name, e.label, e.kind, f"{e.payload_kg:g}", f"{e.energy_J / 3.6e6:.2f}",
                  f"{e.speed_min_mps:g}-{e.speed_max_mps:g}", f"{e.cruise_speed_mps:.3f}", f"{e.depth_rating_m:g}",
                  f"{e.endurance_s / 3600:.0f}", f"{e.hotel_power_W:.2f}", f"{e.navigation_drift_fraction:.1%}")
    out.print(t)
    for e in CATALOG.values():
        for key, c in e.corrections.items():
            if c.corrected is not None:
                out.print(f"{e.label} {key}: seed {c.seed!s}; corrected {c.corrected!s}; uses {c.used} - {c.note}")
    return 0


def add_set_argument(p) -> None:
    """``--set PATH=VALUE`` (repeatable) on a sub-command that reads a scenario file."""
    p.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                   help="set a scenario field for this run (repeatable), the path as in error messages "
                        "and sweeps, the value as YAML: e.g. --set fidelity.inflation.element_size_m=4.5e-3")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="seadeploy", description="Plan and simulate underwater capsule deployments.")
    sub = ap.add_subparsers(dest="command", required=True)
    v = sub.add_parser("validate", help="check a scenario file")
    v.add_argument("file")
    add_set_argument(v)
    v.set_defaults(func=_cmd_validate)
    r = sub.add_parser("run", help="run a scenario: summary, results JSON, optional .rrd recording")
    r.add_argument("file")
    r.add_argument("--record", metavar="PATH.rrd", help="write a rerun recording")
    r.add_argument("--results", metavar="PATH.json", default="results.json", help="results file (default results.json)")
    r.add_argument("--seed", type=int, default=None, help="override the scenario's seed")
    add_set_argument(r)
    r.set_defaults(func=_cmd_run)
    s = sub.add_parser("schema", help="print the JSON Schema of the scenario format")
    s.set_defaults(func=_cmd_schema)
    c = sub.add_parser("catalog", help="list the platform catalog and its limits")
    c.set_defaults(func=_cmd_catalog)
    for hook in _extra_commands():
        hook(sub)
    return ap


def _extra_commands():
    """Sub-commands contributed by other subsystems (study, sweep, policy), when present."""
    hooks = []
    for mod, name in (("seadeploy.study.cli", "add_commands"), ("seadeploy.envs.cli", "add_commands"),
                      ("seadeploy.sweep.cli", "add_commands")):
        try:
            m = __import__(mod, fromlist=[name])
        except ModuleNotFoundError as e:
            if e.name and mod.startswith(e.name):
                continue
            raise
        hooks.append(getattr(m, name))
    return hooks


def main(argv=None) -> int:
    from seadeploy.scenario.errors import ScenarioError

    out = Console()
    if not out.is_terminal:
        out = Console(width=max(out.width, 140))  # files and pipes: don't squeeze the tables
    err = Console(stderr=True)
    args = build_parser().parse_args(argv)
    try:
        with _stop_signals_interrupt():
            return args.func(args, out, err)
    except ScenarioError as e:
        _err(err, str(e))
        return EXIT_BAD_INPUT
    except Terminated as e:
        _err(err, f"terminated ({signal.Signals(e.signum).name})")
        return 128 + e.signum
    except KeyboardInterrupt:
        _err(err, "interrupted")
        return 128 + signal.SIGINT


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
