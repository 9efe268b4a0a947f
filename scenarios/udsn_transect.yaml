# A Bluefin-12D lays a 12-node UDSN line, 100 m apart, in ~1000 m of water
# with a 0.15 m/s current flowing east (across part of the track).
scene: mission
name: udsn_transect
description: Bluefin-12D drops 12 UDSN capsules 100 m apart over a 1000 m seabed.
seed: 7
platform:
  name: bluefin_12d
  speed_mps: 1.543          # 3 kt
  depth_m: 200.0            # flies at 200 m; capsules fall ~800 m
path:
  waypoints_m: [[0.0, 0.0], [0.0, 1300.0]]
  origin: {lat_deg: 36.6, lon_deg: -122.0}
ocean:
  water:
    profile_depth_m: [0.0, 200.0, 1000.0]
    absolute_salinity_gpkg: [33.8, 34.2, 34.5]
    conservative_temperature_C: [14.0, 9.0, 4.0]
    latitude_deg: 36.6
  bathymetry: {kind: flat, depth_m: 1000.0}
  current:
    kind: power_law
    reference_speed_mps: 0.15
    reference_height_m: 800.0
    direction_deg: 60.0
payload:
  count: 12
  capsule:
    mass_kg: 3.0
    length_m: 0.3
    diameter_m: 0.1
plan: {kind: udsn, spacing_m: 100.0}
effects: [gravity, buoyancy, drag, current, hydrostatic, leakage, added_mass, contact, wrinkling]
fidelity:
  descent: {model: terminal}
  inflation: {model: membrane, element_size_m: 8.0e-3}
recording: {cadence_s: 5.0}
