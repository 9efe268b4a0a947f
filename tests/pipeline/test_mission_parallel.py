"""Distinct membrane inflations run on worker processes give the same mission as one process."""

import copy

import yaml

from seadeploy.mission.run import run_mission
from seadeploy.scenario.load import parse_scenario

from .conftest import SCENARIOS


def test_worker_processes_reproduce_the_serial_mission():
    """Two capsules on the sloping 4000 m seabed land at different depths (two distinct membrane
    runs, coarse 14 mm elements to keep it short): with two worker processes every capsule's
    inflation, timeline and sensor positions equal the one-process run's exactly."""
    d = copy.deepcopy(yaml.safe_load((SCENARIOS / "bluefin21_deep.yaml").read_text()))
    d["payload"]["count"] = 2
    d["fidelity"]["inflation"] = {"model": "membrane", "element_size_m": 0.014}
    scene = parse_scenario(d)
    serial = run_mission(scene, workers=1)
    par = run_mission(scene, workers=2)
    assert serial.results["cost"]["inflation_workers"] == 1
    assert par.results["cost"]["inflation_workers"] == 2
    assert serial.results["summary"]["inflation_runs"] == par.results["summary"]["inflation_runs"] == 2
    for a, b in zip(serial.capsules, par.capsules):
        assert a.inflation.model == "membrane"
        assert a.inflation.deploy_time_s == b.inflation.deploy_time_s
        assert a.inflation.newton_iterations == b.inflation.newton_iterations
        assert a.sensor_positions_m == b.sensor_positions_m
        assert [(e.t_s, e.kind) for e in a.events] == [(e.t_s, e.kind) for e in b.events]
