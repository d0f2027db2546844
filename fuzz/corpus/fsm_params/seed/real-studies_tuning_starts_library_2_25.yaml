# Start of studies/tuning/fast_gait.yaml: the best set of gait_library_period_one at
# xdot_d = 2.25 m/s as committed before issue 16 (then
# results/gait_library_period_one/v_2.25/best_params.yaml, copied unchanged), the
# fastest gait of that library: 1.97 m/s mean over 20 s on the regularized-friction
# model; 1.99 m/s on the model with stiction (results/fast_gait/comparison.md).
k_p: 0.003523078195510189  # [0, 1] A/rad
phi_d: -0.16966690071624962  # [-0.5, 0.5] rad
zdot_d: 1.6140049120957036  # [-1, 2] m/s
i_c: 0.0007555189628374176  # [0, 0.01] A
r_max: 0.51537  # [0.1, 1] m
k_f: 0.04125513650471505  # [0, 1] rad/(m/s)
theta_b: 0.23501800328389777  # [-0.5, 0.5] rad
r_0: 0.4972214589491876  # [0.1, 1] m
r_ret: 0.45527136588244604  # [0.1, 1] m
f_s: 4.102781582393874  # [0.5, 50] Hz
f_r: 5.201153465284679  # [0.5, 50] Hz
k_1: 0.048450284912491426  # [0, 1] A/rad
k_2: 0.06160704306010224  # [0, 1] A/rad
xdot_d: 2.25  # [-3, 3] m/s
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
k_neutral: 0.37749626842873474  # [0, 2] 1
switch_debounce_time: 0  # [0, 0.1] s
phidot_ext: 0  # [-10, 10] rad/s
