# Resolved study (every default filled in), written by hoptune study.
name: refine_ipopt
description: "Ipopt: minimum cost of transport at 1.0 m/s subject to speed RMS <= 0.15 m/s"
model: "studies/models/kenken.yaml"
start: "results/tune_1ms/best_params.yaml"
parameters:
  i_c: {lower: 0.0004, upper: 0.002, initial: 0.0005213459978048767, scale: linear}
  zdot_d: {lower: 0.5, upper: 2, initial: 1.7276353233898174, scale: linear}
  theta_b: {lower: 0.1, upper: 0.35, initial: 0.18824249856861652, scale: linear}
  k_f: {lower: 0, upper: 0.2, initial: 0.013835572319525733, scale: linear}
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
  speed_error: 0
  period: 0
  period_target: 0.5
  apex_height: 0
  apex_target: 0.55
  pitch: 0
  hop_variation: 0
  cost_of_transport: 1
  energy_per_hop: 0
  stability: 0
  fall_penalty: 100
stability:
  accuracy: 1e-09
  settle: 10
  epsilon: 1e-05
  newton: 1
  no_cycle_radius: 2
  residual_max: 0.001
constraints:
  pitch_max: 0.35
  pitch_min: -0.35
  leg_angle_max: inf
  current_max: inf
  speed_rms_max: 0.15
  spectral_radius_max: inf
algorithm:
  name: ipopt
  max_evaluations: 45
  seed: 1
  initial_step: 0.15
  population: 0
  x_tolerance: 0.0001
  f_tolerance: 1e-06
  penalty_weight: 1000
  fd_step: 0.05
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
  reproduce_abs: 1e-06
  reproduce_rel: 1e-06
