"""Distinct membrane inflations run on worker processes give the same mission as one process."""

import copy
import os
import signal
from concurrent.futures import Future
from concurrent.futures.process import BrokenProcessPool

import pytest
import yaml
from rich.console import Console

import seadeploy.mission.run as mission_run
from seadeploy.capsule.lifecycle import InflationCache
from seadeploy.mission.run import run_mission
from seadeploy.scenario.load import parse_scenario
from seadeploy.summary import print_summary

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


def test_a_dead_worker_s_runs_are_done_again_here(monkeypatch):
    """A worker process killed outright (the kernel's OOM killer, a signal) breaks the pool: its
    pending runs are then done in the main process, with the same results as a serial mission,
    and counted in the results (before: a BrokenProcessPool traceback ended the mission)."""
    d = copy.deepcopy(yaml.safe_load((SCENARIOS / "bluefin21_deep.yaml").read_text()))
    d["payload"]["count"] = 2
    d["fidelity"]["inflation"] = {"model": "membrane", "element_size_m": 0.014}
    scene = parse_scenario(d)
    real = mission_run.prefetch_inflations

    def prefetch_then_kill_a_worker(*args, **kwargs):
        pool = real(*args, **kwargs)
        os.kill(next(iter(pool._processes)), signal.SIGKILL)
        return pool

    monkeypatch.setattr(mission_run, "prefetch_inflations", prefetch_then_kill_a_worker)
    par = run_mission(scene, workers=2)
    monkeypatch.undo()
    serial = run_mission(scene, workers=1)
    assert par.results["cost"]["inflation_reruns_after_lost_worker"] == 2
    assert "BrokenProcessPool" in par.results["cost"]["lost_worker_error"]
    assert serial.results["cost"]["inflation_reruns_after_lost_worker"] == 0
    assert par.results["summary"]["inflation_runs"] == serial.results["summary"]["inflation_runs"] == 2
    for a, b in zip(serial.capsules, par.capsules):
        assert a.inflation.deploy_time_s == b.inflation.deploy_time_s
        assert a.inflation.newton_iterations == b.inflation.newton_iterations
        assert a.sensor_positions_m == b.sensor_positions_m
    c = Console(record=True, width=200)
    print_summary(par.results, c)
    assert "2 inflation run(s) lost with their worker process" in c.export_text()


def test_the_cache_reruns_only_a_lost_worker_s_run():
    """Only a dead worker (BrokenProcessPool) sends a run back to this process; a run that raised
    raises here, as it would have in this process."""
    cache = InflationCache()
    lost, failed = Future(), Future()
    lost.set_exception(BrokenProcessPool("a worker died"))
    failed.set_exception(ValueError("the run itself failed"))
    cache.put_pending("a", lost, lambda costs: None)
    cache.put_pending("b", failed, lambda costs: None)
    assert cache.get("a", lambda: "done here") == "done here"
    assert (cache.rerun_here, cache.runs) == (1, 1)
    with pytest.raises(ValueError, match="the run itself failed"):
        cache.get("b", lambda: "not called")
