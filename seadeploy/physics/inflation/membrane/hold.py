"""Sustained conditions: a fold tie yields, and a tube counts as deployed, only once its
condition has held for a hold time -- not on one step's spike.

Both tiers judge their ties and their deployment here, so they agree on when a condition
counts. The explicit tier's pressure rings in the fluid's own mode (microseconds, about its
mean) and the implicit one's overshoots for a step after a merge: a clip that opened on the
first sample above its release pressure would open on the ringing's peaks. A condition is
taken to have started at the start of the first step it is seen at the end of (``t - dt``),
and any step that ends without it starts the wait again.
"""

from __future__ import annotations

from collections.abc import Hashable

__all__ = ["SustainedCondition", "deploy_state"]


class SustainedCondition:
    """Per key, whether a condition has held for ``hold_s`` without a break."""

    def __init__(self, hold_s: float):
        if not hold_s >= 0.0:
            raise ValueError(f"hold_s must be >= 0, got {hold_s!r}")
        self.hold_s = float(hold_s)
        self._since: dict = {}

    def update(self, key: Hashable, on: bool, t_s: float, dt_s: float) -> bool:
        """The condition ``key`` at the end (``t_s``) of a step of ``dt_s``: whether it has now
        held for the hold time. A step that ends without it resets it."""
        if not on:
            self._since.pop(key, None)
            return False
        since = self._since.setdefault(key, t_s - dt_s)
        return t_s - since >= self.hold_s - 1e-12

    def since_s(self, key: Hashable) -> float | None:
        """When ``key``'s current run of the condition started (None: it does not hold)."""
        return self._since.get(key)

    def reset(self, key: Hashable) -> None:
        self._since.pop(key, None)


def deploy_state(held, pressure_Pa, volumes_m3, deploy_pressure_Pa: float,
                 deploy_volume_m3: float | None) -> bool:
    """Whether a tube is in its deployed state: every fold tie released, every control volume
    at or above the deploy gauge pressure and (when given) the total volume at or above the
    deploy volume (a tube that holds the pressure while still folded is not deployed)."""
    return bool(all(not h for h in held) and len(pressure_Pa)
                and float(min(pressure_Pa)) >= deploy_pressure_Pa
                and (deploy_volume_m3 is None or float(sum(volumes_m3)) >= deploy_volume_m3))
