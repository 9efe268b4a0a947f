import copy
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


def on_lumped(d: dict) -> dict:
    """A shipped mission dict on the lumped tier: these tests are about the pipeline, and the
    shipped missions' membrane inflation (~30 s a run) is tested on its own (test_cli_outputs,
    tests/membrane)."""
    from seadeploy.scenario.checks import with_inflation_tier

    return with_inflation_tier(d, {"model": "lumped"})


@pytest.fixture
def udsn_dict():
    """The shipped UDSN transect scenario as a mutable dict (inflation on the lumped tier)."""
    return on_lumped(copy.deepcopy(yaml.safe_load((SCENARIOS / "udsn_transect.yaml").read_text())))
