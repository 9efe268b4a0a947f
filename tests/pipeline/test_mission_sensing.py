"""Missions judged by the sensing layer: UICSA planned vs deployed, UDSN network in results."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from seadeploy.mission.run import run_mission
from seadeploy.scenario.load import parse_scenario

from .conftest import on_lumped

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def uicsa_dict():
    return on_lumped(copy.deepcopy(yaml.safe_load((ROOT / "scenarios" / "uicsa_coprime.yaml").read_text())))


def test_uicsa_ideal_deployment_reproduces_the_coprime_layout(uicsa_dict):
    """No current, drift or heading error: deployed hydrophones = planned, 0,3,5,6,9,10,12 x d (REFERENCE 9)."""
    d = uicsa_dict
    d["ocean"]["current"] = {"kind": "uniform", "speed_mps": 0.0}
    d["platform"]["navigation_drift_fraction"] = 0.0
    d["payload"]["capsule"]["heading_error_deg"] = 0.0
    d["sensing"]["source"]["n_trials"] = 5
    res = run_mission(parse_scenario(d)).results
    a = res["arrays"][0]
    planned = np.array(a["planned_positions_m"])
    deployed = np.array(a["deployed_positions_m"])
    assert np.allclose(planned, deployed, atol=1e-9)
    # along the heading (north) from the origin, in units of d
    pos_d = np.unique(np.round((planned[:, 1] - 400.0) / a["d_m"], 9))
    assert list(pos_d) == [0, 3, 5, 6, 9, 10, 12]
    assert a["unique_lags"] == 21 and a["contiguous_lags"] == [-7, 7]
    # d = c / (2 f) with the in-situ sound speed at the seabed
    from seadeploy.ocean.seawater import Seawater

    c = float(Seawater().sound_speed_mps(150.0))
    assert a["d_m"] == pytest.approx(c / (2 * 5000.0), rel=1e-9)


def test_uicsa_heading_error_degrades_doa(uicsa_dict):
    """Heading errors of the tubes (rotation) make the deployed DOA RMSE worse than the planned one."""
    uicsa_dict["payload"]["capsule"]["heading_error_deg"] = 5.0
    res = run_mission(parse_scenario(uicsa_dict)).results
    r = res["arrays"][0]["doa_rmse_deg"]
    assert r["deployed"] > r["planned"]
    caps = res["capsules"]
    assert caps[0]["inflation"]["final_volume_m3"] > caps[1]["inflation"]["final_volume_m3"]  # tube a is longer


def test_udsn_network_in_results(udsn_dict):
    """A 100 m UDSN line with a 150 m modem range is one connected component with min degree 1."""
    udsn_dict["sensing"] = {"network": {"sensing_radius_m": 60.0, "link_range_m": 150.0}}
    udsn_dict["ocean"]["current"] = {"kind": "uniform", "speed_mps": 0.0}
    udsn_dict["platform"]["navigation_drift_fraction"] = 0.0
    res = run_mission(parse_scenario(udsn_dict)).results
    n = res["network"]
    assert n["node_count"] == 12 and n["connected"] and n["components"] == 1 and n["min_degree"] == 1
    # coverage of 12 disks of r = 60 m spaced 100 m on a line: union area, computed independently
    r, s = 60.0, 100.0
    lens = 2 * r**2 * np.arccos(s / (2 * r)) - (s / 2) * np.sqrt(4 * r**2 - s**2)
    assert n["coverage_area_m2"] == pytest.approx(12 * np.pi * r**2 - 11 * lens, rel=2e-3)
