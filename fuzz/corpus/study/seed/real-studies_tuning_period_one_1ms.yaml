# Tune at 1.0 m/s for a period-one gait. Study 1 (tune_1ms.yaml) tracked
# 1.0 m/s on average on the model before issue 16, but its hop speeds swung by
# about ±0.15 m/s from stride to stride: the apex return map had a complex unstable pair (angle about
# 110°, a three-hop speed/pitch oscillation) and the stance law switches the
# hip current when the pitch crosses phi_d before the bottom in some strides
# and not in others (HOLD, i1 = 0, versus PITCH), a border in the map.
# This study removes that border (start studies/tuning/starts/smooth_stance.yaml:
# hold_attitude = 1, the PITCH law acts from touchdown) and weights the
# hop-to-hop variation eight times more than study 1, over three more flight
# gains (K_2, f_r, r_ret). CMA-ES with a wide first step (0.15 of each range).
name: period_one_1ms
description: "CMA-ES at 1.0 m/s for a period-one gait, from study 1's best set"
model: studies/models/kenken.yaml
start: studies/tuning/starts/smooth_stance.yaml
parameters:
  k_p: {lower: 0.004, upper: 0.04, scale: log}    # [A/rad]
  phi_d: {lower: -0.3, upper: 0.05}                # [rad]
  i_c: {lower: 0.0004, upper: 0.002}               # [A]
  k_f: {lower: 0.0, upper: 0.2}                    # [rad/(m/s)]
  theta_b: {lower: 0.1, upper: 0.35}               # [rad]
  k_d: {lower: 0.0001, upper: 0.003, scale: log}   # [A/(rad/s)]
  k_neutral: {lower: 0.2, upper: 1.2}              # [1]
  zdot_d: {lower: 0.5, upper: 2.0}                 # [m/s]
  r_0: {lower: 0.44, upper: 0.51}                  # [m]
  f_s: {lower: 3.0, upper: 8.0}                    # [Hz]
  k_1: {lower: 0.02, upper: 0.1}                   # [A/rad]
  k_2: {lower: 0.02, upper: 0.1}                   # [A/rad]
  f_r: {lower: 3.0, upper: 8.0}                    # [Hz]
  r_ret: {lower: 0.40, upper: 0.47}                # [m]
scenario:
  speeds: [1.0]
  duration: 10        # [s] about 20 hops
  window: 12          # scored hops: the last 12
objective:
  speed_error: 20     # RMS of per-hop speed error [m/s]
  pitch: 1            # pitch excursion over the scored hops [rad]
  hop_variation: 40   # hop-to-hop RMS change of speed [m/s] + pitch peak [rad]
  cost_of_transport: 0.05
constraints:
  pitch_max: 0.35     # [rad]
  pitch_min: -0.35    # [rad]
algorithm:
  name: cmaes
  max_evaluations: 480   # raised from 240 with the fast engine (issue 16): at 240 the regenerated best set missed the speed bands (1.134 m/s, RMS 0.133)
  population: 12
  initial_step: 0.15
  seed: 7
  penalty_weight: 10
stability:
  settle: 20
  newton: 2
  # The report's multipliers: the reduced stride map on the body's apex
  # state (z, xd, phi, phid), fitted over 48 starts after a lead stride
  # (src/optimize/regression_jacobian.h). Newton cannot certify a fixed point
  # of this gait: the sampled controller makes the map jump by a sample's
  # worth of motion (results/period_one_1ms/stability/stability.md).
  method: regression
acceptance:
  duration: 20
  speed_error_max: 0.1       # [m/s] the issue's band
  speed_rms_max: 0.05        # [m/s] per-hop RMS error: what makes this gait the repeating one
  pitch_max: 0.09            # [rad] +5 deg, the upper end of the issue's band
  pitch_min: -0.35           # [rad] -20 deg, the lower end of the issue's band
  period_min: 0.4            # [s]
  period_max: 0.6
  spectral_radius_max: 1.0   # on the 90 % bootstrap upper bound of the reduced map's radius
  reproduce_abs: 1.0e-6
  reproduce_rel: 1.0e-6
