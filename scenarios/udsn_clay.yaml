# UDSN line on soft clay: the suction caissons install in undrained clay, so the
# sea-intake valve is set to crack inside clay's (higher) suction window.
scene: mission
name: udsn_clay
seed: 2
platform: {name: bluefin_12d, speed_mps: 1.543, altitude_m: 30.0}
path: {waypoints_m: [[0.0, 0.0], [0.0, 700.0]]}
ocean:
  bathymetry: {kind: flat, depth_m: 600.0}
  seabed: {soil: {kind: clay, submerged_unit_weight_Npm3: 6000.0}}
  current: {kind: uniform, speed_mps: 0.1, direction_deg: 0.0}
payload:
  count: 6
  capsule:
    pump:
      intake_valve: {cracking_pressure_Pa: 10000.0, full_open_pressure_Pa: 12000.0, reseat_pressure_Pa: 5000.0}
plan: {kind: udsn, spacing_m: 100.0}
effects: [gravity, buoyancy, drag, current, hydrostatic, leakage, added_mass, contact, wrinkling]
