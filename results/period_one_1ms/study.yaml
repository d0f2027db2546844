# Resolved study (every default filled in), written by hoptune study.
name: period_one_1ms
description: "CMA-ES at 1.0 m/s for a period-one gait, from study 1's best set"
model: "studies/models/kenken.yaml"
start: "studies/tuning/starts/smooth_stance.yaml"
parameters:
  k_p: {lower: 0.004, upper: 0.04, initial: 0.010094431511696424, scale: log}
  phi_d: {lower: -0.3, upper: 0.05, initial: -0.10011294264235024, scale: linear}
  i_c: {lower: 0.0004, upper: 0.002, initial: 0.0007465050009373198, scale: linear}
  k_f: {lower: 0, upper: 0.2, initial: 0.03725649368303981, scale: linear}
  theta_b: {lower: 0.1, upper: 0.35, initial: 0.22720205694364354, scale: linear}
  k_d: {lower: 0.0001, upper: 0.003, initial: 0.0002, scale: log}
  k_neutral: {lower: 0.2, upper: 1.2, initial: 0.3337836143549035, scale: linear}
  zdot_d: {lower: 0.5, upper: 2, initial: 1.8416834296790734, scale: linear}
  r_0: {lower: 0.44, upper: 0.51, initial: 0.47728257862722173, scale: linear}
  f_s: {lower: 3, upper: 8, initial: 4.7247059993844065, scale: linear}
  k_1: {lower: 0.02, upper: 0.1, initial: 0.05822121413753603, scale: linear}
  k_2: {lower: 0.02, upper: 0.1, initial: 0.0605, scale: linear}
  f_r: {lower: 3, upper: 8, initial: 5.5333, scale: linear}
  r_ret: {lower: 0.4, upper: 0.47, initial: 0.44529, scale: linear}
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
  hop_variation: 40
  cost_of_transport: 0.05
  energy_per_hop: 0
  stability: 0
  fall_penalty: 100
stability:
  accuracy: 1e-09
  settle: 20
  epsilon: 1e-05
  newton: 2
  no_cycle_radius: 2
  residual_max: 0.001
  method: regression
  orbit: 8
  amplitude: 0.2
  min_explained: 0.5
  pairs: 24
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
  max_evaluations: 480
  seed: 7
  initial_step: 0.15
  population: 12
  x_tolerance: 0.0001
  f_tolerance: 1e-06
  penalty_weight: 10
  fd_step: 0.02
acceptance:
  duration: 20
  no_fall_up_to: inf
  speed_error_max: 0.1
  speed_rms_max: 0.05
  pitch_max: 0.09
  pitch_min: -0.35
  period_min: 0.4
  period_max: 0.6
  spectral_radius_max: 1
  reproduce_abs: 1e-06
  reproduce_rel: 1e-06
