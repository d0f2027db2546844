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
# cannot meet a criterion, library.md and `hoptune check` say so.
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
  recurrence: 0.02
  check_starts: 16    # `hoptune check` re-runs the first 16 of the 200
acceptance:
  duration: 20
  speed_error_max: 0.1          # [m/s] |mean speed - desired|
  spectral_radius_max: 1.0      # on the 90 % upper bound
  basin_returned_min: 0.95      # of the 200 recorded starts
  basin_check_returned_min: 0.875  # of the 16 the check re-runs (14 of 16)
