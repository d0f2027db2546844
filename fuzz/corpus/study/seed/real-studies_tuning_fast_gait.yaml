# Past the paper's failure speed: a gait that runs at 2 m/s and above. The
# hand-tuned controller of the paper deteriorates above 1.5 m/s and fails
# beyond 2 m/s (section 5). The start is the 2.25 m/s set of the gait
# library as it was before issue 16 (1.97 m/s mean then; 1.99 m/s on the
# model with stiction, studies/tuning/starts/library_2_25.yaml). This study
# tunes it again at xdot_d = 2.25 with three more gains of the stance and
# flight (zdot_d, r_0, f_s), 320 evaluations, a wider pitch band (the fast gaits lean forward
# more; the paper's own pitch at 1 m/s was 0 ... -15 deg) and a heavier
# tracking weight.
name: fast_gait
description: "CMA-ES at 2.25 m/s from the library's fastest gait, nine gains"
model: studies/models/kenken.yaml
start: studies/tuning/starts/library_2_25.yaml
parameters:
  k_p: {lower: 0.002, upper: 0.04, scale: log}     # [A/rad]
  phi_d: {lower: -0.4, upper: 0.05}                # [rad]
  i_c: {lower: 0.0003, upper: 0.002}               # [A]
  k_f: {lower: 0.0, upper: 0.2}                    # [rad/(m/s)]
  theta_b: {lower: 0.0, upper: 0.4}                # [rad]
  k_neutral: {lower: 0.2, upper: 1.2}              # [1]
  zdot_d: {lower: 0.5, upper: 2.0}                 # [m/s]
  r_0: {lower: 0.44, upper: 0.51}                  # [m]
  f_s: {lower: 3.0, upper: 8.0}                    # [Hz]
scenario:
  speeds: [2.25]
  duration: 10        # [s] about 22 hops
  window: 12          # scored hops: the last 12
objective:
  speed_error: 40     # RMS of per-hop speed error [m/s]
  pitch: 1            # pitch excursion over the scored hops [rad]
  hop_variation: 40   # hop-to-hop RMS change of speed [m/s] + pitch peak [rad]
constraints:
  pitch_max: 0.35     # [rad]
  pitch_min: -0.5     # [rad] -29 deg
algorithm:
  name: cmaes
  max_evaluations: 320   # raised from 160 with the fast engine (issue 16)
  population: 10
  initial_step: 0.1
  seed: 5
  penalty_weight: 10
stability:
  settle: 20
  newton: 2
  # As gait_library_period_one (the reasons are in that file).
  method: regression
  pairs: 12
  # A second cloud of 24 pairs when the first interval contains 1 (added
  # with the fast engine, issue 16: regenerated, the 12-pair interval was
  # 0.79 [0.69, 1.11]).
  pairs_undecided: 24
  amplitude: [0.05, 0.1, 0.2]
  accuracy: 1.0e-6
acceptance:
  duration: 20
  # What results/fast_gait shows, kept by CI: it runs within 0.1 m/s of
  # 2.25 m/s on average, its pitch stays inside the tuning band, and the
  # 90 % upper bound of its spectral radius is below 1.
  speed_error_max: 0.1       # [m/s]
  pitch_max: 0.35            # [rad]
  pitch_min: -0.5            # [rad]
  spectral_radius_max: 1.0
