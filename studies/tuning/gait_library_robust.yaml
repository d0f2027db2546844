# Issue 17, item 3: the robust gait library. One tuned set per desired speed
# from 0 to 2.5 m/s in 0.25 m/s steps, re-tuned from the period-one library
# (scenario.start_library: each speed starts from that library's set for
# it) under criteria that reach beyond the local Floquet multipliers:
# - tracking: the mean of the last 12 hop speeds of a 20 s run within
#   0.1 m/s of the desired speed;
# - a basin: of 200 seeded starts within ±1 cm of apex height, ±0.1 m/s,
#   ±0.05 rad of pitch and ±0.5 rad/s of pitch rate around the gait's
#   section point (the standard perturbation set, docs/studies.md), at
#   least 95 % return to the gait, and every start that ends on another
#   periodic orbit is listed;
# - the 90 % upper bound of the spectral radius below 1.
# The search scores each candidate on the nominal start and two starts
# perturbed by up to ±0.1 m/s and ±1 cm (the ensemble), with the tracking
# weight doubled against the period-one library, so that a set is rewarded
# for a gait that holds its speed from off-nominal starts. Where a speed
# cannot meet a criterion, library.md and `hoptune check` say so
# (acceptance.shortfall below). Measured: 0 to 1.75 m/s track within
# 0.1 m/s and return from at least 98 % of the 200 starts; all of them
# but 0.5 m/s (radius interval up to 1.03) and 1.25 m/s (its own hops vary
# by more than the push band) meet every criterion. 2.0 to 2.5 m/s fall
# short in tracking (1.86, 2.05 and 1.64 m/s).
name: gait_library_robust
description: "Robust gait library 0-2.5 m/s: tracking within 0.1 m/s, 200-start basins, radius bound (issue 17)"
model: studies/models/kenken.yaml
start: studies/tuning/starts/period_one_1ms.yaml
parameters:
  k_p: {lower: 0.002, upper: 0.04, scale: log}    # [A/rad]
  phi_d: {lower: -0.35, upper: 0.05}               # [rad]
  i_c: {lower: 0.0003, upper: 0.002}               # [A]
  k_f: {lower: 0.0, upper: 0.2}                    # [rad/(m/s)]
  theta_b: {lower: 0.0, upper: 0.4}                # [rad]
  k_neutral: {lower: 0.2, upper: 1.2}              # [1]
scenario:
  speeds: [1.0, 1.25, 0.75, 1.5, 0.5, 1.75, 0.25, 2.0, 0.0, 2.25, 2.5]
  start_library: results/gait_library_period_one
  duration: 12        # [s] about 28 hops
  window: 12          # scored hops: the last 12
ensemble:
  members: 3          # the nominal start and two perturbed ones
  include_nominal: true
  seed: 17
  forward_speed: 0.1  # [m/s] half-width of the initial forward speed
  drop_height: 0.01   # [m] half-width of the drop height
  reduce: mean
objective:
  speed_error: 40     # RMS of per-hop speed error [m/s]: 0.1 m/s costs 4
  pitch: 1            # pitch excursion over the scored hops [rad]
  hop_variation: 40   # hop-to-hop RMS change of speed [m/s] + pitch peak [rad]
constraints:
  pitch_max: 0.35     # [rad]
  pitch_min: -0.35    # [rad]
algorithm:
  name: cmaes
  max_evaluations: 64  # 8 generations of 8 per speed, from an existing gait
  population: 8
  initial_step: 0.05
  seed: 17
  penalty_weight: 10
stability:
  settle: 20
  newton: 2
  method: regression
  pairs: 12
  amplitude: [0.05, 0.1, 0.2]
  pairs_undecided: 24
  accuracy: 1.0e-6
basin:
  starts: 200
  seed: 1
  spread: {z: 0.01, xd: 0.1, phi: 0.05, phid: 0.5}
  strides: 16
  period_max: 8
  # Distances over the body's apex state, the reduced map's states that the
  # regression certifies: the leg's joint rates at apex vary from stride to
  # stride with the 0.5 ms sampling by more than their scale's 1 % even on
  # a steady gait (v_1.00 of the period-one library: no start of 48 was
  # within 1 % of every plant state after 16 strides). Returned: within 5 %
  # of each scale (5 mm, 0.05 m/s, 0.005 rad, 0.05 rad/s); another orbit:
  # its last two periods repeat within 2 %.
  states: [z, xd, phi, phid]
  return_tolerance: 0.05
  # ... or 1.5 x the gait's own excursion over 8 unperturbed strides where
  # that is larger: "returned" is back within the gait's own variation.
  envelope_margin: 1.5
  recurrence: 0.02
  check_starts: 16    # `hoptune check` re-runs the first 16 of the 200
acceptance:
  duration: 20
  speed_error_max: 0.1          # [m/s] |mean speed - desired|
  spectral_radius_max: 1.0      # on the 90 % upper bound
  basin_returned_min: 0.95      # of the 200 recorded starts
  basin_check_returned_min: 0.875  # of the 16 the check re-runs (14 of 16)
  # The standard push (docs/studies.md): 2.5 N s forward in the first
  # mid-flight after 8 s; every hop from the 8th after it within 0.1 m/s.
  push_recovery:
    - {}
  # The speed transition 0 -> 2.5 -> 0.5 m/s in one 30 s run, as for the
  # period-one library.
  transition: {profile: "0:0,2:0,12:2.5,16:2.5,28:0.5", duration: 30, shape: ramp, blend: interpolate}
  # What the speeds that fall short of the criteria above measured, and
  # what limits them (library.md lists these; `hoptune check` shows their
  # rows as warnings and holds every other speed and criterion).
  shortfall:
    - speed: 0.5
      criteria: [spectral_radius]
      reason: "radius 0.79, 90 % interval [0.52, 1.03] even from the second cloud of 24 pairs: not decided below 1 (all 200 basin starts return, and the standard push is recovered)"
    - speed: 1.25
      criteria: [push_recovery]
      reason: "the gait's own hops vary by up to 0.14 m/s around the desired speed unpushed, more than the 0.1 m/s band; its stride-to-stride excursion (0.61 of the scales) also makes its basin's returned tolerance wide (0.91)"
    - speed: 2.0
      criteria: [speed_error, push_recovery]
      reason: "saturates at 1.86 m/s over the last 12 hops; the search's best set is also slightly outside the pitch band (0.0045 rad below -0.35 rad): 64 evaluations found no faster set inside it"
    - speed: 2.25
      criteria: [speed_error, push_recovery, basin]
      reason: "reaches 2.05 m/s, 0.034 rad beyond the pitch band; 164 of 200 basin starts return, 36 still wander after 16 strides"
    - speed: 2.5
      criteria: [speed_error, push_recovery, basin]
      reason: "the best set runs 1.64 m/s: above about 2 m/s the controller saturates (the paper reports falls above 2 m/s); 158 of 200 basin starts return"
