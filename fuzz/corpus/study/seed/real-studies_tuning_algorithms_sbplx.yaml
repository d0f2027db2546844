# Study 4 of issue 5: the same problem under several algorithms (this file:
# sbplx). Five gains (K_p, phi_d, i_c, K_f, theta_b) at 1.0 m/s from the
# hand-tuned baseline, 6 s runs, 40 evaluations, the same seed. Only
# algorithm.name differs between the files of this folder;
# results/algorithms/README.md compares best cost against evaluations.
name: alg_sbplx
description: "Algorithm comparison at 1.0 m/s: sbplx"
model: studies/models/kenken.yaml
start: studies/fsm_baseline.yaml
parameters:
  k_p: {lower: 0.004, upper: 0.04, scale: log}   # [A/rad]
  phi_d: {lower: -0.3, upper: 0.05}               # [rad]
  i_c: {lower: 0.0004, upper: 0.002}              # [A]
  k_f: {lower: 0.0, upper: 0.2}                   # [rad/(m/s)]
  theta_b: {lower: 0.1, upper: 0.35}              # [rad]
scenario:
  speeds: [1.0]
  duration: 6
  window: 6
objective:
  speed_error: 20
  pitch: 1
constraints:
  pitch_max: 0.35
  pitch_min: -0.35
algorithm:
  name: sbplx
  max_evaluations: 80   # raised from 40 with the fast engine (issue 16)
  population: 8        # used by cmaes only
  initial_step: 0.08
  seed: 1
  penalty_weight: 10
stability:
  settle: 10
  newton: 1
acceptance:
  duration: 20
  # The 6 s objective does not promise 20 s of hopping: a best set of this
  # comparison may fall later (reported in results/algorithms/README.md), so
  # check verifies that its numbers reproduce, not that it survives.
  no_fall_up_to: -3
