"""Regenerate docs/accuracy.md (table + plot) from the accuracy study of the seed-tube scene.

Run: ``python tools/make_accuracy_doc.py [--scene FILE] [--tiers lumped,membrane] [--quick] [--repeats N]``
(the shipped page: ``--scene scenarios/seed_tube_membrane.yaml --tiers lumped,membrane --quick --repeats 1``,
~20 minutes; ``--from-json docs/accuracy.json`` re-renders it without running).
Writes docs/accuracy.{md,png,csv,json}. The same study is ``seadeploy study accuracy FILE --out DIR``.
"""

from __future__ import annotations

import argparse
import datetime
import json
import platform
import sys
from pathlib import Path

from seadeploy.io import write_text_atomic
from seadeploy.physics.inflation.base import UNFOLDED_FRACTION
from seadeploy.scenario.load import load_scenario
from seadeploy.study.accuracy import RungResult, StudyResult, default_ladder, recommend, run_study
from seadeploy.study.report import write_study

ROOT = Path(__file__).resolve().parents[1]


def _f(v, fmt):
    return "-" if v is None else fmt.format(v)


def _command(argv: list[str]) -> str:
    """The command line that ran the study (a --from-json re-render names the study's own run)."""
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
            continue
        if a == "--from-json":
            skip = True
            continue
        if not a.startswith("--from-json="):
            out.append(a)
    return " ".join(out)


def _elevation_deg(rung) -> float:
    """Angle of the far-end rigid set above the tube frame's x-y plane (the inlet's axis), deg."""
    import math

    x, y, z = rung.sensor_positions_m[-1]
    return math.degrees(math.atan2(z, math.hypot(x, y)))


def _reading(study, scene) -> list[str]:
    """What the table says, from its own numbers."""
    lumped = [r for r in study.rungs if r.label.startswith("lumped")]
    mem = [r for r in study.rungs if r.label.startswith("membrane") and r.deploy_time_s is not None]
    out = ["Reading it:", ""]
    if lumped:
        out.append("- The lumped tier's deploy time is the same at every step (slack steps land on the fill "
                   "event); its tie-release times converge at first order in the taut-phase step.")
    if lumped and mem:
        from seadeploy.payload.tube import TubeSpec
        from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
        from seadeploy.physics.inflation.membrane.tier import straight_tube_volume_m3
        from seadeploy.study.accuracy import study_inputs

        tube, _c, inflow, _e, _t = study_inputs(scene)
        tube = tube if isinstance(tube, TubeSpec) else TubeSpec()
        ref = mem[-1]
        h = ref.h if ref.h_name == "element_size_m" else InflationMembraneSpec().element_size_m
        v_straight = straight_tube_volume_m3(tube, InflationMembraneSpec(element_size_m=h),
                                             tube.tie_release_pressure_Pa)
        v_round = sum(tube.chamber_volumes_m3())
        dl = lumped[-1].deploy_time_s
        out.append(
            f"- Lumped against membrane: the lumped deploy time {dl:.2f} s is "
            f"{100 * (dl / ref.deploy_time_s - 1):+.1f} % off the membrane reference {ref.deploy_time_s:.2f} s. "
            f"The lumped tier fills each chamber to the round cylinder's volume ({v_round * 1e6:.1f} cm^3 in "
            f"all); the membrane's seamed, clamped ends and fold ties pinch flat: its straight tube holds "
            f"{v_straight * 1e6:.1f} cm^3 at the tie pressure (static solve at h = {h * 1e3:g} mm), and "
            "the folds open only once the pressure overcomes them.")
        ts = [r.deploy_time_s for r in mem]
        out.append(
            f"- Across the membrane rungs the deploy time spans {min(ts):.2f}-{max(ts):.2f} s "
            f"({100 * (max(ts) / min(ts) - 1):.1f} %). Unfolding is path-dependent (each fold opens when the "
            "pressure overcomes it, then the pressure drops while the opened length fills), so it does not "
            "fall monotonically with h or dt and a fitted order of the membrane deploy time means little; "
            "the integrators' own orders are verified on a smooth case "
            "(tests/membrane/test_time_order.py: backward Euler 1, BDF2 2).")
        stuck = [r for r in study.rungs if r.label.startswith("membrane") and r.deploy_time_s is None]
        for r in stuck:
            reach = r.extension_m
            out.append(
                f"- {r.label} did not deploy: its ties released at "
                f"{', '.join(f'{t:.2f}' for t in r.tie_release_times_s)} s, the pressure rose to "
                f"{r.peak_pressure_Pa / 1e3:.0f} kPa, and the tube stayed folded below the deploy volume "
                f"to the end of the run (far end {100 * reach:.1f} cm from the inlet)."
                if reach is not None else f"- {r.label} did not deploy.")
        reach = ref.extension_m
        if reach is not None:
            straight = reach >= UNFOLDED_FRACTION * tube.length_m
            out.append(
                f"- Shape: 'deployed' is judged by volume and pressure; at that moment the reference's far end is "
                f"{100 * reach:.1f} cm from the inlet of the {100 * tube.length_m:.0f} cm tube (rungs: "
                + ", ".join(f"{100 * r.extension_m:.1f}" for r in mem if r.extension_m is not None)
                + (f" cm): the tube lies straight, but its far end stands {_elevation_deg(ref):.0f} deg above the "
                   "inlet's clamp line (the clamp is a hinge: film carries no moment, and the Z-fold's layers "
                   "open in their stacking direction), where the lumped tier lays it along the inlet's axis; "
                   "the sensor error column measures that direction." if straight else
                   " cm): inflated, but its axis still folded. The lumped tier lays it straight, so the "
                   "sensor error column mostly measures that."))
        unf = [(r.label, r.unfolded_time_s) for r in mem if r.unfolded_time_s is not None]
        out.append("- Unfolded (far end at 90 % of the tube length from the inlet, `inflation.unfolded_time_s`): "
                   + (", ".join(f"{lab} at {t:.2f} s" for lab, t in unf) if unf else
                      "no membrane rung, within its run (each ends at deployment)") + ".")
        pen = [(r.label, r.penetrated_faces) for r in study.rungs if r.penetrated_faces]
        if pen:
            out.append(
                "- Self-penetration at the end of the run (faces whose outer side lies inside the tube or "
                "inside out, `inflation.penetrated_faces`): " + ", ".join(f"{lab}: {n}" for lab, n in pen)
                + ". Film went through film where no contact guards it (the penalty contact's node-to-face "
                "pairs; with the barrier, the two sheets of a thin folded chamber unless "
                "`contact_guard_sheets`); penetrated layers can lock each other folded (README, Inflation).")
        else:
            out.append("- Self-penetration (faces whose outer side lies inside the tube or inside out, "
                       "`inflation.penetrated_faces`, by winding number): none in any rung at the end. "
                       "The barrier guards every pair but the two sheets of a thin folded chamber, which "
                       "can cross each other while folded and uncross as it fills (guarded with "
                       "`contact_guard_sheets`, README, Inflation).")
        loose = [r for r in mem if r.family == "membrane bdf2 tol"]
        for r in loose:
            base = next((b for b in mem if b.label == r.label.removesuffix(" Newton tol x10")), None)
            if base is None or base.deploy_time_s is None:
                continue
            out.append(
                f"- Newton's tolerances 10x looser ({r.label}: force residual 1e-2 of its scale, "
                f"control volumes 10 Pa, against 1e-3 and 1 Pa): {r.newton_iterations} Newton iterations "
                f"against {base.newton_iterations}, {r.wall_s:.0f} s against {base.wall_s:.0f} s; it "
                f"deploys at {r.deploy_time_s:.3f} s against {base.deploy_time_s:.3f} s "
                f"({100 * (r.deploy_time_s / base.deploy_time_s - 1):+.2f} %; the membrane rungs span "
                f"{100 * (max(ts) / min(ts) - 1):.1f} %). A scene can set `newton_force_rtol` and "
                "`newton_pressure_tol_Pa` so (each step's pressure is then good to ~10 Pa, its volume to "
                "~10 Pa / K).")
        w = [r.wall_s for r in mem]
        out.append(f"- Cost: membrane rungs take {min(w):.0f}-{max(w):.0f} s of wall time against "
                   f"{max(r.wall_s for r in lumped) * 1e3:.1f} ms for the lumped tier.")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scene", default=str(ROOT / "scenarios" / "seed_tube.yaml"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--tiers", default="lumped")
    ap.add_argument("--from-json", default=None,
                    help="re-render the page from a saved study (docs/accuracy.json) instead of running it")
    args = ap.parse_args()
    scene = load_scenario(args.scene)
    if args.from_json:
        d = json.loads(Path(args.from_json).read_text())
        study = StudyResult(d["scene"], d["reference"], [RungResult(**r) for r in d["rungs"]], d["orders"])
    else:
        study = run_study(scene, rungs=default_ladder(quick=args.quick, tiers=tuple(args.tiers.split(","))),
                          repeats=args.repeats,
                          progress=lambda i, n, label: print(f"[{i}/{n}] {label}", flush=True))
    out = ROOT / "docs"
    write_study(study, out)
    lines = [
        "# What accuracy costs: the seed tube across the fidelity ladder",
        "",
        f"Scene: `{Path(args.scene).relative_to(ROOT) if Path(args.scene).is_absolute() else args.scene}`. "
        f"Reference (finest rung): **{study.reference}**. Wall time is the median of {args.repeats} runs after a "
        "short compile / cache-load run, on this project's 2-core machine "
        f"({platform.processor() or platform.machine()}, {datetime.date.today().isoformat()}).",
        f"Regenerated by `python tools/make_accuracy_doc.py {_command(sys.argv[1:])}` "
        "(the same study: `seadeploy study accuracy FILE --out DIR [--tiers lumped,membrane] [--quick]`).",
        "",
        "| rung | wall (s) | compile (s) | deploy (s) | deploy err (rel) | tie err (s) | sensor err (m) | "
        "peak p err (rel) | Newton | cuts | Pareto |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in study.rungs:
        e = r.errors
        lines.append(
            f"| {r.label} | {r.wall_s:.4f} | {r.compile_s:.2f} | {_f(r.deploy_time_s, '{:.3f}')} | "
            f"{_f(e.get('deploy_time_s'), '{:.2e}')} | {_f(e.get('tie_release_times_s'), '{:.2e}')} | "
            f"{_f(e.get('sensor_positions_m'), '{:.2e}')} | {_f(e.get('peak_pressure_Pa'), '{:.2e}')} | "
            f"{_f(r.newton_iterations, '{:d}')} | {_f(r.step_cuts, '{:d}')} | {'yes' if r.pareto else ''} |")
    lines += ["", "Observed convergence orders (least squares, log error vs log h, against each family's finest):", ""]
    for fam, orders in study.orders.items():
        lines.append(f"- {fam}: " + ", ".join(f"{q} {_f(v, '{:.2f}')}" for q, v in orders.items()))
    best = recommend(study, {"deploy_time_s": 0.02})
    lines += ["", f"Cheapest rung within 2 % deploy-time error: **{best.label if best else 'none'}**.", "",
              "![error vs wall time](accuracy.png)", "",
              *_reading(study, scene), ""]
    write_text_atomic(out / "accuracy.md", "\n".join(lines))
    print(f"wrote {out / 'accuracy.md'}")


if __name__ == "__main__":
    main()
