# Study 1 of issue 5: tune the FSM at the paper's main speed, 1.0 m/s, from
# the hand-tuned baseline (studies/fsm_baseline.yaml). CMA-ES over eleven
# gains: the five the paper's Table 3 names (K_p, phi_d, i_c, K_f, theta_b),
# the extensions' pitch damping K_d and neutral-angle gain k_n, the thrust
# target zdot_d, the nominal leg length r_0, the swing frequency f_s and the
# swing servo gain K_1. Bounds: the working ranges of the hand tuning
# (studies/section5/README.md section 2), widened about twofold.
name: tune_1ms
description: "CMA-ES tuning of eleven FSM gains at 1.0 m/s from the hand-tuned baseline"
model: studies/models/kenken.yaml
start: studies/fsm_baseline.yaml
parameters:
  k_p: {lower: 0.004, upper: 0.04, scale: log}    # [A/rad]
  phi_d: {lower: -0.3, upper: 0.05}                # [rad]
  i_c: {lower: 0.0004, upper: 0.002}               # [A]
  k_f: {lower: 0.0, upper: 0.2}                    # [rad/(m/s)]
  theta_b: {lower: 0.1, upper: 0.35}               # [rad]
  k_d: {lower: 0.0001, upper: 0.003, scale: log}   # [A/(rad/s)]
  k_neutral: {lower: 0.2, upper: 1.2}              # [1]
  zdot_d: {lower: 0.5, upper: 2.0}                 # [m/s]
  r_0: {lower: 0.44, upper: 0.51}                  # [m] inside the four-bar's 0.31-0.52 m
  f_s: {lower: 3.0, upper: 8.0}                    # [Hz]
  k_1: {lower: 0.02, upper: 0.1}                   # [A/rad]
scenario:
  speeds: [1.0]
  duration: 10        # [s] about 21 hops
  window: 12          # scored hops: the last 12, after the drop's transient
objective:
  speed_error: 20     # RMS of per-hop speed error: 0.1 m/s costs 2 (includes hop-to-hop swings)
  pitch: 1            # pitch excursion over the scored hops [rad]
  hop_variation: 5    # hop-to-hop RMS change of speed [m/s] + of pitch peak [rad]: rewards a period-one gait
  cost_of_transport: 0.1   # CoT 5 costs 0.5
constraints:
  pitch_max: 0.35     # [rad] 20 deg nose-up
  pitch_min: -0.35    # [rad] 20 deg nose-down, the lower end of the issue's band
algorithm:
  name: cmaes
  max_evaluations: 256   # raised from 128 with the fast engine (issue 16)
  population: 8
  initial_step: 0.08
  seed: 1
  penalty_weight: 10
stability:
  settle: 10
  newton: 1
acceptance:
  duration: 20
  speed_error_max: 0.15      # [m/s] mean speed within 0.15 of 1.0 over the last 12 hops
  pitch_max: 0.45            # [rad]
  pitch_min: -0.45           # [rad]
  period_min: 0.4            # [s] the issue's band
  period_max: 0.6
  reproduce_abs: 1.0e-6
  reproduce_rel: 1.0e-6
