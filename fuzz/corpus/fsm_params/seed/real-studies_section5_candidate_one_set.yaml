# One-set candidate (2026-12-17, studies/section5/README.md section 7): NOT the
# baseline. The library's 0.5 m/s set (results/gait_library_period_one/v_0.50)
# with its foot placement and pitch target re-tuned by hand so that one set
# serves every xdot_d. 20 s from the 0.1 m drop: 0 -> 0.30 m/s, 0.5 -> 0.81,
# 1.0 -> 1.03 (within +-0.1 from the 7th hop on, periods 0.385-0.455 s,
# pitch -22.7..+0.4 deg), 1.5 -> 1.14 m/s with +-0.24 m/s hop to hop
# (results/section5/one_set). Four keys
# differ from the library's set; they are marked 'hand'.
# hoptune FsmParams (src/controller/fsm_params.h). SI units; the
# comment after each value gives its unit and valid range.
k_p: 0.0033167144201755624  # [0, 1] A/rad
phi_d: -0.22  # hand: between the library's -0.19 (0.5 m/s) and -0.24 (1.0 m/s); -0.20 makes 1.0 m/s irregular
zdot_d: 1.6140049120957036  # [-1, 2] m/s
i_c: 0.0004062446806190205  # [0, 0.01] A
r_max: 0.51537  # [0.1, 1] m
k_f: 0.08  # hand: between the library's 0.13 (0.5 m/s) and 0.068 (1.0 m/s); 0.07 and 0.09-0.12 give period-2/3 hop patterns at 1.0 m/s
theta_b: 0.215  # hand: neutral world angle at rest fitted from runs at xdot_d = 0 and 0.5; 0.228 and above run backward and fall at xdot_d = 0
r_0: 0.4972214589491876  # [0.1, 1] m
r_ret: 0.45527136588244604  # [0.1, 1] m
f_s: 4.102781582393874  # [0.5, 50] Hz
f_r: 5.201153465284679  # [0.5, 50] Hz
k_1: 0.048450284912491426  # [0, 1] A/rad
k_2: 0.06160704306010224  # [0, 1] A/rad
xdot_d: 0.5  # [-3, 3] m/s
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
k_neutral: 0.55  # hand: fitted neutral-angle slope (about 0.126 rad per m/s) over the asin term of eq. (18)
switch_debounce_time: 0  # [0, 0.1] s
phidot_ext: 0  # [-10, 10] rad/s
