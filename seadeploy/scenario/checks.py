"""Cross-field feasibility checks run after the schema: each raises one :class:`ScenarioError`
naming the field. They use the real models (catalog, descent, planning, kinematics), so what is
refused here is exactly what could not be run."""

from __future__ import annotations

import math

import numpy as np

from seadeploy.effects import Effect
from seadeploy.physics.anchor.tiers import ANCHORING_TIERS
from seadeploy.physics.descent.base import DESCENT_REQUIRED, DescentError, terminal_speed_mps
from seadeploy.physics.descent.tiers import DESCENT_TIERS
from seadeploy.physics.inflation.fidelity import INFLATION_TIERS
from seadeploy.platforms.kinematics import TrackError
from seadeploy.scenario.errors import ScenarioError

__all__ = ["check_scene", "check_tier_effects", "tier_supports", "capability_table", "with_inflation_tier"]


def tier_supports() -> dict[str, dict[str, frozenset[Effect]]]:
    """``{model: {tier: supported_effects}}`` from the tiers' own declarations."""
    return {
        "descent": {n: c.supported_effects for n, c in DESCENT_TIERS.items()},
        "inflation": {n: f().supported_effects for n, f in INFLATION_TIERS.items()},
        "anchoring": {n: c.supported_effects for n, c in ANCHORING_TIERS.items()},
    }


def with_inflation_tier(data: dict, inflation: dict) -> dict:
    """A mission mapping (changed in place and returned) with every capsule on the ``inflation``
    tier and the effects that none of its chosen tiers models dropped (e.g. the membrane's
    contact and wrinkling when ``{model: lumped}``)."""
    sup = tier_supports()
    fid = data.setdefault("fidelity", {})
    fid["inflation"] = dict(inflation)
    fid.pop("inflation_overrides", None)
    keep = set(sup["inflation"][inflation["model"]])
    keep |= sup["descent"][fid.get("descent", {}).get("model", "terminal")]
    keep |= sup["anchoring"][fid.get("anchoring", {}).get("model", "pump_network")]
    data["effects"] = [e for e in data.get("effects", []) if Effect(e) in keep]
    return data


def capability_table() -> str:
    """Markdown table of which tier supports which effect (generated from the declarations)."""
    sup = tier_supports()
    cols = [(m, t) for m, tiers in sup.items() for t in tiers]
    head = "| effect | " + " | ".join(f"{m}: {t}" for m, t in cols) + " |"
    sep = "|---" * (len(cols) + 1) + "|"
    rows = [f"| {e.value} | " + " | ".join("yes" if e in sup[m][t] else "" for m, t in cols) + " |"
            for e in Effect]
    return "\n".join([head, sep, *rows])


def check_tier_effects(scene, chosen: dict[str, str | tuple[str, ...]]):
    sup = tier_supports()
    effects = list(scene.effects)
    chosen = {m: (t,) if isinstance(t, str) else tuple(t) for m, t in chosen.items()}
    for m, ts in chosen.items():
        for t in ts:
            if t not in sup[m]:
                raise ScenarioError(f"{m} tier '{t}' is not available in this build; available: "
                                    f"{', '.join(sup[m])}", field=f"fidelity.{m}")
    for i, e in enumerate(effects):
        if not any(e in sup[m][t] for m, ts in chosen.items() for t in ts):
            where = [f"{m}: {t}" for m, tiers in sup.items() for t, s in tiers.items() if e in s]
            chosen_txt = ", ".join(f"{m}: {t}" for m, ts in chosen.items() for t in ts)
            raise ScenarioError(
                f"effect '{e.value}' is not supported by the chosen tiers ({chosen_txt}); "
                f"tiers that support it: {', '.join(where) or 'none yet'}", field=f"effects[{i}]")
    if "descent" in chosen:
        missing = sorted(x.value for x in DESCENT_REQUIRED - set(effects))
        if missing:
            raise ScenarioError(f"the descent model needs effect(s) {', '.join(missing)}; add them to effects",
                                field="effects")


def _check_pump(capsule, soil, where: str) -> None:
    """The sea intake must crack inside the caisson's suction window, and the circuit pumps water."""
    if capsule.tube.fluid != "water":
        raise ScenarioError("the pump circuit moves sea water; an air-filled tube needs anchoring model "
                            "'placeholder'", field=f"{where}.tube.fluid")
    if capsule.anchor.kind != "suction_caisson" or soil.kind == "rock":
        return  # no caisson, or rock: refusal is a simulated outcome, not bad input
    from seadeploy.physics.anchor.caisson import suction_window

    s_req, s_crit = suction_window(capsule.anchor, soil)
    crack = capsule.pump.intake_valve.cracking_pressure_Pa
    if not s_req < crack < s_crit:
        raise ScenarioError(
            f"the sea intake cracks at {crack:.0f} Pa of suction; for this caisson in {soil.kind} it must lie "
            f"between the suction required at full penetration ({s_req:.0f} Pa) and the critical suction "
            f"({s_crit:.0f} Pa)", field=f"{where}.pump.intake_valve.cracking_pressure_Pa")


def _check_mesh_size(tube, spec, where: str) -> None:
    """A membrane tier's mesh of ``tube`` must stay within its ``max_elements``."""
    if getattr(spec, "model", None) != "membrane":
        return
    from seadeploy.physics.inflation.membrane.mesh import bladder_element_count

    def count(h):
        return bladder_element_count(tube.flat_width_m, tube.segments_m(), h)

    n = count(spec.element_size_m)
    if n <= spec.max_elements:
        return
    lo, hi = spec.element_size_m, spec.element_size_m * math.sqrt(n / spec.max_elements) * 2.0
    for _ in range(60):  # the smallest element size within the limit (the count falls with it)
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if count(mid) <= spec.max_elements else (mid, hi)
    scale = 10.0 ** (math.floor(math.log10(hi)) - 2)
    allowed = math.ceil(hi / scale) * scale  # rounded up to 3 digits: still within the limit
    raise ScenarioError(
        f"{spec.element_size_m:g} m makes {n} elements on this tube ({tube.length_m:g} m x "
        f"{tube.flat_width_m:g} m flat), more than max_elements = {spec.max_elements}; allowed here: "
        f"element_size_m >= {allowed:.3g} m ({count(allowed)} elements), or raise {where}.max_elements "
        f"(one simulated second at 102k elements took ~11 h)", field=f"{where}.element_size_m")


def check_scene(scene) -> None:
    if scene.scene == "mission":
        _check_mission(scene)
    elif scene.scene == "inflation":
        check_tier_effects(scene, {"inflation": scene.fidelity.inflation.model})
        _check_mesh_size(scene.tube, scene.fidelity.inflation, "fidelity.inflation")
    elif scene.scene == "verification" and "membrane" not in tier_supports()["inflation"]:
        raise ScenarioError("verification scenes need the membrane tier, not available in this build",
                            field="scene")
    elif scene.scene == "anchor":
        check_tier_effects(scene, {"anchoring": scene.fidelity.anchoring.model})
        _check_pump(scene.capsule, scene.soil, "capsule")


def _check_mission(scene) -> None:
    from seadeploy.mission.plan import plan_drops
    from seadeploy.mission.run import fly
    from seadeploy.mission.world import build_world

    fid = scene.fidelity
    inflation_models = (fid.inflation.model,) + tuple(o.inflation.model for o in fid.inflation_overrides)
    check_tier_effects(scene, {"descent": fid.descent.model, "inflation": inflation_models,
                           "anchoring": fid.anchoring.model})
    for i, o in enumerate(fid.inflation_overrides):
        bad = [c for c in o.capsules if c >= scene.payload.count]
        if bad:
            raise ScenarioError(f"capsule index {bad[0]} does not exist: the payload carries {scene.payload.count}",
                                field=f"fidelity.inflation_overrides[{i}].capsules")
    tube = scene.payload.capsule.tube
    _check_mesh_size(tube, fid.inflation, "fidelity.inflation")
    for i, o in enumerate(fid.inflation_overrides):
        _check_mesh_size(tube, o.inflation, f"fidelity.inflation_overrides[{i}].inflation")
    if scene.fidelity.anchoring.model == "pump_network":
        _check_pump(scene.payload.capsule, scene.ocean.seabed.soil, "payload.capsule")
    world = build_world(scene)
    e = world.entry
    p = scene.platform
    if not (e.speed_min_mps - 1e-9 <= world.speed_mps <= e.speed_max_mps + 1e-9):
        raise ScenarioError(f"{world.speed_mps:g} m/s is outside {e.label}'s speed range "
                            f"{e.speed_min_mps:g}-{e.speed_max_mps:g} m/s", field="platform.speed_mps")
    mass = scene.payload.count * scene.payload.capsule.mass_kg
    if mass > e.payload_kg + 1e-9:
        raise ScenarioError(
            f"{scene.payload.count} capsules x {scene.payload.capsule.mass_kg:g} kg = {mass:g} kg exceed "
            f"{e.label}'s payload limit of {e.payload_kg:g} kg", field="payload.count")
    seabed = world.bathymetry.max_depth_m()
    oper = world.depth_m if world.depth_m is not None else seabed - world.altitude_m
    if world.depth_m is not None and world.depth_m >= seabed:
        raise ScenarioError(f"flight depth {world.depth_m:g} m is at or below the seabed ({seabed:g} m)",
                            field="platform.depth_m")
    if oper > e.depth_rating_m:
        raise ScenarioError(
            f"the seabed reaches {seabed:g} m: flying {world.altitude_m:g} m above it takes {e.label} to "
            f"{oper:g} m, deeper than its depth rating of {e.depth_rating_m:g} m" if world.depth_m is None else
            f"flight depth {oper:g} m is deeper than {e.label}'s depth rating of {e.depth_rating_m:g} m",
            field="ocean.bathymetry" if world.depth_m is None else "platform.depth_m")
    if oper < 0:
        raise ScenarioError(f"altitude {world.altitude_m:g} m is above the sea surface over a {seabed:g} m seabed",
                            field="platform.altitude_m")
    cap = scene.payload.capsule
    rho_max = float(np.max(world.water.density_kgpm3(np.linspace(0, seabed, 32))))
    try:
        terminal_speed_mps(cap, rho_max, 9.81, buoyancy=Effect.BUOYANCY in world.effects)
    except DescentError as err:
        raise ScenarioError(f"{err} at {seabed:g} m", field="payload.capsule.mass_kg") from None
    try:
        plans = plan_drops(world)
        traj = fly(world, [pl.release_s_m for pl in plans])
    except TrackError as err:
        raise ScenarioError(str(err), field="plan.spacing_m" if world.is_glider else "ocean.current") from None
    used = float(traj.energy_J[-1])
    if used > e.energy_J:
        raise ScenarioError(
            f"flying the {traj.distance_m / 1e3:.1f} km path takes {traj.duration_s / 3600:.1f} h and "
            f"{used / 3.6e6:.2f} kWh; {e.label} carries {e.energy_J / 3.6e6:.2f} kWh", field="path.waypoints_m")
    _ = p
