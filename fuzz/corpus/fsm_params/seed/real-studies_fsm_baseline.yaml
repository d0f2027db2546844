# Baseline parameters of the FSM hopping controller (src/controller/fsm_params.h,
# eqs. (15)-(22) and Table 2 of Hyon, Emura and Mita), with the opt-in extensions
# of studies/section5/README.md section 6 ('Extensions that made it hop').
# All values SI; every key is required. 'search' = trial 71 of the local random
# search of README section 6 (/tmp/tune5/search.py; score: survival at
# xdot_d = 0, 1.0, 0.5 over 8 s plus speed accuracy), re-checked over 20 s.
# Keys not marked keep their values of fsm_baseline.yaml at 249a482.

# --- stance, eqs. (15)-(16) ---
k_p: 0.01149    # search (local random search, README sec. 6), started from 0.0159 of candidate A
phi_d: -0.11187    # search; hand start -0.1 (with the two-sided law -0.27 drove the body nose-down in the first stance)
zdot_d: 1.9906    # search, started from 2 of candidate A
i_c: 0.00086    # search, started from 0.0009 of candidate A
r_max: 0.51537    # search, started from 0.5195 of candidate A

# --- flight, eqs. (17)-(22) ---
k_f: 0.06914    # search, started from 0.0688 of candidate A (0.12-0.2 made hopping at xdot_d = 0 unstable)
theta_b: 0.18773    # search; hand start 0.17 = fitted neutral world angle at rest (README sec. 6, fit.py)
r_0: 0.49154    # search, started from 0.4911 of candidate A
r_ret: 0.44529    # search, started from 0.4579 of candidate A
f_s: 4.78169    # search, started from 5.3187 of candidate A
f_r: 5.5333    # from candidate A (previous search, README sec. 3); not searched here
k_1: 0.05    # from candidate A (previous search, README sec. 3); not searched here
k_2: 0.0605    # from candidate A (previous search, README sec. 3); not searched here
xdot_d: 1.0          # [m/s] the paper's main experiment (Figs. 20-22); sweeps override it with --speed
stance_time_initial: 0.2  # [s] hand guess: the first simulated stance lasted about 0.19 s

# --- actuators and geometry ---
i1_max: 0.010        # [A] servovalve rated current, 10 mA
i2_max: 0.010        # [A] servovalve rated current, 10 mA
link_length: 0.18    # [m] Table 1: thigh, shank and foot length

# --- rate estimator ---
sample_period: 0.0005       # [s] the paper's 0.5 ms timer task (section 2.2)
rate_cutoff_frequency: 50.0 # [Hz] hand guess: 3.2 ms lag, short against a ~0.15 s stance

# --- event and fall detection (our additions) ---
bottom_min_time: 0.01  # [s] hand guess: about three filter time constants after touchdown
fall_z_min: 0.20       # [m] hand guess: below the 0.31 m minimum leg length at any usable leg angle
fall_phi_max: 0.8      # [rad] hand guess: 46 deg; the simulated passive drop reaches 0.68 rad and lands
fall_stance_max: 0.5   # [s] hand guess: about three times the expected stance time
fall_flight_max: 1.0   # [s] hand guess: about three times the expected flight time

# --- extensions (src/controller/fsm_params.h; the paper's law is 0 for the switches and k_d, 1 for k_neutral) ---
touchdown_frame_world: 1  # [-] hand: extension (1), Raibert's world-frame foot placement
k_d: 0.00055    # search; hand start 0.0007 from a k_d sweep at xdot_d = 0 (0 and 0.002 fall in the first stance)
pitch_two_sided: 1.0    # hand: extension (2) of the README, kept by the search
hold_attitude: 0.0    # hand: 1 drove the nose down after td_pos (runs a0-a5, c4-c6); the search kept 0
ext_end_on_phidot: 0      # [-] 0: ext_max as Table 2; extension (3) not needed: pitch stays within -13..+21 deg with (1), (2)
phidot_ext: 0.0           # [rad/s] unused while ext_end_on_phidot = 0
switch_debounce_time: 0.0 # [s] 0: no debounce (added late, not tried in the search)
k_neutral: 0.57035    # search; hand start 0.5 = fitted neutral-angle slope 0.12 rad/(m/s) over eq. (18)'s 0.25
