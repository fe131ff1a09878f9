# Bez (UTRA): qwalk's own MJCF built from primitive shapes.
# Schema: docs/ARCHITECTURE.md ("robot.yaml per built-in robot").
name: bez
team: UTRA (University of Toronto Robotics Association)
height: 0.5            # [m]
licence: Apache-2.0  # licence of the source figures (c) UTRA, UTRA_bez_robot bez_description + HLVS Bez PROTO
source: >-
  Figures (masses, centres of mass, inertias from the HLVS Bez PROTO; joint anchors, axes, limits,
  link boxes, servo torque and speed from the UTRA bez_description URDF) read by qwalk; the MJCF is
  authored by qwalk from primitive shapes (see models/bez/README.md).
model: bez.xml
trunk_body: trunk

legs:                   # hip to ankle
  left: [left_leg_motor_0, "left_leg_motor_1 [hip]", left_leg_motor_2, left_leg_motor_3, left_leg_motor_4, left_leg_motor_5]
  right: [right_leg_motor_0, "right_leg_motor_1 [hip]", right_leg_motor_2, right_leg_motor_3, right_leg_motor_4, right_leg_motor_5]

sole_sites: {left: l_sole, right: r_sole}
imu_site: imu
foot_size: [0.09, 0.074]       # length x width [m]
standing_trunk_height: 0.175     # trunk origin above the sole plane in the `stand` keyframe [m]

# Every non-leg actuated joint [rad]: arms hanging, elbows bent 0.5 rad forward, head level.
arm_pose:
  "left_arm_motor_0 [shoulder]": 0.0
  left_arm_motor_1: 0.5
  "right_arm_motor_0 [shoulder]": 0.0
  right_arm_motor_1: 0.5
  head_motor_0: 0.0
  head_motor_1: 0.0

# Bent-knee seed = the leg angles of the `stand` keyframe (soles flat, 0.1 m apart, trunk 0.175 m
# above them, centre of mass above the foot-box centres).
ik_seed:
  left_leg_motor_0: 0.0
  "left_leg_motor_1 [hip]": 0.1031
  left_leg_motor_2: 0.5764
  left_leg_motor_3: -1.1829
  left_leg_motor_4: 0.6065
  left_leg_motor_5: -0.1031
  right_leg_motor_0: 0.0
  "right_leg_motor_1 [hip]": 0.1031
  right_leg_motor_2: 0.5764
  right_leg_motor_3: -1.1829
  right_leg_motor_4: 0.6065
  right_leg_motor_5: -0.1031

# WalkParams overrides, hand-tuned to walk forward on the grass with servo speed limits and contact
# that holds (10 s at 0.09 m/s: 0.89 m; in place -0.02 m; it still falls walking backward).
default_params:
  freq: 1.98138
  double_support_ratio: 0.03192
  trunk_pitch: 0.13486
  trunk_pitch_p_coef_forward: 0.22241
  trunk_pitch_p_coef_turn: 0.16552
  trunk_phase: -0.00477
  trunk_swing: 0.26477
  trunk_z_movement: 0.0
  trunk_height: 0.175
  foot_distance: 0.1
  foot_rise: 0.03
  trunk_x_offset: 0.0
  trunk_y_offset: 0.0
  x_speed_multiplier: 1.0

search_space:           # robot-specific ranges [lo, hi] (reference §3.1, PPS walk_engine_optimization.py)
  trunk_height: [0.14, 0.2]
  foot_distance: [0.07, 0.14]
  foot_rise: [0.03, 0.08]
  trunk_x_offset: [-0.03, 0.03]
  trunk_y_offset: [-0.03, 0.03]
  trunk_z_movement: [0.0, 0.05]

# Servo model (qwalk.robots.servos; schema in docs/ARCHITECTURE.md): per servo type the stall torque
# [N m] and no-load speed [rad/s] at `voltage` [V], scaled to the supply voltage by supply / voltage.
# The build step gives each joint forcerange +-stall torque, joint damping stall torque / no-load
# speed (the motor's back-EMF: torque falls linearly to zero at the no-load speed) and
# actuator_user[0] = the no-load speed (its rated speed). These figures are the single source:
# the MJCF carries none. Sources of every figure: README.md.
servos:
  supply_voltage: 14.8     # [V], the voltage of the PROTO / datasheet figures
  types:
    MX-28:
      {stall_torque: 3.1, no_load_speed: 7.02, voltage: 14.8,
       source: "Bez.proto mx28_max_torque / mx28_max_velocity; Robotis MX-28 datasheet: 3.1 N m, 67 rpm (7.02 rad/s) at 14.8 V"}
  joints:
    MX-28: [left_leg_motor_0, "left_leg_motor_1 [hip]", left_leg_motor_2, left_leg_motor_3, left_leg_motor_4, left_leg_motor_5, right_leg_motor_0, "right_leg_motor_1 [hip]", right_leg_motor_2, right_leg_motor_3, right_leg_motor_4, right_leg_motor_5, "left_arm_motor_0 [shoulder]", left_arm_motor_1, "right_arm_motor_0 [shoulder]", right_arm_motor_1, head_motor_0, head_motor_1]

# Control delay [ticks of 8 ms]. 0: qwalk sends each tick's targets at the start of the tick, and
# the paper's Webots simulation (which the Table 2 figures come from) had no bus latency; the
# robustness tests perturb it.
control_delay: 0
