# Start of studies/tuning/gait_library_period_one.yaml (and, for the keys it does not tune, of
# gait_library_robust.yaml): a best set of study period_one_1ms, copied unchanged from an earlier
# run of that study; results/period_one_1ms/best_params.yaml was regenerated since and now holds
# other values (k_p 0.00666 against 0.00406 here). The repeating 1.0 m/s gait, with the stance
# attitude law acting from touchdown (hold_attitude = 1).
k_p: 0.004061424344427223  # [0, 1] A/rad
phi_d: -0.22435957072854756  # [-0.5, 0.5] rad
zdot_d: 1.6140049120957036  # [-1, 2] m/s
i_c: 0.0005919676680310337  # [0, 0.01] A
r_max: 0.51537  # [0.1, 1] m
k_f: 0.027526778515399822  # [0, 1] rad/(m/s)
theta_b: 0.2276978871966689  # [-0.5, 0.5] rad
r_0: 0.4972214589491876  # [0.1, 1] m
r_ret: 0.45527136588244604  # [0.1, 1] m
f_s: 4.102781582393874  # [0.5, 50] Hz
f_r: 5.201153465284679  # [0.5, 50] Hz
k_1: 0.048450284912491426  # [0, 1] A/rad
k_2: 0.06160704306010224  # [0, 1] A/rad
xdot_d: 1  # [-3, 3] m/s
stance_time_initial: 0.2  # [0.01, 1] s
i1_max: 0.01  # [0, 0.01] A
i2_max: 0.01  # [0, 0.01] A
link_length: 0.18  # [0.05, 0.5] m
sample_period: 0.0005  # [1.0e-05, 0.01] s
rate_cutoff_frequency: 50  # [0.1, 1000] Hz
bottom_min_time: 0.01  # [0, 0.1] s
fall_z_min: 0.2  # [0, 1] m
fall_phi_max: 0.8  # [0, 1.5] rad
fall_stance_max: 0.5  # [0.05, 5] s
fall_flight_max: 1  # [0.05, 10] s
touchdown_frame_world: 1  # [0, 1] -
k_d: 0.0004415580837275463  # [0, 1] A/(rad/s)
pitch_two_sided: 1  # [0, 1] -
hold_attitude: 1  # [0, 1] -
ext_end_on_phidot: 0  # [0, 1] -
k_neutral: 0.5336146543106131  # [0, 2] 1
switch_debounce_time: 0  # [0, 0.1] s
phidot_ext: 0  # [-10, 10] rad/s
