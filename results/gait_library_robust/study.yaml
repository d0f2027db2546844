# Resolved study (every default filled in), written by hoptune study.
name: gait_library_robust
description: "Robust gait library 0-2.5 m/s: tracking within 0.1 m/s, 200-start basins, radius bound (issue 17)"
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
  start_library: "results/gait_library_period_one"
  duration: 12
  window: 12
  initial: {drop_height: 0.1, leg_length: 0.45, forward_speed: 0}
ensemble:
  members: 3
  seed: 17
  include_nominal: true
  reduce: mean
  drop_height: 0.01
  forward_speed: 0.1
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
basin:
  starts: 200
  seed: 1
  spread: {z: 0.01, xd: 0.1, phi: 0.05, phid: 0.5}
  strides: 16
  period_max: 8
  return_tolerance: 0.05
  recurrence: 0.02
  plot_axes: [xd, z]
  check_starts: 16
  envelope_margin: 1.5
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
  max_evaluations: 64
  seed: 17
  initial_step: 0.05
  population: 8
  x_tolerance: 0.0001
  f_tolerance: 1e-06
  penalty_weight: 10
  fd_step: 0.02
acceptance:
  duration: 20
  no_fall_up_to: inf
  speed_error_max: 0.1
  speed_rms_max: inf
  pitch_max: inf
  pitch_min: -inf
  period_min: 0
  period_max: inf
  spectral_radius_max: 1
  push_recovery:
    - {phase: mid_flight, n: 1, after: 8, jx: 2.5, jz: 0, duration: 0.01, recovery_hops: 8, speed_tolerance: 0.1, judged_hops: 4}
  basin_returned_min: 0.95
  basin_check_returned_min: 0.875
  transition: {profile: "0:0,2:0,12:2.5,16:2.5,28:0.5", duration: 30, shape: ramp, blend: interpolate}
  shortfall:
    - {speed: 0.5, criteria: [spectral_radius], reason: "radius 0.79, 90 % interval [0.52, 1.03] even from the second cloud of 24 pairs: not decided below 1 (all 200 basin starts return, and the standard push is recovered)"}
    - {speed: 1.25, criteria: [push_recovery], reason: "the gait's own hops vary by up to 0.14 m/s around the desired speed unpushed, more than the 0.1 m/s band; its stride-to-stride excursion (0.61 of the scales) also makes its basin's returned tolerance wide (0.91)"}
    - {speed: 2, criteria: [speed_error, push_recovery], reason: "saturates at 1.86 m/s over the last 12 hops; the search's best set is also slightly outside the pitch band (0.0045 rad below -0.35 rad): 64 evaluations found no faster set inside it"}
    - {speed: 2.25, criteria: [speed_error, push_recovery, basin], reason: "reaches 2.05 m/s, 0.034 rad beyond the pitch band; 164 of 200 basin starts return, 36 still wander after 16 strides"}
    - {speed: 2.5, criteria: [speed_error, push_recovery, basin], reason: "the best set runs 1.64 m/s: above about 2 m/s the controller saturates (the paper reports falls above 2 m/s); 158 of 200 basin starts return"}
  reproduce_abs: 1e-06
  reproduce_rel: 1e-06
