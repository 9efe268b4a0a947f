# A Spray glider seeds a sparse UDSN line on a 500 m shelf-slope seabed.
# Spray releases only at the bottom of a dive, so the node spacing must fit
# whole dive cycles at its 18-25 deg glide (one cycle is 2.1-3.0 km here).
scene: mission
name: glider_udsn
description: Spray glider drops 5 small UDSN capsules 2.5 km apart at its dive bottoms.
seed: 3
platform:
  name: spray
  speed_mps: 0.27
  altitude_m: 10.0          # dive bottom 10 m above the seabed
path:
  waypoints_m: [[0.0, 0.0], [13000.0, 0.0]]
ocean:
  water:
    profile_depth_m: [0.0, 100.0, 500.0]
    absolute_salinity_gpkg: [35.2, 35.3, 35.1]
    conservative_temperature_C: [18.0, 12.0, 7.0]
    latitude_deg: 32.0
  bathymetry: {kind: flat, depth_m: 500.0}
  current: {kind: linear, surface_speed_mps: 0.12, bottom_speed_mps: 0.02, direction_deg: 135.0}
payload:
  count: 5
  capsule:
    mass_kg: 0.6
    length_m: 0.2
    diameter_m: 0.05
    battery_J: 5000.0
plan: {kind: udsn, spacing_m: 2500.0, start_offset_m: 1250.0}
effects: [gravity, buoyancy, drag, current, hydrostatic, leakage, added_mass, contact, wrinkling]
fidelity:
  descent: {model: terminal}
  inflation: {model: membrane, element_size_m: 8.0e-3}
recording: {cadence_s: 60.0}
