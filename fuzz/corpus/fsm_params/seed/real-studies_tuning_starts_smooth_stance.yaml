# Start of studies/tuning/period_one_1ms.yaml: study 1's best set (results/tune_1ms/best_params.yaml)
# with the stance attitude law made continuous: hold_attitude = 1 (the PITCH law also acts in
# HOLD, so crossing phi_d before the bottom no longer switches the hip current), and
# k_d = 0.0002 (halved: with the law active from touchdown, the impact's pitch-rate spike
# otherwise saturates the hip command).
k_p: 0.010094431511696424  # [0, 1] A/rad
phi_d: -0.10011294264235024  # [-0.5, 0.5] rad
zdot_d: 1.8416834296790734  # [-1, 2] m/s
i_c: 0.0007465050009373198  # [0, 0.01] A
r_max: 0.51537  # [0.1, 1] m
k_f: 0.03725649368303981  # [0, 1] rad/(m/s)
theta_b: 0.22720205694364354  # [-0.5, 0.5] rad
r_0: 0.47728257862722173  # [0.1, 1] m
r_ret: 0.44529  # [0.1, 1] m
f_s: 4.7247059993844065  # [0.5, 50] Hz
f_r: 5.5333  # [0.5, 50] Hz
k_1: 0.05822121413753603  # [0, 1] A/rad
k_2: 0.0605  # [0, 1] A/rad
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
k_d: 0.0002  # [0, 1] A/(rad/s)
pitch_two_sided: 1  # [0, 1] -
hold_attitude: 1  # [0, 1] -
ext_end_on_phidot: 0  # [0, 1] -
k_neutral: 0.3337836143549035  # [0, 2] 1
switch_debounce_time: 0  # [0, 0.1] s
phidot_ext: 0  # [-10, 10] rad/s
