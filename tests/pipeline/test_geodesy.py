"""Geographic positions of the local frame (WGS84), against closed forms and gsw's distance."""

from __future__ import annotations

import copy
import math

import gsw
import numpy as np
import pytest
import yaml

from seadeploy.mission.run import run_mission
from seadeploy.ocean.geodesy import WGS84_A_M, WGS84_F, enu_to_geodetic
from seadeploy.scenario.load import parse_scenario

from .conftest import SCENARIOS

E2 = WGS84_F * (2.0 - WGS84_F)


def test_closed_forms_at_the_equator_and_the_up_axis():
    """East of (0, 0) on the tangent plane the point is (a, x, 0) in ECEF: longitude atan(x / a),
    latitude 0. North by d the latitude is d / M(0) to O((d / a)^3), M(0) = a (1 - e^2) the
    meridian's radius of curvature. Straight down the position stays, the height is -depth."""
    lat, lon, h = enu_to_geodetic([1000.0, 0.0, 0.0], 0.0, 0.0)
    assert lat == pytest.approx(0.0, abs=1e-15)
    assert lon == pytest.approx(math.degrees(math.atan(1000.0 / WGS84_A_M)), rel=1e-13)
    assert h == pytest.approx(math.hypot(WGS84_A_M, 1000.0) - WGS84_A_M, rel=1e-6)
    lat, lon, _ = enu_to_geodetic([0.0, 100.0], 0.0, 0.0)
    assert lat == pytest.approx(math.degrees(100.0 / (WGS84_A_M * (1.0 - E2))), rel=1e-9)
    assert lon == 0.0
    lat, lon, h = enu_to_geodetic([0.0, 0.0, -4000.0], 36.6, -122.0)
    assert (lat, lon) == (pytest.approx(36.6, abs=1e-12), pytest.approx(-122.0, abs=1e-12))
    assert h == pytest.approx(-4000.0, abs=1e-6)
    assert enu_to_geodetic([10.0, 0.0], 0.0, 179.99999)[1] < -179.9999  # wraps to [-180, 180)
    assert enu_to_geodetic([0.0, 0.0, -10.0], 90.0, 0.0)[::2] == pytest.approx([90.0, -10.0], abs=1e-9)  # pole


@pytest.mark.parametrize("lat0", [-60.0, 0.0, 36.6, 75.0])
def test_distances_against_gsw_on_its_sphere(lat0):
    """gsw.distance measures on a sphere of 6371 km. 1 km north / east of the origin on the
    ellipsoid then reads 6371 km / M and 6371 km / N of a km, M and N the ellipsoid's radii of
    curvature there (meridian, prime vertical): the ellipsoid's shape, checked through gsw."""
    s = math.sin(math.radians(lat0))
    n_rad = WGS84_A_M / math.sqrt(1.0 - E2 * s * s)
    m_rad = WGS84_A_M * (1.0 - E2) / (1.0 - E2 * s * s) ** 1.5
    g = enu_to_geodetic(np.array([[0.0, 0.0], [0.0, 1000.0], [1000.0, 0.0]]), lat0, 20.0)
    north = float(gsw.distance([g[0, 1], g[1, 1]], [g[0, 0], g[1, 0]])[0])
    east = float(gsw.distance([g[0, 1], g[2, 1]], [g[0, 0], g[2, 0]])[0])
    assert north == pytest.approx(1000.0 * 6371e3 / m_rad, rel=2e-6)
    assert east == pytest.approx(1000.0 * 6371e3 / n_rad, rel=2e-6)


def _lumped_transect(**path) -> dict:
    d = copy.deepcopy(yaml.safe_load((SCENARIOS / "udsn_transect.yaml").read_text()))
    d["payload"]["count"] = 3
    d["fidelity"] = {"inflation": {"model": "lumped"}, "anchoring": {"model": "placeholder"}}
    d["effects"] = ["gravity", "buoyancy", "drag", "current", "hydrostatic"]
    d["path"].update(path)
    return d


def test_a_mission_with_an_origin_reports_its_positions_geographically():
    """``path.origin`` (read by nothing before) gives results.geo: every capsule's release point,
    target, landing and sensors in latitude and longitude; a target-to-landing distance by gsw
    on those agrees with the placement error to gsw's sphere (< 0.5 %)."""
    res = run_mission(parse_scenario(_lumped_transect())).results
    geo = res["geo"]
    assert geo["datum"] == "WGS84" and geo["origin_lat_lon_deg"] == [36.6, -122.0]
    assert geo["waypoints_lat_lon_deg"][0] == [36.6, -122.0]
    for cap, g in zip(res["capsules"], geo["capsules"]):
        assert g["id"] == cap["id"]
        t, land = g["target_lat_lon_deg"], g["landing_lat_lon_deg"]
        d = float(gsw.distance([t[1], land[1]], [t[0], land[0]])[0])
        assert d == pytest.approx(cap["placement_error_m"], rel=5e-3)
        assert g["sensors_lat_lon_deg"] == [land]
    no_origin = _lumped_transect()
    del no_origin["path"]["origin"]
    assert "geo" not in run_mission(parse_scenario(no_origin)).results


def test_the_water_latitude_defaults_to_the_origin_s():
    """Gravity and pressure from depth use the water section's latitude: with an origin and no
    latitude of its own it is the origin's (was 30 deg whatever the origin); a latitude given
    stays."""
    d = _lumped_transect(origin={"lat_deg": 70.0, "lon_deg": 10.0})
    del d["ocean"]["water"]["latitude_deg"]
    assert parse_scenario(d).ocean.water.latitude_deg == 70.0
    d["ocean"]["water"]["latitude_deg"] = 36.6
    assert parse_scenario(d).ocean.water.latitude_deg == 36.6
