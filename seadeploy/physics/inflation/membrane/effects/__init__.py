"""Membrane-tier effects: one object, one kernel each (see :mod:`.base`)."""

from seadeploy.physics.inflation.membrane.effects.barrier import EffectBarrierContact
from seadeploy.physics.inflation.membrane.effects.base import (
    EffectContext,
    EffectSet,
    MembraneEffect,
)
from seadeploy.physics.inflation.membrane.effects.body import (
    EffectAddedMass,
    EffectBuoyancy,
    EffectGravity,
)
from seadeploy.physics.inflation.membrane.effects.contact import EffectContact
from seadeploy.physics.inflation.membrane.effects.drag import EffectCurrent, EffectDrag
from seadeploy.physics.inflation.membrane.effects.fluid_terms import (
    EffectHydrostatic,
    EffectLeakage,
)

__all__ = ["EffectContext", "EffectSet", "MembraneEffect", "EffectAddedMass", "EffectBuoyancy",
           "EffectGravity", "EffectContact", "EffectCurrent", "EffectDrag", "EffectHydrostatic",
           "EffectLeakage", "EffectBarrierContact"]
