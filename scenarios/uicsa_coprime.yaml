# UICSA: a Bluefin-12S lays the seed's co-prime sonar array (5 hydrophones at 3d on
# one tube, 3 at 5d on the other, d = lambda/2 at 5 kHz) on a 150 m shelf. Both
# sub-array capsules land at the shared origin and inflate along the array heading;
# each lays its tube with a 2 deg (1-sigma) heading error. The results compare the
# planned and the as-deployed co-array and DOA accuracy.
scene: mission
name: uicsa_coprime
description: Bluefin-12S deploys a (3, 5) co-prime array; planned vs deployed co-array and DOA RMSE.
seed: 5
platform:
  name: bluefin_12s
  speed_mps: 1.543
  altitude_m: 20.0
path:
  waypoints_m: [[0.0, 0.0], [0.0, 800.0]]
ocean:
  bathymetry: {kind: flat, depth_m: 150.0}
  current: {kind: uniform, speed_mps: 0.1, direction_deg: 20.0, uncertainty_mps: 0.02}
payload:
  count: 2
  capsule:
    mass_kg: 3.0
    length_m: 0.3
    diameter_m: 0.1
    heading_error_deg: 2.0
    tube: {n_segments: 4}
plan:
  kind: uicsa
  layout: {M: 3, N: 5, design_frequency_Hz: 5000.0, variant: prototype, heading_deg: 0.0, origin_m: [0.0, 400.0]}
sensing:
  source: {doas_deg: [-30.0, 5.0, 40.0], snr_dB: 10.0, n_snapshots: 500, n_trials: 100}
effects: [gravity, buoyancy, drag, current, hydrostatic, leakage]
fidelity:
  descent: {model: terminal}
  # the sub-array tubes are 1.75 and 1.46 m long (9x the seed tube) and take ~150 s to fill at
  # 3 ml/s; on the membrane tier (8 mm) the first 2 s of the longer one took ~45 s of wall per
  # simulated second here, i.e. 1-2 h per tube, so this scene chooses the lumped tier (the
  # missions' default is membrane)
  inflation: {model: lumped}
recording: {cadence_s: 5.0}
