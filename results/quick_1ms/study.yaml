# Resolved study (every default filled in), written by hoptune study.
name: quick_1ms
description: "README main job: CMA-ES over K_p, phi_d, i_c, K_f, theta_b, K_d, k_neutral at 1.0 m/s from the hand-tuned baseline, judged over 20 s"
model: "studies/models/kenken.yaml"
start: "studies/fsm_baseline.yaml"
parameters:
  k_p: {lower: 0.004, upper: 0.04, initial: 0.01149, scale: log}
  phi_d: {lower: -0.3, upper: 0.05, initial: -0.11187, scale: linear}
  i_c: {lower: 0.0004, upper: 0.002, initial: 0.00086, scale: linear}
  k_f: {lower: 0, upper: 0.2, initial: 0.06914, scale: linear}
  theta_b: {lower: 0.1, upper: 0.35, initial: 0.18773, scale: linear}
  k_d: {lower: 0.0001, upper: 0.003, initial: 0.00055, scale: log}
  k_neutral: {lower: 0.2, upper: 1.2, initial: 0.57035, scale: linear}
scenario:
  speeds: [1]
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
  speed_error: 20
  period: 0
  period_target: 0.5
  apex_height: 0
  apex_target: 0.55
  pitch: 1
  hop_variation: 10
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
  pitch_min: -0.35
  leg_angle_max: inf
  current_max: inf
  speed_rms_max: inf
  spectral_radius_max: inf
algorithm:
  name: cmaes
  max_evaluations: 128
  seed: 1
  initial_step: 0.1
  population: 8
  x_tolerance: 0.0001
  f_tolerance: 1e-06
  penalty_weight: 10
  fd_step: 0.02
acceptance:
  duration: 20
  no_fall_up_to: inf
  speed_error_max: inf
  speed_rms_max: inf
  pitch_max: inf
  pitch_min: -inf
  period_min: 0
  period_max: inf
  spectral_radius_max: inf
  beat_start: [speed_rms, hop_variation]
  reproduce_abs: 1e-06
  reproduce_rel: 1e-06
