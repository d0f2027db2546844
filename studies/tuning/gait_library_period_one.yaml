# Study 2 of issue 5, second library: one tuned set per desired speed from 0
# to 2.5 m/s in 0.25 m/s steps, grown outward in both directions from the
# repeating 1.0 m/s gait of study period_one_1ms (start
# studies/tuning/starts/period_one_1ms.yaml). The speeds are tuned in the
# order listed, and each starts from the best set of the nearest speed tuned
# before it, so 1.25 starts from 1.0, 0.75 from 1.0, 1.5 from 1.25, and so on.
# The first library (gait_library.yaml) climbed from 0 m/s with the
# hand-tuned baseline's stance law and six gains; its gaits above 1.25 m/s
# lagged the desired speed by up to 0.8 m/s. This one keeps the continuous
# stance law (hold_attitude = 1) and weights hop-to-hop variation as
# period_one_1ms does, over the six gains that set thrust, attitude and foot
# placement. CMA-ES with a small step (0.08): each start is already a gait.
name: gait_library_period_one
description: "Gait library 0-2.5 m/s grown both ways from the period-one 1.0 m/s gait"
model: studies/models/kenken.yaml
start: studies/tuning/starts/period_one_1ms.yaml
parameters:
  k_p: {lower: 0.002, upper: 0.04, scale: log}    # [A/rad]
  phi_d: {lower: -0.35, upper: 0.05}               # [rad]
  i_c: {lower: 0.0003, upper: 0.002}               # [A]
  k_f: {lower: 0.0, upper: 0.2}                    # [rad/(m/s)]
  theta_b: {lower: 0.0, upper: 0.4}                # [rad]
  k_neutral: {lower: 0.2, upper: 1.2}              # [1]
scenario:
  speeds: [1.0, 1.25, 0.75, 1.5, 0.5, 1.75, 0.25, 2.0, 0.0, 2.25, 2.5]
  warm_start: true
  duration: 10        # [s] about 20 hops
  window: 12          # scored hops: the last 12
objective:
  speed_error: 20     # RMS of per-hop speed error [m/s]
  pitch: 1            # pitch excursion over the scored hops [rad]
  hop_variation: 40   # hop-to-hop RMS change of speed [m/s] + pitch peak [rad]
constraints:
  pitch_max: 0.35     # [rad]
  pitch_min: -0.35    # [rad]
algorithm:
  name: cmaes
  max_evaluations: 128   # raised from 64 with the fast engine (issue 16): 16 generations of 8 per speed
  population: 8
  initial_step: 0.08
  seed: 3
  penalty_weight: 10
stability:
  settle: 20
  newton: 2
  # Each speed's multipliers: the reduced stride map on the body's apex
  # state, fitted over 24 starts (12 antithetic pairs) after a lead stride,
  # two pairs each (src/optimize/regression_jacobian.h); half the cloud of
  # period_one_1ms, so that `hoptune check` can recompute eleven of them.
  method: regression
  pairs: 12
  # Cloud half-width: the first of 0.05, 0.1 and 0.2 of each state's scale
  # (0.05: 5 mm of apex height, 0.05 m/s, 0.005 rad, 0.05 rad/s) at which the
  # fit explains at least half of each fitted state's variance. The smallest
  # cloud above the gait's own jitter has the least curvature in it: at 0.2
  # curvature dominated the steady slow gaits (0.75 m/s: radius 1.12 at 0.2,
  # 0.90 at 0.05, the residual 7 times smaller), while the gaits whose hop
  # speeds vary by 0.05-0.1 m/s (1.0, 1.25 m/s) need more than 0.05 to rise
  # above that variation. The amplitude study is
  # results/gait_library_period_one/amplitude.md.
  amplitude: [0.05, 0.1, 0.2]
  # When the kept fit's 90 % interval still contains 1 (undecided), the
  # whole ladder runs again with 24 pairs and its result is the report's.
  # Regenerated with the fast engine (issue 16), 12 pairs left 1.0, 1.25
  # and 1.5 m/s undecided; 24 pairs decide the first two (library.md's
  # footnote). The report keeps the first cloud's interval.
  pairs_undecided: 24
  # 1e-6 instead of 1e-9: the map's jitter from the 0.5 ms sampling is far
  # above the integrator's error at either (0.75 m/s, amplitude 0.1: radius
  # 0.854 at 1e-6, 0.865 at 1e-9, inside each other's intervals), and the
  # strides run twice as fast, which `hoptune check` pays for in CI.
  accuracy: 1.0e-6
acceptance:
  duration: 20
  # Every desired speed must hop 20 s without falling (no bound above which
  # a fall is accepted), and the reduced map's 90 % upper bound of the
  # spectral radius must be below 1 (from the 24-pair cloud where the
  # 12-pair one was undecided) at every speed but 1.5 m/s: regenerated with
  # the stiction model and the fast engine (issue 16), its interval is
  # 1.006 [0.86, 1.11] even with 24 pairs, so the library claims no
  # stability there. The recorded radii and bounds must reproduce everywhere.
  spectral_radius_max: 1.0
  spectral_radius_except: [1.5]
  # The speed transition (issue 17): the library's sets scheduled over one
  # desired-speed profile from 0 up to 2.5 m/s and back down to 0.5 m/s in
  # one run, switched (or blended) at flight apexes; it must not fall.
  # results/gait_library_period_one/transition/README.md has its outputs.
  transition: {profile: "0:0,2:0,12:2.5,16:2.5,28:0.5", duration: 30, shape: ramp, blend: interpolate}
