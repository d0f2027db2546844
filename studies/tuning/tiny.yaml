# The README's quick start: the smallest study that still shows every phase
# (search, 20 s comparison runs, the best set's stability report) in under a
# minute on 2 cores (22-37 s measured with its reports). CMA-ES over the
# three gains of the flight and pitch laws that set the forward speed most
# directly (phi_d, K_f, theta_b), four generations of eight, 6 s runs at
# 1.0 m/s, from the committed repeating gait of period_one_1ms (which runs a
# little slow, 0.95 m/s over 20 s). Stability by the reduced-map regression
# with fast_gait's settings (12 pairs, a second cloud of 24 when the first
# interval contains 1). Not committed under results/; the quick start writes
# it to out/tiny.
name: tiny
description: "Quick start: CMA-ES over phi_d, K_f, theta_b at 1.0 m/s from period_one_1ms's gait, 32 evaluations"
model: studies/models/kenken.yaml
start: results/period_one_1ms/best_params.yaml
parameters:
  phi_d: {lower: -0.35, upper: 0.0}                # [rad]
  k_f: {lower: 0.0, upper: 0.2}                    # [rad/(m/s)]
  theta_b: {lower: 0.15, upper: 0.35}              # [rad]
scenario:
  speeds: [1.0]
  duration: 6         # [s] about 14 hops
  window: 6           # scored hops: the last 6
objective:
  speed_error: 20     # RMS of per-hop speed error [m/s]: 0.1 m/s costs 2
  pitch: 1            # pitch excursion over the scored hops [rad]
constraints:
  pitch_max: 0.35     # [rad]
  pitch_min: -0.35    # [rad]
algorithm:
  name: cmaes
  max_evaluations: 32
  population: 8
  initial_step: 0.1
  seed: 1
  penalty_weight: 10
stability:
  settle: 20
  newton: 2
  method: regression
  pairs: 12
  pairs_undecided: 24
  amplitude: [0.05, 0.1, 0.2]
  accuracy: 1.0e-6
acceptance:
  duration: 20
  # What `hoptune check out/tiny` verifies besides reproduction: the tuned
  # set runs within 0.1 m/s of 1.0 m/s on average, its pitch stays in the
  # tuning band and the 90 % upper bound of its spectral radius is below 1.
  speed_error_max: 0.1       # [m/s]
  pitch_max: 0.35            # [rad]
  pitch_min: -0.35           # [rad]
  spectral_radius_max: 1.0
