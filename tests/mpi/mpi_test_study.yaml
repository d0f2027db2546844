# The study of the MPI tests (tests/mpi): small enough to run three times in
# a test on 2 cores, under mpirun -np 3 oversubscribed, and still a batch of
# every kind: two CMA-ES generations of six candidates on a two-member
# ensemble (12 (candidate, scenario) pairs a batch, 3 s runs), the 3 s
# acceptance runs, and the best set's stability report by the reduced-map
# regression (its clouds and ladder runs are map-pool batches).
name: mpi_test
description: "MPI tests: CMA-ES over phi_d and K_f at 1.0 m/s, 12 evaluations on 2 models"
model: studies/models/kenken.yaml
start: results/period_one_1ms/best_params.yaml
parameters:
  phi_d: {lower: -0.35, upper: 0.0}                # [rad]
  k_f: {lower: 0.0, upper: 0.2}                    # [rad/(m/s)]
scenario:
  speeds: [1.0]
  duration: 3         # [s] about 7 hops
  window: 4           # scored hops: the last 4
ensemble:
  members: 2
  seed: 5
  include_nominal: true
  relative: {body.mass: 0.05}
objective:
  speed_error: 20
  pitch: 1
constraints:
  pitch_max: 0.35     # [rad]
  pitch_min: -0.35    # [rad]
algorithm:
  name: cmaes
  max_evaluations: 12
  population: 6
  initial_step: 0.1
  seed: 1
  penalty_weight: 10
stability:
  settle: 6
  newton: 0
  method: regression
  orbit: 2
  pairs: 6
  pairs_undecided: 0
  strides: 1
  amplitude: [0.2]
  accuracy: 1.0e-6
acceptance:
  duration: 3
  speed_error_max: 0.3       # [m/s]
  # Loose: so that `hoptune check` recomputes the radius (a map-pool batch).
  spectral_radius_max: 5.0
