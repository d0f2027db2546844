# The README's main job: a short study that shows the point of the
# toolchain in a few minutes on 2 cores. CMA-ES over the five gains the
# paper tuned by hand (K_p, phi_d, i_c, K_f, theta_b) and the two that set
# the stance's pitch damping and the neutral foot placement (k_d,
# k_neutral), sixteen generations of eight from the hand-tuned baseline at
# 1.0 m/s, which on this model falls after 1.9 s. Each candidate hops 10 s
# and is scored on its last 12 hops for tracking (speed error), steadiness
# (hop-to-hop variation) and pitch, so that what is tuned is the settled
# gait, not the first seconds after the drop: with 6 s runs scored on 6
# hops, an earlier version of this study tuned a set that beat the
# baseline on its own runs and hopped at 0.47 m/s against the baseline's
# 0.87 m/s over 20 s (issue 17). Then the 20 s runs of the baseline and the
# tuned set, which must show the tuned set better on both measures
# (acceptance.beat_start), the comparison table, and the Poincaré report
# of the tuned set. Setup writes out/quick_1ms; the same run is committed
# as results/quick_1ms, so that `hoptune check` in CI holds the tuned set
# to beating the baseline (the longer study at 1.0 m/s is tune_1ms.yaml).
name: quick_1ms
description: "README main job: CMA-ES over K_p, phi_d, i_c, K_f, theta_b, K_d, k_neutral at 1.0 m/s from the hand-tuned baseline, judged over 20 s"
model: studies/models/kenken.yaml
start: studies/fsm_baseline.yaml
parameters:
  k_p: {lower: 0.004, upper: 0.04, scale: log}   # [A/rad] around the baseline 0.0115 (README sec. 2: 0.012-0.019 works, >= 0.1 oscillates)
  phi_d: {lower: -0.3, upper: 0.05}               # [rad]
  i_c: {lower: 0.0004, upper: 0.002}              # [A] README sec. 2 working range 0.7-1.2 mA, widened
  k_f: {lower: 0.0, upper: 0.2}                   # [rad/(m/s)] > 0.1 broke vertical hopping by hand
  theta_b: {lower: 0.1, upper: 0.35}              # [rad]
  k_d: {lower: 0.0001, upper: 0.003, scale: log}  # [A/(rad/s)] tune_1ms's bounds
  k_neutral: {lower: 0.2, upper: 1.2}             # [1] tune_1ms's bounds
scenario:
  speeds: [1.0]
  duration: 10        # [s] about 24 hops
  window: 12          # scored hops: the last 12
objective:
  speed_error: 20     # RMS of per-hop speed error [m/s]: 0.1 m/s costs 2
  pitch: 1            # pitch excursion over the scored hops [rad]
  hop_variation: 10   # hop-to-hop RMS change of speed [m/s] + pitch peak [rad]
constraints:
  pitch_max: 0.35     # [rad] 20 deg nose-up
  pitch_min: -0.35    # [rad] 20 deg nose-down, the paper's band (section 5)
algorithm:
  name: cmaes
  max_evaluations: 128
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
  # Over the 20 s runs (last 12 hops) the tuned set must track 1.0 m/s
  # better than the baseline and hop more steadily.
  beat_start: [speed_rms, hop_variation]
