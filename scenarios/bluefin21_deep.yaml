# A Bluefin-21 lays 10 capsules on an abyssal plain at ~4000 m, flying 100 m
# above a gently sloping seabed, with a tabulated current; the fall is
# integrated (dynamic descent: drag, added mass, the current profile).
scene: mission
name: bluefin21_deep
description: Bluefin-21 at 4000 m drops 10 capsules 200 m apart; dynamic descent.
seed: 11
platform:
  name: bluefin_21
  speed_mps: 1.54
  altitude_m: 100.0
path:
  waypoints_m: [[0.0, 0.0], [1000.0, 1000.0], [1000.0, 2000.0]]
ocean:
  water:
    profile_depth_m: [0.0, 1000.0, 4200.0]
    absolute_salinity_gpkg: [35.0, 34.9, 34.9]
    conservative_temperature_C: [10.0, 4.0, 1.5]
    latitude_deg: 30.0
  bathymetry:
    kind: grid
    x_m: [-500.0, 1500.0]
    y_m: [-500.0, 2500.0]
    depth_m: [[3950.0, 3990.0], [4010.0, 4050.0]]
  current:
    kind: table
    depth_m: [0.0, 1000.0, 3000.0, 4100.0]
    speeds_mps: [0.2, 0.1, 0.05, 0.03]
    direction_deg: 200.0
payload:
  count: 10
  capsule:
    mass_kg: 5.0
    length_m: 0.4
    diameter_m: 0.12
plan: {kind: udsn, spacing_m: 200.0, start_offset_m: 300.0}
effects: [gravity, buoyancy, drag, added_mass, current, hydrostatic, leakage, contact, wrinkling]
fidelity:
  descent: {model: dynamic}
  inflation: {model: membrane, element_size_m: 8.0e-3}
recording: {cadence_s: 10.0}
