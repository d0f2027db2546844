# Baseline parameters of the FSM hopping controller (src/controller/fsm_params.h,
# eqs. (15)-(22) and Table 2 of Hyon, Emura and Mita, "Dynamics-based control of
# a one-legged hopping robot"). All values SI; every key is required.
#
# Except where a source is named, each value is an initial hand guess, to be
# tuned in simulation. The paper's Table 3 (its own values) is missing from our
# copy, so nothing here is taken from it. Kenken facts used for the guesses
# (Table 1): body 9.66 kg, total 13.26 kg, links 0.18 m, leg spring 2 x 10000
# N/m, actuators 2200 N / 2.21 m/s on a 0.06 m arm (about 132 N m and 37 rad/s
# at the rated 10 mA servovalve current).

# --- stance, eqs. (15)-(16) ---
k_p: 0.05            # [A/rad] hand guess: 0.1 rad pitch error -> 5 mA, half the rated current
phi_d: -0.1          # [rad] hand guess: the paper's pitch oscillates in 0 .. -15 deg (Fig. 22)
zdot_d: 0.3          # [m/s] hand guess: knee thrust stops once the hip rises at 0.3 m/s
i_c: 0.006           # [A] hand guess: 60 % of the rated 10 mA for the knee thrust
r_max: 0.50          # [m] hand guess: below the 0.52 m maximum leg length of Table 1

# --- flight, eqs. (17)-(22) ---
k_f: 0.05            # [rad/(m/s)] hand guess: 1 m/s speed error -> 2.9 deg of foot placement
theta_b: 0.2         # [rad] hand guess: puts the toe under the CM, which is about 0.10 m ahead of the hip
                     # (section 2.2): atan(0.10/0.45) = 0.22. With 0 the first simulated touchdown
                     # (sim at commit b020f00) landed the toe behind the CM and the nose dived.
r_0: 0.45            # [m] hand guess: nominal touchdown leg length, mid-range of 0.31-0.52 m
r_ret: 0.38          # [m] hand guess: retract by about 0.07 m mid-flight to clear the ground
f_s: 3.0             # [Hz] hand guess: theta reaches theta_f at 1/(2 f_s) = 0.17 s, within a ~0.3 s flight
f_r: 6.0             # [Hz] hand guess: r is back at r_0 after 1/f_r = 0.17 s, before the first touchdown
                     # of the 0.1 m drop (about 0.16 s in simulation); 4 Hz touched down retracted.
k_1: 0.05            # [A/rad] hand guess: about a 5 ms closed-loop time constant at 37 rad/s per 10 mA
k_2: 0.05            # [A/rad] hand guess: same reasoning as k_1
xdot_d: 1.0          # [m/s] the paper's main experiment (Figs. 20-22) runs at 1 m/s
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

# --- extensions (src/controller/fsm_params.h; 0 = the paper's law) ---
touchdown_frame_world: 0  # [-] 0: theta_f body-relative as in the paper (eq. 17)
k_d: 0.0                  # [A/(rad/s)] 0: no pitch-rate damping (Table 2 PITCH, eq. 15)
pitch_two_sided: 0        # [-] 0: eq. (15) one-sided in EXTEND
hold_attitude: 0          # [-] 0: HOLD commands i1 = 0 (Table 2)
ext_end_on_phidot: 0      # [-] 0: ext_max on r >= r_max or zdot - zdot_d > 0 (Table 2)
phidot_ext: 0.0           # [rad/s] unused while ext_end_on_phidot = 0
switch_debounce_time: 0.0 # [s] 0: Table 2's foot-switch events, no debounce
k_neutral: 1.0           # [1] 1: the neutral angle of eq. (18) as printed
