"""The membrane tier against the InflationTier protocol and the results contract (issue 3)."""

import math
import subprocess
import sys

import pytest

from seadeploy.effects import Effect
from seadeploy.payload.tube import TubeSpec
from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
from seadeploy.physics.inflation.fidelity import InflationMembraneSpec, inflation_tier

REQUIRED = {"model", "deploy_time_s", "tie_release_times_s", "final_pressure_Pa", "final_volume_m3",
            "fluid_mass_kg", "max_deflection_m", "newton_iterations", "step_cuts", "simulated_s",
            "wall_s", "mass_balance_rel_error", "energy_balance_rel_error"}


def test_tier_import_is_cheap():
    """Importing the tier module loads no numba kernel module (compilation is lazy)."""
    code = ("import sys, seadeploy.physics.inflation.membrane.tier as t; "
            "print(any(m.startswith('seadeploy.physics.inflation.membrane.energy') for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_tier_protocol_and_results_keys():
    """Built from its spec through the registry; declares all effects; results carry the keys."""
    tier = inflation_tier(InflationMembraneSpec(element_size_m=0.009))
    assert tier.name == "membrane"
    assert tier.supported_effects == frozenset(Effect)
    r = tier.simulate(TubeSpec(), InflationConditions(), InflowConstant(3e-6),
                      effects=frozenset({Effect.WRINKLING, Effect.DRAG, Effect.ADDED_MASS,
                                         Effect.CONTACT}), t_end_s=0.05)
    d = r.to_dict()
    assert REQUIRED <= set(d)
    assert d["model"] == "membrane" and d["simulated_s"] > 0.04
    assert d["mass_balance_rel_error"] < 1e-9
    assert d["penetrated_faces"] == 0  # the packed Z-fold starts with its layers apart
    # packed Z-fold of the default tube (segments 50, 70, 70 mm): the far end lies back above the first
    # segment at 50 - 70 + 70 = 50 mm from the inlet, two layer gaps up; not unfolded yet
    segs = TubeSpec().segments_m()
    assert d["extension_m"] == pytest.approx(math.hypot(segs[0] - segs[1] + segs[2], 2e-3), abs=1.5e-3)
    assert d["unfolded_time_s"] is None
