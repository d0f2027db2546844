# The scaling measurement of docs/cluster.md: tiny.yaml's search, longer
# (six generations of eight, 48 evaluations of 6 s runs at 1.0 m/s), with
# 6 s acceptance runs, so that the search, the part MPI distributes,
# dominates the run. `tools/mpi_scaling.sh` runs it on 1 rank × 1 thread,
# 2 ranks × 1 thread and 1 rank × 2 threads.
name: mpi_scaling
description: "MPI scaling: CMA-ES over phi_d, K_f, theta_b at 1.0 m/s, 48 evaluations in generations of 8"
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
  speed_error: 20     # RMS of per-hop speed error [m/s]
  pitch: 1            # pitch excursion over the scored hops [rad]
constraints:
  pitch_max: 0.35     # [rad]
  pitch_min: -0.35    # [rad]
algorithm:
  name: cmaes
  max_evaluations: 48
  population: 8
  initial_step: 0.1
  seed: 1
  penalty_weight: 10
acceptance:
  duration: 6
