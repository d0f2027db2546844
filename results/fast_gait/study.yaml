# Resolved study (every default filled in), written by hoptune study.
name: fast_gait
description: "CMA-ES at 2.25 m/s from the library's fastest gait, nine gains"
model: "studies/models/kenken.yaml"
start: "studies/tuning/starts/library_2_25.yaml"
parameters:
  k_p: {lower: 0.002, upper: 0.04, initial: 0.003523078195510189, scale: log}
  phi_d: {lower: -0.4, upper: 0.05, initial: -0.16966690071624962, scale: linear}
  i_c: {lower: 0.0003, upper: 0.002, initial: 0.0007555189628374176, scale: linear}
  k_f: {lower: 0, upper: 0.2, initial: 0.04125513650471505, scale: linear}
  theta_b: {lower: 0, upper: 0.4, initial: 0.23501800328389777, scale: linear}
  k_neutral: {lower: 0.2, upper: 1.2, initial: 0.37749626842873474, scale: linear}
  zdot_d: {lower: 0.5, upper: 2, initial: 1.6140049120957036, scale: linear}
  r_0: {lower: 0.44, upper: 0.51, initial: 0.4972214589491876, scale: linear}
  f_s: {lower: 3, upper: 8, initial: 4.102781582393874, scale: linear}
scenario:
  speeds: [2.25]
  warm_start: true
  duration: 10
  window: 12
  initial: {drop_height: 0.1, leg_length: 0.45, forward_speed: 0}
ensemble:
  members: 0
  seed: 1
  include_nominal: true
  reduce: mean
  drop_height: 0
  forward_speed: 0
  relative: {}
held_out:
  members: 0
  seed: 1
  include_nominal: true
  reduce: mean
  drop_height: 0
  forward_speed: 0
  relative: {}
objective:
  speed_error: 40
  period: 0
  period_target: 0.5
  apex_height: 0
  apex_target: 0.55
  pitch: 1
  hop_variation: 40
  cost_of_transport: 0
  energy_per_hop: 0
  stability: 0
  fall_penalty: 100
stability:
  accuracy: 1e-06
  settle: 20
  epsilon: 1e-05
  newton: 2
  no_cycle_radius: 2
  residual_max: 0.001
  method: regression
  orbit: 8
  amplitude: [0.05, 0.1, 0.2]
  min_explained: 0.5
  pairs: 12
  pairs_undecided: 24
  seed: 1
  lead: 1
  strides: 2
  horizon: 1
  states: [z, xd, phi, phid]
constraints:
  pitch_max: 0.35
  pitch_min: -0.5
  leg_angle_max: inf
  current_max: inf
  speed_rms_max: inf
  spectral_radius_max: inf
algorithm:
  name: cmaes
  max_evaluations: 320
  seed: 5
  initial_step: 0.1
  population: 10
  x_tolerance: 0.0001
  f_tolerance: 1e-06
  penalty_weight: 10
  fd_step: 0.02
acceptance:
  duration: 20
  no_fall_up_to: inf
  speed_error_max: 0.1
  speed_rms_max: inf
  pitch_max: 0.35
  pitch_min: -0.5
  period_min: 0
  period_max: inf
  spectral_radius_max: 1
  reproduce_abs: 1e-06
  reproduce_rel: 1e-06
