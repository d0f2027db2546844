# Kenken, the hydraulic one-legged hopper: the model file.
#
# SI units throughout (m, kg, s, rad, N, Pa, m^3/s, A). Every key is required,
# unknown keys are refused, and each value is range-checked on load.
# "T1" = Hyon, Emura & Mita, "Dynamics-based control of a one-legged hopping
# robot", Proc. IMechE Part I 217 (2003), Table 1. "choice" = our documented
# choice where the paper gives no number (its figures and Table 3 are missing).

body:
  mass: 9.66               # T1: body mass including the boom
  inertia_about_hip: 0.46  # T1: body inertia around the hip
  com_x: 0.10              # T1 text: "CM offset from the hip joint is about 0.10 m"; ahead of the hip (choice of direction: the body extends forward, as a dog's trunk)
  com_z: 0.0               # choice: CM at hip height
  length: 0.85             # T1: body length
  tail_x: -0.20            # choice: rearmost body point 0.20 m behind the hip (fall detection only)

thigh:
  mass: 2.42               # T1 text
  length: 0.18             # T1
  com_fraction: 0.5        # choice, see shank
shank:
  mass: 0.75               # T1 text
  length: 0.18             # T1
  com_fraction: 0.2        # choice: with thigh 0.5 and foot 0.3 the leg inertia about the hip is 0.131 kg m^2 at r = 0.52 m and 0.069 at r = 0.31 m, T1's 0.13 and 0.07 (tests/sim/kenken_model_test.cc)
foot:
  mass: 0.43               # T1 text
  length: 0.18             # T1: ankle to toe tip (T1's 0.05 m toe is the distal part of the foot, contact at its tip)
  com_fraction: 0.3        # choice, see shank

leg:
  spring_stiffness: 20000.0  # T1: two springs of 10000 N/m each, in parallel
  spring_damping: 0.0        # choice: coil springs, no damper
  spring_solid_stiffness: 1.0e6  # choice: tension springs with closed coils are a stiff strut when pushed, which is what makes them "a member of the parallel four-bar linkage" in flight (paper sec. 2.1)
  spring_solid_damping: 500.0    # choice: the closed coils' contact loses energy
  spring_lever: 0.06         # T1: length of moment arm 0.06 m, read as the heel lever of the spring and its anchor on the thigh (parallelogram of Fig. 4)
  hip_min: -1.2217           # choice: 70 deg of hip flexion (thigh forward); the leg angle range it gives (about +-45 deg) is what limits fast hopping in the paper's section 5
  hip_max: 0.5236            # choice: 30 deg of hip extension
  knee_min: -2.1049          # T1: minimum leg length 0.31 m = 0.18 sqrt(5 + 4 cos q2)
  knee_max: -0.5794          # T1: maximum leg length 0.52 m (the straight leg, 0.54 m, is the singular four-bar)
  ankle_min: -2.618          # choice: -150 deg, the foot cannot fold onto the shank
  ankle_max: -0.0873         # choice: -5 deg, the ankle cannot straighten fully
  stop_stiffness: 2000.0     # choice: rubber end stops, 35 N m per degree
  stop_damping: 10.0         # choice

contact:
  friction_model: stiction # choice: elastic stiction (an anchor spring that holds a stuck toe); "regularized" is Coulomb's law smoothed over slip_velocity, the stiff old model (docs/simulation.md)
  stiffness: 5.0e6         # choice: rubber toe pad, about 2 mm of penetration at 500 N
  dissipation: 0.5         # choice: Hunt-Crossley c; restitution about 0.7 at 0.6 m/s impact
  friction: 0.8            # choice: rubber on floor
  slip_velocity: 0.02      # choice: used by friction_model regularized only; 0.01 m/s costs 3-4x the steps of 0.1 (shared/DEPENDENCIES.md)
  switch_threshold: 5.0    # choice: foot switch closes above 5 N
  tangential_stiffness: 2.0e5  # choice (stiction): a stuck toe deflects at most mu N / k = 2 mm at 500 N, as the rubber pad does normally
  tangential_damping: 600.0    # choice (stiction): damping ratio about 1 on the 0.43 kg foot; c/k = 3 ms is how fast a sliding anchor follows

hydraulics:
  supply_pressure: 14.0e6    # T1: ratings given at 14 MPa
  tank_pressure: 0.0         # choice: return line at atmospheric (gauge 0)
  vapour_pressure: -0.098e6  # physics: oil vapour pressure is a few kPa absolute
  relief_pressure: 15.4e6    # choice: relief set 10 % above supply, common practice
  relief_conductance: 3.5e-10  # choice: rated flow at 0.6 MPa override
  bulk_modulus: 0.69e9       # Merritt, Hydraulic Control Systems (1967) sec. 2.5: 100,000 psi as the design value of effective bulk modulus with hoses and air
  air_knee_pressure: 0.2e6   # choice: the oil softens below about 0.2 MPa (entrained air)
  rated_current: 0.010       # choice: 10 mA rated current, typical of small flapper-nozzle servovalves
  valve_frequency: 250.0     # choice per the issue: mini servovalve class, about 250 Hz
  valve_damping: 0.7         # choice: typical damping of a servovalve's second-order fit
  rated_flow: 1.99e-4        # chosen so that the no-load speed at 14 MPa is T1's 2.21 m/s: 11.9 L/min at 7 MPa valve drop, within the small-servovalve class
  rated_drop: 7.0e6          # catalogue convention: rated flow at 7 MPa total valve drop
  flow_regularisation: 1.0e4  # numerics: sqrt(dp) is linearised below 10 kPa
  bore_diameter: 14.145e-3   # chosen so that P_s A1 = T1's rated force 2200 N
  rod_diameter: 8.0e-3       # choice: 8 mm rod, area ratio 0.68
  stroke: 0.115              # choice: covers the hip's 100 deg on the 0.06 m arm with 5 mm at each end
  dead_volume: 3.0e-6        # choice: valve mounted directly on the cylinder (paper Fig. 7), short passages
  internal_leakage: 2.0e-13  # choice: 0.17 L/min across the piston at 14 MPa
  external_leakage: 0.0      # choice: no external leakage
  piston_mass: 0.15          # choice: piston, rod and oil
  coulomb_friction: 40.0     # choice: seal friction about 2 % of rated force (the paper reports "relatively large friction", sec. 3.3)
  viscous_friction: 100.0    # choice
  friction_velocity: 0.005   # numerics: Coulomb friction regularised over 5 mm/s
  moment_arm: 0.06           # T1: length of moment arm
  stroke_margin: 0.005       # choice: 5 mm of stroke left at each joint stop

simulation:
  integrator: sampled        # choice: the project's sample-to-sample embedded Runge-Kutta; "rkm" is Simbody's Runge-Kutta-Merson, the reference (docs/simulation.md)
  gravity: 9.80665
  accuracy: 1.0e-4           # integrator relative accuracy; tests/sim/convergence_test.cc shows results converge below it
  control_period: 0.0005     # paper sec. 2.2: single timer task at 0.5 ms
  output_interval: 0.001
  fall_hip_height: 0.12      # choice: hip below 0.12 m means the body is on the ground
  fall_pitch: 1.0472         # choice: |phi| above 60 deg is a fall
