# The robot's own limits (src/robot/robot_limits.h): hoptune-controller --limits
# checks every hardware parameter file against them. Install on the robot
# root-owned; see the threat model in docs/robot_protocol.md.
# Written by `hoptune export --robot-limits` from studies/models/kenken.yaml.
format: hoptune-robot-limits-1
robot_model: kenken
limits:
  current_max: 0.01  # A
  hip_min: -1.2217  # rad
  hip_max: 0.5236  # rad
  knee_min: -2.1049  # rad
  knee_max: -0.5794  # rad
  ankle_min: -2.618  # rad
  ankle_max: -0.0873  # rad
  leg_length_min: 0.3098782987295064  # m
  leg_length_max: 0.5200463001068041  # m
  leg_angle_min: -0.4  # rad
  leg_angle_max: 0.4  # rad
  position_gain_max: 0.5  # A/rad
  rate_gain_max: 0.005  # A/(rad/s)
  speed_gain_max: 0.5  # rad/(m/s)
  loop_period: 0.0005  # s
  rate_cutoff_min: 5  # Hz
  rate_cutoff_max: 250  # Hz
  fall_z_min_floor: 0.15  # m
  fall_phi_max_ceiling: 1  # rad
  x_abs_max: 1000  # m
  z_min: -0.05  # m
  z_max: 1.5  # m
  phi_abs_max: 3.14159265358979  # rad
  joint_margin: 0.3  # rad
  linear_rate_max: 20  # m/s
  pitch_rate_max: 50  # rad/s
  joint_rate_max: 200  # rad/s
