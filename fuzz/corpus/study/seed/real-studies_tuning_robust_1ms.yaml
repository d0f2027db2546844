# Study 3 of issue 5: a robust tuning. The problem of algorithms/cmaes.yaml
# (five gains at 1.0 m/s, 6 s runs, CMA-ES, 40 evaluations, seed 1), but
# every candidate is scored on an ensemble of four models: the nominal one
# and three drawn within ±10 % of the body mass, the leg-spring stiffness,
# the oil bulk modulus, the supply pressure and the toe friction, with the
# drop height within ±2 cm; the cost is the ensemble mean. The held-out
# ensemble (eight other draws, another seed) is never seen by the search;
# `hoptune compare --held-out` scores this result and the nominal tuning
# (results/algorithms/alg_cmaes) on it (results/robust_1ms/held_out.md).
name: robust_1ms
description: "Robust CMA-ES tuning at 1.0 m/s over a ±10 % model ensemble"
model: studies/models/kenken.yaml
start: studies/fsm_baseline.yaml
parameters:
  k_p: {lower: 0.004, upper: 0.04, scale: log}
  phi_d: {lower: -0.3, upper: 0.05}
  i_c: {lower: 0.0004, upper: 0.002}
  k_f: {lower: 0.0, upper: 0.2}
  theta_b: {lower: 0.1, upper: 0.35}
scenario:
  speeds: [1.0]
  duration: 6
  window: 6
ensemble:
  members: 4
  seed: 11
  include_nominal: true
  reduce: mean
  drop_height: 0.02
  relative:
    body.mass: 0.1
    leg.spring_stiffness: 0.1
    hydraulics.bulk_modulus: 0.1
    hydraulics.supply_pressure: 0.1
    contact.friction: 0.1
held_out:
  members: 8
  seed: 12345
  include_nominal: false
  reduce: mean
  drop_height: 0.02
  relative:
    body.mass: 0.1
    leg.spring_stiffness: 0.1
    hydraulics.bulk_modulus: 0.1
    hydraulics.supply_pressure: 0.1
    contact.friction: 0.1
objective:
  speed_error: 20
  pitch: 1
constraints:
  pitch_max: 0.35
  pitch_min: -0.35
algorithm:
  name: cmaes
  max_evaluations: 160   # raised from 40 with the fast engine (issue 16)
  population: 8
  initial_step: 0.08
  seed: 1
  penalty_weight: 10
stability:
  settle: 10
  newton: 1
acceptance:
  duration: 20
