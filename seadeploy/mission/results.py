"""The results dictionary of a mission (written as results.json; same numbers as the summary)."""

from __future__ import annotations

import numpy as np

from seadeploy import __version__
from seadeploy.capsule.lifecycle import CapsuleState
from seadeploy.physics.inflation.base import _jsonable

__all__ = ["mission_results", "capsule_dict", "geo_results"]


def _anchor_keys(o) -> dict:
    if o.anchor is None:
        if o.state in (CapsuleState.FALLING, CapsuleState.LANDED) or o.inflation is None and o.failure:
            return {"anchor": None, "pump": None}
        return {"anchor": {"model": "placeholder", "modelled": False,
                           "note": "anchoring not modelled (placeholder): fixed-duration state, no anchor result"},
                "pump": None}
    d = o.anchor.to_dict()
    return {"anchor": {"model": "pump_network", "modelled": True, **d["anchor"]}, "pump": d["pump"]}


def capsule_dict(o) -> dict:
    inf = o.inflation.to_dict() if o.inflation is not None else None
    return {
        "id": o.id,
        "state": o.state.value,
        "failure": o.failure,
        "release_time_s": o.release_time_s,
        "release_position_m": o.release_position_m,
        "target_position_m": o.target_position_m,
        "landing_position_m": o.landing_position_m,
        "placement_error_m": o.placement_error_m,
        "planned_error_m": o.planned_error_m,
        "fall_time_s": o.fall_time_s,
        "impact_speed_mps": o.impact_speed_mps,
        "heading_deg": o.heading_deg,
        **_anchor_keys(o),
        "inflation": inf,
        "sensor_positions_m": o.sensor_positions_m,
        "events": [{"t_s": e.t_s, "state": e.kind, "detail": e.detail}
                   for e in sorted(o.events, key=lambda e: e.t_s)],
    }


def mission_results(world, traj, outcomes, *, cache, wall_s: float) -> dict:
    scene = world.scene
    e = world.entry
    errs = np.array([o.placement_error_m for o in outcomes if o.placement_error_m is not None])
    deployed = [o for o in outcomes if o.state == CapsuleState.DEPLOYED]
    end_s = max([traj.duration_s] + [ev.t_s for o in outcomes for ev in o.events])
    return _jsonable({
        "seadeploy_version": __version__,
        "scenario": {"name": scene.name, "scene": scene.scene, "seed": scene.seed},
        "fidelity": {"descent": world.descent.name, "inflation": world.inflation.name,
                     "anchoring": scene.fidelity.anchoring.model,
                     "inflation_overrides": [{"capsules": list(o.capsules), "inflation": o.inflation.model}
                                             for o in scene.fidelity.inflation_overrides]},
        "effects": sorted(ef.value for ef in world.effects),
        "platform": {
            "name": e.label,
            "catalog_name": e.name,
            "energy_used_J": float(traj.energy_J[-1]),
            "energy_capacity_J": e.energy_J,
            "payload_mass_kg": scene.payload.count * scene.payload.capsule.mass_kg,
            "payload_limit_kg": e.payload_kg,
            "distance_m": traj.distance_m,
            "duration_s": traj.duration_s,
            "speed_mps": world.speed_mps,
            "navigation_drift_fraction": world.nav_fraction,
        },
        "ocean": {"true_current_offset_mps": list(world.truth.offset_mps)},
        "summary": {
            "capsules": len(outcomes),
            "deployed": len(deployed),
            "failed": sum(o.state == CapsuleState.FAILED for o in outcomes),
            "placement_error_mean_m": float(errs.mean()) if errs.size else None,
            "placement_error_max_m": float(errs.max()) if errs.size else None,
            "mission_end_s": end_s,
            "inflation_runs": cache.runs,
            "inflation_shared": cache.lookups - cache.runs,
        },
        "capsules": [capsule_dict(o) for o in outcomes],
        **({"geo": geo_results(scene, outcomes)} if scene.path.origin is not None else {}),
        "timing": {"wall_s": wall_s},
    })


def geo_results(scene, outcomes) -> dict:
    """Latitude and longitude (WGS84, deg, to 1e-8: ~1 mm) of the waypoints and of each capsule's
    release point, target, landing point and sensors, from the scene's ``path.origin``
    (:mod:`seadeploy.ocean.geodesy`: the frame is the tangent plane there)."""
    from seadeploy.ocean.geodesy import enu_to_geodetic

    o = scene.path.origin

    def ll(points):
        if points is None or len(points) == 0:
            return None
        a = np.asarray(points, dtype=float)
        g = enu_to_geodetic(a.reshape(-1, a.shape[-1]), o.lat_deg, o.lon_deg)[:, :2]
        out = [[round(float(la), 8), round(float(lo), 8)] for la, lo in g]
        return out if a.ndim > 1 else out[0]

    return {
        "datum": "WGS84",
        "frame": "local tangent plane at the origin: x east, y north, z up (m)",
        "origin_lat_lon_deg": [o.lat_deg, o.lon_deg],
        "waypoints_lat_lon_deg": ll(scene.path.waypoints_m),
        "capsules": [{"id": c.id, "release_lat_lon_deg": ll(c.release_position_m),
                      "target_lat_lon_deg": ll(c.target_position_m),
                      "landing_lat_lon_deg": ll(c.landing_position_m),
                      "sensors_lat_lon_deg": ll(c.sensor_positions_m)} for c in outcomes],
    }
