"""The printed summary, rendered from the results dictionary (so both hold the same numbers)."""

from __future__ import annotations

from rich.console import Console
from rich.table import Table

__all__ = ["print_summary"]


def _f(v, fmt="{:.2f}"):
    return "-" if v is None else fmt.format(v)


def _warn_penetration(c: Console, inflations: list[dict]) -> None:
    """Say so when a membrane inflation ended with film through film (its shape is then suspect)."""
    pen = [i.get("penetrated_faces") for i in inflations]
    bad = [n for n in pen if n]
    if bad:
        c.print(f"[yellow]warning[/yellow]: {len(bad)} inflation(s) ended with film through film "
                f"(penetrated_faces up to {max(bad)}, by winding number): film went through film where no "
                "contact guards it (contact not named; the penalty contact's node-to-face pairs; with the "
                "barrier, the two sheets of a thin chamber still folded, unless contact_guard_sheets); "
                "penetrated layers can hold each other folded, so compare extension_m with the tube's "
                "length (README, Inflation)")


def print_summary(results: dict, console: Console | None = None) -> None:
    c = console or Console()
    sc = results["scenario"]
    c.print(f"[bold]{sc['name']}[/bold] ({sc['scene']}, seed {sc['seed']})")
    if sc.get("set"):
        c.print("set: " + ", ".join(f"{k}={v!r}" for k, v in sc["set"].items()), highlight=False)
    if sc["scene"] == "inflation":
        inf = results["inflation"]
        t = Table("quantity", "value", title="inflation")
        for k, v in inf.items():
            if isinstance(v, list) and len(v) > 6:
                continue
            t.add_row(k, str(v if not isinstance(v, float) else f"{v:.6g}"))
        c.print(t)
        _warn_penetration(c, [inf])
        c.print(f"wall time {results['timing']['wall_s']:.3f} s")
        return
    if sc["scene"] == "verification":
        v = results["verification"]
        c.print(f"{v['shape']}: model {v['deflection_m']:.6g} m, closed form "
                f"{_f(v['expected_m'], '{:.6g}')} m ({v['source']}), relative error {_f(v['rel_error'], '{:.3%}')}; "
                f"{v['n_elements']} elements, {v['newton_iterations']} Newton iterations, converged={v['converged']}")
        c.print(f"wall time {results['timing']['wall_s']:.3f} s")
        return
    if sc["scene"] == "anchor":
        t = Table("quantity", "value", title="anchor and pump")
        for group in ("anchor", "pump", "structure"):
            for k, v in results[group].items():
                t.add_row(f"{group}.{k}", str(v if not isinstance(v, float) else f"{v:.6g}"))
        t.add_row("failure", f"{results['failure']} {results['failure_detail']}".strip() if results["failure"] else "-")
        c.print(t)
        c.print(f"wall time {results['timing']['wall_s']:.3f} s")
        return
    p = results["platform"]
    s = results["summary"]
    t = Table("capsule", "state", "release t (s)", "fall (s)", "landing x, y (m)", "error (m)",
              "deploy t (s)", "pressure (kPa)", "failure", title="capsules")
    for cap in results["capsules"]:
        inf = cap["inflation"] or {}
        land = cap["landing_position_m"]
        dep = next((e["t_s"] for e in cap["events"] if e["state"] == "deployed"), None)
        t.add_row(str(cap["id"]), cap["state"], _f(cap["release_time_s"], "{:.0f}"), _f(cap["fall_time_s"], "{:.0f}"),
                  f"{land[0]:.1f}, {land[1]:.1f}" if land else "-", _f(cap["placement_error_m"]),
                  _f(dep, "{:.0f}"), _f(inf.get("final_pressure_Pa") and inf["final_pressure_Pa"] / 1e3, "{:.0f}"),
                  cap["failure"] or "")
    c.print(t)
    pt = Table("platform", "value")
    pt.add_row("carrier", p["name"])
    pt.add_row("distance", f"{p['distance_m'] / 1e3:.2f} km")
    pt.add_row("duration", f"{p['duration_s'] / 3600:.2f} h")
    pt.add_row("energy used / capacity", f"{p['energy_used_J'] / 3.6e6:.3f} / {p['energy_capacity_J'] / 3.6e6:.3f} kWh")
    pt.add_row("payload / limit", f"{p['payload_mass_kg']:.1f} / {p['payload_limit_kg']:.1f} kg")
    c.print(pt)
    c.print(f"deployed {s['deployed']}/{s['capsules']}, failed {s['failed']}; placement error mean "
            f"{_f(s['placement_error_mean_m'])} m, max {_f(s['placement_error_max_m'])} m; "
            f"inflation: {results['fidelity']['inflation']} ({s['inflation_runs']} run(s), "
            f"{s['inflation_shared']} shared); anchoring: {results['fidelity']['anchoring']}"
            + (" (not modelled)" if results["fidelity"]["anchoring"] == "placeholder" else ""))
    _warn_penetration(c, [cap["inflation"] or {} for cap in results["capsules"]])
    if "network" in results:
        n = results["network"]
        c.print(f"network: {n.get('node_count')} nodes, coverage {n.get('coverage_area_m2', 0) / 1e6:.3f} km^2, "
                f"connected={n.get('connected')}, components={n.get('components')}, min degree {n.get('min_degree')}")
    if "geo" in results:
        la, lo = results["geo"]["origin_lat_lon_deg"]
        c.print(f"geographic: origin {abs(la):.5f} {'N' if la >= 0 else 'S'} {abs(lo):.5f} {'E' if lo >= 0 else 'W'} "
                "(WGS84): the latitude and longitude of every release, target, landing and sensor in results.geo")
    lost = results.get("cost", {}).get("inflation_reruns_after_lost_worker")
    if lost:
        c.print(f"[yellow]warning[/yellow]: {lost} inflation run(s) lost with their worker process "
                f"({results['cost'].get('lost_worker_error')}) were run again in the main process "
                "(the same results; a worker killed for memory: fewer workers, SEADEPLOY_WORKERS=1)")
    cost = results.get("cost", {}).get("models", {})
    if cost:
        c.print("cost: " + ", ".join(
            f"{k} {v['wall_s']:.3f} s = {100 * v['share']:.0f}%"
            + (f" ({v['tier']}: {', '.join(v.get('effects', [])) or 'no effects'})" if "tier" in v else "")
            for k, v in cost.items()))
    for i, a in enumerate(results.get("arrays", [])):
        r = a["doa_rmse_deg"]
        at = Table("array", "kind", "M, N", "d (m)", "unique lags", "contiguous", "holes", "DOA RMSE planned (deg)",
                   "DOA RMSE deployed (deg)", "CRB (deg)", title="arrays")
        crb = a.get("crb_deg")
        at.add_row(str(i), a["kind"], f"{a['M']}, {a['N']}", f"{a['d_m']:.4f}", str(a["unique_lags"]),
                   str(a["contiguous_lags"]), str(a["holes"]), _f(r.get("planned"), "{:.3f}"),
                   _f(r.get("deployed"), "{:.3f}"), "no bound" if crb is None else ", ".join(f"{v:.3f}" for v in crb))
        c.print(at)
    c.print(f"wall time {results['timing']['wall_s']:.3f} s")
