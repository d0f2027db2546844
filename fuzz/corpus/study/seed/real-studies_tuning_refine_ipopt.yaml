# Constrained refinement with Ipopt (issue 5): from the tuned set of
# tune_1ms, minimize the cost of transport subject to a speed-tracking
# error (RMS per-hop) of at most 0.15 m/s and the pitch band, over four
# gains. Gradients and constraint Jacobians by central finite differences,
# each one parallel batch of 8 runs; the step (0.05 of each range) is large
# against the hop-to-hop noise of the simulated objective. Ipopt runs one
# solve at a time (MUMPS is not thread-safe).
name: refine_ipopt
description: "Ipopt: minimum cost of transport at 1.0 m/s subject to speed RMS <= 0.15 m/s"
model: studies/models/kenken.yaml
start: results/tune_1ms/best_params.yaml
parameters:
  i_c: {lower: 0.0004, upper: 0.002}      # [A]
  zdot_d: {lower: 0.5, upper: 2.0}        # [m/s]
  theta_b: {lower: 0.1, upper: 0.35}      # [rad]
  k_f: {lower: 0.0, upper: 0.2}           # [rad/(m/s)]
scenario:
  speeds: [1.0]
  duration: 10
  window: 12
objective:
  speed_error: 0
  pitch: 0
  cost_of_transport: 1
constraints:
  speed_rms_max: 0.15
  pitch_max: 0.35
  pitch_min: -0.35
algorithm:
  name: ipopt
  max_evaluations: 45
  fd_step: 0.05
  seed: 1
stability:
  settle: 10
  newton: 1
acceptance:
  duration: 20
