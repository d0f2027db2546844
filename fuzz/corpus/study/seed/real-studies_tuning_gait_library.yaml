# Study 2 of issue 5: a gait library, one tuned set per desired speed from 0
# to 2.5 m/s in 0.25 m/s steps. CMA-ES over six gains (the five of Table 3
# plus the neutral-angle gain k_n of eq. (18)), 24 evaluations of 6 s runs per
# speed; each speed starts from the best set of the speed below it
# (continuation), the first from the hand-tuned baseline. The paper's
# hand-tuned controller hopped up to about 1.5 m/s and failed above 2 m/s.
# Superseded by gait_library_period_one.yaml; its results were retired from
# results/ on 2026-12-17 (last committed at revision b75ab59).
name: gait_library
description: "Gait library 0-2.5 m/s: CMA-ES per speed with continuation from the speed below"
model: studies/models/kenken.yaml
start: studies/fsm_baseline.yaml
parameters:
  k_p: {lower: 0.004, upper: 0.04, scale: log}   # [A/rad]
  phi_d: {lower: -0.3, upper: 0.05}               # [rad]
  i_c: {lower: 0.0004, upper: 0.002}              # [A]
  k_f: {lower: 0.0, upper: 0.2}                   # [rad/(m/s)]
  theta_b: {lower: 0.0, upper: 0.35}              # [rad] down to 0: faster gaits place the toe further back
  k_neutral: {lower: 0.2, upper: 1.2}             # [1]
scenario:
  speeds: [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5]
  warm_start: true
  duration: 6
  window: 6
objective:
  speed_error: 20
  pitch: 1
  hop_variation: 5
constraints:
  pitch_max: 0.35
  pitch_min: -0.35
algorithm:
  name: cmaes
  max_evaluations: 24
  population: 8
  initial_step: 0.1
  seed: 1
  penalty_weight: 10
stability:
  settle: 10
  newton: 1
acceptance:
  duration: 20
  # The reach stated by its library.md (revision b75ab59): every speed up to
  # 2.0 m/s desired hops 20 s without falling; 2.25 and 2.5 fall.
  no_fall_up_to: 2.0
