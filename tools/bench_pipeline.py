"""Benchmark: wall time of the shipped UDSN mission and of a 100-capsule variant.

Run: ``python tools/bench_pipeline.py [--repeats 3] [--inflation scene|lumped|membrane]``. Prints the median wall time
of each case (after one warm-up run). The 100-capsule variant is flown twice:
on a flat seabed (identical capsules share one inflation+anchoring run) and on
a sloping grid seabed (every capsule lands at its own depth: no sharing).
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time
from pathlib import Path

import yaml

from seadeploy.mission.run import run_mission
from seadeploy.scenario.load import parse_scenario

ROOT = Path(__file__).resolve().parents[1]


def _variant(base: dict, n: int, *, sloping: bool) -> dict:
    d = copy.deepcopy(base)
    d["name"] = f"udsn_{n}{'_sloping' if sloping else ''}"
    d["payload"]["count"] = n
    d["platform"]["overrides"] = {"payload_kg": 3.0 * n + 1.0}
    d["path"]["waypoints_m"] = [[0.0, 0.0], [0.0, 100.0 * (n + 1)]]
    if sloping:
        d["ocean"]["bathymetry"] = {"kind": "grid", "x_m": [-2000.0, 2000.0], "y_m": [0.0, 100.0 * (n + 1)],
                                    "depth_m": [[900.0, 900.0], [1100.0, 1100.0]]}
    return d


def _time(scene, repeats: int) -> tuple[float, dict]:
    run_mission(scene)  # warm-up (imports, gsw)
    walls = []
    res = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = run_mission(scene).results
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--inflation", default="scene",
                    help="inflation tier of every capsule: scene (as shipped), lumped, or membrane (8 mm "
                         "elements, 20 ms steps: ~30 s per distinct capsule)")
    args = ap.parse_args()
    base = yaml.safe_load((ROOT / "scenarios" / "udsn_transect.yaml").read_text())
    if args.inflation != "scene":
        from seadeploy.scenario.checks import with_inflation_tier

        spec = ({"model": "lumped"} if args.inflation == "lumped"
                else {"model": "membrane", "element_size_m": 8e-3, "dt_s": 2e-2, "dt_max_s": 2e-2}
                if args.inflation == "membrane"
                else {"model": args.inflation})
        with_inflation_tier(base, spec)
    cases = [("udsn_transect (12 capsules)", base),
             (f"{args.n} capsules, flat seabed", _variant(base, args.n, sloping=False)),
             (f"{args.n} capsules, sloping seabed", _variant(base, args.n, sloping=True))]
    print(f"{'case':40s} {'median wall (s)':>16s} {'per capsule (ms)':>17s} {'inflation runs':>15s}")
    for label, d in cases:
        scene = parse_scenario(d)
        wall, res = _time(scene, args.repeats)
        n = res["summary"]["capsules"]
        print(f"{label:40s} {wall:16.3f} {1e3 * wall / n:17.1f} {res['summary']['inflation_runs']:15d}")


if __name__ == "__main__":
    main()
