# The README's main job: a short study that shows the whole toolchain work in
# a few minutes on 2 cores. CMA-ES over the five gains the issue names, three
# generations of eight from the hand-tuned baseline at 1.0 m/s, 6 s runs;
# then 20 s runs of the baseline and the best set, and the Poincaré report of
# the best set. Not committed under results/ (setup writes out/quick_1ms);
# the committed study at 1.0 m/s is tune_1ms.yaml.
name: quick_1ms
description: "Quick CMA-ES tuning of K_p, phi_d, i_c, K_f, theta_b at 1.0 m/s (README main job)"
model: studies/models/kenken.yaml
start: studies/fsm_baseline.yaml
parameters:
  k_p: {lower: 0.004, upper: 0.04, scale: log}   # [A/rad] around the baseline 0.0115 (README sec. 2: 0.012-0.019 works, >= 0.1 oscillates)
  phi_d: {lower: -0.3, upper: 0.05}               # [rad]
  i_c: {lower: 0.0004, upper: 0.002}              # [A] README sec. 2 working range 0.7-1.2 mA, widened
  k_f: {lower: 0.0, upper: 0.2}                   # [rad/(m/s)] > 0.1 broke vertical hopping by hand
  theta_b: {lower: 0.1, upper: 0.35}              # [rad]
scenario:
  speeds: [1.0]
  duration: 6
  window: 6
objective:
  speed_error: 20      # 0.1 m/s RMS error costs 2
  pitch: 1             # 0.5 rad of pitch excursion costs 0.5
constraints:
  pitch_max: 0.35      # [rad] 20 deg nose-up
  pitch_min: -0.35     # [rad] 20 deg nose-down, the paper's band (section 5)
algorithm:
  name: cmaes
  max_evaluations: 24
  population: 8
  initial_step: 0.08
  seed: 1
  penalty_weight: 10
stability:
  settle: 10
  newton: 0   # analyse the settled point: keeps the main job to a few minutes
acceptance:
  duration: 20
