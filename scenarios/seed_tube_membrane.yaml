# The seed tube 1 (REFERENCE §1) on the full membrane / control-volume tier: Z-folded in 3
# segments, water-filled at 3 ml/s under water with the seed deck's effects (gravity, buoyancy,
# drag, added mass, contact, wrinkling). ~30 s of wall time at 6 mm elements.
scene: inflation
name: seed_tube_membrane
depth_m: 0.2
tube:
  flat_width_m: 0.0287
  length_m: 0.19
  n_segments: 3
  first_segment_m: 0.05
  film: {thickness_m: 1.0e-5, density_kgpm3: 1130.0, youngs_modulus_Pa: 2.0e9, poisson_ratio: 0.37}
inflow: {flow_m3ps: 3.0e-6, hold_working_pressure: true}
duration_s: 20.0
effects: [hydrostatic, gravity, buoyancy, drag, added_mass, contact, wrinkling]
fidelity:
  inflation: {model: membrane, element_size_m: 6.0e-3}
