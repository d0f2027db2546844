# Candidate A (trial 6058): best vertical hopping found, xdot_d = 0.
# NOT a baseline: an interim candidate of the section-5 tuning (studies/section5/README.md).
# xdot_d=0: 7 hops / 3.4 s then falls (binary of 04:27); 5 hops / 2.6 s with the binary of 04:40.
# Keys marked 'search' were found by the local random search of README.md section 3;
# all other keys are the values of studies/fsm_baseline.yaml at commit 249a482.

# --- stance, eqs. (15)-(16) ---
k_p: 0.0159    # search (README.md sec. 3), was 0.05
phi_d: -0.2713    # search (README.md sec. 3), was -0.1
zdot_d: 2    # search (README.md sec. 3), was 0.3
i_c: 0.0009    # search (README.md sec. 3), was 0.006
r_max: 0.5195    # search (README.md sec. 3), was 0.50

# --- flight, eqs. (17)-(22) ---
k_f: 0.0688    # search (README.md sec. 3), was 0.05
theta_b: 0.0896    # search (README.md sec. 3), was 0.2
r_0: 0.4911    # search (README.md sec. 3), was 0.45
r_ret: 0.4579    # search (README.md sec. 3), was 0.38
f_s: 5.3187    # search (README.md sec. 3), was 3.0
f_r: 5.5333    # search (README.md sec. 3), was 6.0
k_1: 0.05    # search (README.md sec. 3), was 0.05
k_2: 0.0605    # search (README.md sec. 3), was 0.05
xdot_d: 0.0          # [m/s] vertical hopping (this candidate was searched at xdot_d = 0)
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
