# UDSN line over bare rock: the suction caissons cannot penetrate; every capsule
# reports anchor refusal (the mission still flies and drops as planned).
scene: mission
name: udsn_rock
seed: 4
platform: {name: bluefin_12d, speed_mps: 1.543, altitude_m: 30.0}
path: {waypoints_m: [[0.0, 0.0], [0.0, 500.0]]}
ocean:
  bathymetry: {kind: flat, depth_m: 400.0}
  seabed: {soil: {kind: rock}}
payload: {count: 4}
plan: {kind: udsn, spacing_m: 100.0}
effects: [gravity, buoyancy, drag, current, hydrostatic, leakage, added_mass, contact, wrinkling]
