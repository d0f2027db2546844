# Resolved study (every default filled in), written by hoptune study.
name: gait_library_period_one
description: "Gait library 0-2.5 m/s grown both ways from the period-one 1.0 m/s gait"
model: "studies/models/kenken.yaml"
start: "studies/tuning/starts/period_one_1ms.yaml"
parameters:
  k_p: {lower: 0.002, upper: 0.04, initial: 0.004061424344427223, scale: log}
  phi_d: {lower: -0.35, upper: 0.05, initial: -0.22435957072854756, scale: linear}
  i_c: {lower: 0.0003, upper: 0.002, initial: 0.0005919676680310337, scale: linear}
  k_f: {lower: 0, upper: 0.2, initial: 0.027526778515399822, scale: linear}
  theta_b: {lower: 0, upper: 0.4, initial: 0.2276978871966689, scale: linear}
  k_neutral: {lower: 0.2, upper: 1.2, initial: 0.5336146543106131, scale: linear}
scenario:
  speeds: [1, 1.25, 0.75, 1.5, 0.5, 1.75, 0.25, 2, 0, 2.25, 2.5]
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
  seed: 3
  initial_step: 0.08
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
  spectral_radius_max: 1
  spectral_radius_except: [1.5]
  transition: {profile: "0:0,2:0,12:2.5,16:2.5,28:0.5", duration: 30, shape: ramp, blend: interpolate}
  reproduce_abs: 1e-06
  reproduce_rel: 1e-06
