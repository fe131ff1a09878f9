# Darwin-OP / ROBOTIS OP2 (Robotis): qwalk's own MJCF built from primitive shapes.
# Schema: docs/ARCHITECTURE.md ("robot.yaml per built-in robot").
name: darwin_op2
team: Robotis
height: 0.45            # [m]
licence: Apache-2.0  # licence of the source figures (c) ROBOTIS, robotis_op2_description URDF
source: >-
  Figures (link masses, joint anchors, axes, limits, servo torque and speed) read from the Robotis
  robotis_op2_description URDF; the MJCF is authored by qwalk from primitive shapes, centres of mass and
  inertias from those shapes (see models/darwin_op2/README.md).
model: darwin_op2.xml
trunk_body: trunk

legs:                   # hip to ankle
  left: [LHipYaw, LHipRoll, LHipPitch, LKnee, LAnklePitch, LAnkleRoll]
  right: [RHipYaw, RHipRoll, RHipPitch, RKnee, RAnklePitch, RAnkleRoll]

sole_sites: {left: l_sole, right: r_sole}
imu_site: imu
foot_size: [0.1085, 0.0747]       # length x width [m]
standing_trunk_height: 0.22     # trunk origin above the sole plane in the `stand` keyframe [m]

# Every non-leg actuated joint [rad]: upper arms down 0.2 rad out, forearms 0.8 rad below horizontal (q = 0 holds them forward), head level.
arm_pose:
  LShoulderPitch: 0.0
  LShoulderRoll: -0.2
  LElbow: -0.8
  RShoulderPitch: 0.0
  RShoulderRoll: 0.2
  RElbow: 0.8
  HeadPan: 0.0
  HeadTilt: 0.0

# Bent-knee seed = the leg angles of the `stand` keyframe (soles flat, 0.09 m apart, trunk 0.22 m
# above them, centre of mass above the foot-box centres).
ik_seed:
  LHipYaw: 0.0
  LHipRoll: -0.0514
  LHipPitch: 0.6323
  LKnee: -1.1528
  LAnklePitch: -0.5205
  LAnkleRoll: -0.0514
  RHipYaw: -0.0
  RHipRoll: 0.0514
  RHipPitch: -0.6323
  RKnee: 1.1528
  RAnklePitch: 0.5205
  RAnkleRoll: 0.0514

default_params:         # WalkParams overrides, hand-tuned to walk forward on the grass
  freq: 1.6
  double_support_ratio: 0.03192
  trunk_pitch: 0.13486
  trunk_pitch_p_coef_forward: 0.22241
  trunk_pitch_p_coef_turn: 0.16552
  trunk_phase: -0.00477
  trunk_swing: 0.26477
  trunk_z_movement: 0.0
  trunk_height: 0.22
  foot_distance: 0.09
  foot_rise: 0.03
  trunk_x_offset: 0.01
  trunk_y_offset: 0.0
  x_speed_multiplier: 1.5

search_space:           # robot-specific ranges [lo, hi] (reference §3.1, PPS walk_engine_optimization.py)
  trunk_height: [0.17, 0.24]
  foot_distance: [0.08, 0.12]
  foot_rise: [0.05, 0.15]
  trunk_x_offset: [-0.03, 0.03]
  trunk_y_offset: [-0.03, 0.03]
  trunk_z_movement: [0.0, 0.03]

# Servo model (qwalk.robots.servos; schema in docs/ARCHITECTURE.md): per servo type the stall torque
# [N m] and no-load speed [rad/s] at `voltage` [V], scaled to the supply voltage by supply / voltage.
# The build step gives each joint forcerange +-stall torque, joint damping stall torque / no-load
# speed (the motor's back-EMF: torque falls linearly to zero at the no-load speed) and
# actuator_user[0] = the no-load speed (its rated speed). These figures are the single source:
# the MJCF carries none. Sources of every figure: README.md.
servos:
  supply_voltage: 12.0     # [V], taken as the voltage of the URDF figures (the URDF states none)
  types:
    MX-28:
      {stall_torque: 2.8, no_load_speed: 5.655, voltage: 12.0,
       source: "Robotis darwin-op2 URDF <limit effort=2.8 velocity=5.655> on every joint (the MX-28 datasheet gives 2.5 N m, 55 rpm at 12 V)"}
  joints:
    MX-28: [LHipYaw, LHipRoll, LHipPitch, LKnee, LAnklePitch, LAnkleRoll, RHipYaw, RHipRoll, RHipPitch, RKnee, RAnklePitch, RAnkleRoll, LShoulderPitch, LShoulderRoll, LElbow, RShoulderPitch, RShoulderRoll, RElbow, HeadPan, HeadTilt]

# Control delay [ticks of 8 ms]. 0: qwalk sends each tick's targets at the start of the tick, and
# the paper's Webots simulation (which the Table 2 figures come from) had no bus latency; the
# robustness tests perturb it.
control_delay: 0
