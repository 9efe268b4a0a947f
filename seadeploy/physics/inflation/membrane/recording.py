"""One recorded frame of a membrane inflation, the same for both tiers: the film's mesh under
the scene's entity and each control volume's gauge pressure and volume as scalar series under
its plots path (``world/...`` becomes ``plots/...``)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_path", "record_frame"]


def plot_path(entity: str, *parts: str) -> str:
    base = entity.replace("world", "plots", 1) if entity.startswith("world") else entity
    return "/".join((base,) + parts)


def record_frame(recorder, entity: str, t_s: float, x: np.ndarray, triangles: np.ndarray,
                 pressure_Pa: np.ndarray, volumes_m3: np.ndarray) -> None:
    """The frame at ``t_s``: mesh ``(x, triangles)``, group ``k``'s pressure and volume."""
    if recorder is None:
        return
    recorder.set_time(t_s)
    recorder.mesh(f"{entity}/membrane", x, triangles)
    for k in range(len(pressure_Pa)):
        recorder.scalar(plot_path(entity, "pressure_pa", f"group_{k}"), float(pressure_Pa[k]))
        recorder.scalar(plot_path(entity, "volume_m3", f"group_{k}"), float(volumes_m3[k]))
