"""Geographic positions of the local metric frame (WGS84).

A scene's frame (x east, y north, z up, m) is the local tangent plane at ``path.origin``: its
origin on the WGS84 ellipsoid at the origin's latitude and longitude, its axes east, north and
up there (ENU). A point of the frame is mapped to Earth-centred coordinates exactly, and those to
geodetic latitude, longitude and height (Bowring's iteration, converged to 1e-13 rad). The
simulator treats the frame as flat; over the few kilometres of a deployment the tangent plane
lies within (d^2 / 2R) of the sea surface (0.3 m at 2 km, 8 m at 10 km), which moves a
point's geographic position by far less than that.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["WGS84_A_M", "WGS84_F", "enu_to_geodetic", "geodetic_to_ecef"]

WGS84_A_M = 6_378_137.0
WGS84_F = 1.0 / 298.257_223_563
_E2 = WGS84_F * (2.0 - WGS84_F)


def geodetic_to_ecef(lat_deg, lon_deg, h_m=0.0) -> np.ndarray:
    """Earth-centred, Earth-fixed coordinates (m) of geodetic points, shape (..., 3)."""
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    n = WGS84_A_M / np.sqrt(1.0 - _E2 * np.sin(lat) ** 2)
    return np.stack([(n + h_m) * np.cos(lat) * np.cos(lon), (n + h_m) * np.cos(lat) * np.sin(lon),
                     (n * (1.0 - _E2) + h_m) * np.sin(lat)], axis=-1)


def _ecef_to_geodetic(xyz: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x, y, z = xyz[..., 0], xyz[..., 1], xyz[..., 2]
    lon = np.arctan2(y, x)
    p = np.hypot(x, y)
    lat = np.arctan2(z, p * (1.0 - _E2))
    for _ in range(10):
        n = WGS84_A_M / np.sqrt(1.0 - _E2 * np.sin(lat) ** 2)
        new = np.arctan2(z + _E2 * n * np.sin(lat), p)
        done = np.all(np.abs(new - lat) < 1e-13)
        lat = new
        if done:
            break
    sl = np.sin(lat)
    # p cos + z sin = N + h - N e^2 sin^2 = h + a sqrt(1 - e^2 sin^2): valid at the poles too
    h = p * np.cos(lat) + z * sl - WGS84_A_M * np.sqrt(1.0 - _E2 * sl ** 2)
    return np.degrees(lat), np.degrees(lon), h


def enu_to_geodetic(enu_m, lat0_deg: float, lon0_deg: float) -> np.ndarray:
    """``(lat_deg, lon_deg, h_m)`` of points ``enu_m`` (..., 2 or 3: east, north[, up]) of the
    tangent plane at (``lat0_deg``, ``lon0_deg``, height 0). Longitudes in [-180, 180)."""
    p = np.asarray(enu_m, dtype=float)
    if p.shape[-1] == 2:
        p = np.concatenate([p, np.zeros(p.shape[:-1] + (1,))], axis=-1)
    la, lo = math.radians(lat0_deg), math.radians(lon0_deg)
    sl, cl, so, co = math.sin(la), math.cos(la), math.sin(lo), math.cos(lo)
    # the columns: east, north and up at the origin, in ECEF
    rot = np.array([[-so, -sl * co, cl * co],
                    [co, -sl * so, cl * so],
                    [0.0, cl, sl]])
    xyz = geodetic_to_ecef(lat0_deg, lon0_deg, 0.0) + p @ rot.T
    lat, lon, h = _ecef_to_geodetic(xyz)
    lon = (lon + 180.0) % 360.0 - 180.0
    return np.stack([lat, lon, h], axis=-1)
