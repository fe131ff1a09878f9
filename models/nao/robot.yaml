# NAO V5 (Aldebaran / SoftBank Robotics): qwalk's own MJCF built from primitive shapes.
# Schema: docs/ARCHITECTURE.md ("robot.yaml per built-in robot"); derivation: models/nao/README.md.
# The hip yaw-pitch is ONE motor shared by both legs: LHipYawPitch and RHipYawPitch are coupled by
# the joint equality `hip_yaw_pitch_coupling` (RHipYawPitch = LHipYawPitch). See README.md, "IK".
name: nao
team: Aldebaran (SoftBank Robotics)
height: 0.57            # [m]
licence: BSD-3-Clause (figures read from the ros-naoqi nao_robot nao_description URDF, NAO V5.0)
source: >-
  Figures (link masses, centres of mass, inertias, joint anchors, axes, limits, motor torques and
  speeds, sole and IMU frames) read from the nao_description URDF (naoV50 generated URDF); the
  MJCF is authored by qwalk from primitive shapes (see models/nao/README.md).
model: nao.xml
trunk_body: trunk

legs:                   # hip to ankle
  left: [LHipYawPitch, LHipRoll, LHipPitch, LKneePitch, LAnklePitch, LAnkleRoll]
  right: [RHipYawPitch, RHipRoll, RHipPitch, RKneePitch, RAnklePitch, RAnkleRoll]

sole_sites: {left: l_sole, right: r_sole}
imu_site: imu
foot_size: [0.16, 0.09]         # length x width [m] of the foot box
standing_trunk_height: 0.30     # trunk origin above the sole plane in the `stand` keyframe [m]

# Every non-leg actuated joint [rad]: at q = 0 the NAO arms point forward; shoulder pitch 1.45
# lowers them beside the body, shoulder roll 0.15 keeps them off the thighs, head level.
arm_pose:
  LShoulderPitch: 1.45
  LShoulderRoll: 0.15
  LElbowYaw: -1.2
  RShoulderPitch: 1.45
  RShoulderRoll: -0.15
  RElbowYaw: 1.2
  HeadYaw: 0.0
  HeadPitch: 0.0

# Bent-knee seed = the leg angles of the `stand` keyframe (soles flat, 0.11 m apart, trunk 0.30 m
# above them, centre of mass above the sole centres, LHipYawPitch = RHipYawPitch = 0). All pitch
# axes are +y on both sides: hip pitch < 0, knee > 0, ankle pitch < 0 on both legs.
ik_seed:
  LHipYawPitch: 0.0
  LHipRoll: 0.0094
  LHipPitch: -0.4972
  LKneePitch: 1.1457
  LAnklePitch: -0.6485
  LAnkleRoll: -0.0094
  RHipYawPitch: 0.0
  RHipRoll: -0.0094
  RHipPitch: -0.4972
  RKneePitch: 1.1457
  RAnklePitch: -0.6485
  RAnkleRoll: 0.0094

# Hand-tuned on the grass (qwalk.walk.run_walk, 10 s): the IK solves the coupled HipYawPitch as one
# joint (qwalk.ik.JointCoupling). x_bias cancels a backward creep when stepping in place.
default_params:         # WalkParams overrides
  freq: 2.0
  double_support_ratio: 0.03192
  trunk_height: 0.29
  foot_distance: 0.11
  foot_rise: 0.04
  trunk_pitch: 0.1
  trunk_pitch_p_coef_forward: 0.22241
  trunk_pitch_p_coef_turn: 0.16552
  trunk_phase: -0.00477
  trunk_swing: 0.26477
  trunk_z_movement: 0.0
  trunk_x_offset: 0.01
  trunk_y_offset: 0.0
  x_bias: 0.006                 # [m per step]

search_space:           # robot-specific ranges [lo, hi], reference §3.1 (PPS "nao" row)
  trunk_height: [0.28, 0.34]
  foot_distance: [0.08, 0.16]
  foot_rise: [0.05, 0.10]
  trunk_x_offset: [-0.05, 0.05]
  trunk_y_offset: [-0.05, 0.05]
  trunk_z_movement: [0.0, 0.025]

# Servo model (qwalk.robots.servos; schema in docs/ARCHITECTURE.md): per servo type the stall torque
# [N m] and no-load speed [rad/s] at `voltage` [V], scaled to the supply voltage by supply / voltage.
# The build step gives each joint forcerange +-stall torque, joint damping stall torque / no-load
# speed (the motor's back-EMF: torque falls linearly to zero at the no-load speed) and
# actuator_user[0] = the no-load speed (its rated speed). These figures are the single source:
# the MJCF carries none. Sources of every figure: README.md.
servos:
  supply_voltage: 21.6     # [V] NAO battery, nominal; taken as the URDF figures' voltage (none stated)
  types:
    hip_yaw_pitch:
      {stall_torque: 1.674, no_load_speed: 4.16174, voltage: 21.6,
       source: "half of the URDF HipYawPitch limit (effort 3.348 N m, velocity 4.16174 rad/s): its one motor drives the two coupled hinges"}
    motor_3_348:
      {stall_torque: 3.348, no_load_speed: 4.16174, voltage: 21.6,
       source: "SoftBank NAO V5 URDF <limit effort velocity> of HipRoll / AnkleRoll: 3.348 N m, 4.16174 rad/s"}
    motor_3_023:
      {stall_torque: 3.023, no_load_speed: 6.40239, voltage: 21.6,
       source: "SoftBank NAO V5 URDF <limit effort velocity> of HipPitch / KneePitch / AnklePitch: 3.023 N m, 6.40239 rad/s"}
    arm_1_329:
      {stall_torque: 1.329, no_load_speed: 8.26797, voltage: 21.6,
       source: "SoftBank NAO V5 URDF <limit effort velocity> of ShoulderPitch: 1.329 N m, 8.26797 rad/s"}
    arm_1_7835:
      {stall_torque: 1.7835, no_load_speed: 7.19407, voltage: 21.6,
       source: "SoftBank NAO V5 URDF <limit effort velocity> of LShoulderRoll: 1.7835 N m, 7.19407 rad/s"}
    arm_1_783:
      {stall_torque: 1.783, no_load_speed: 7.19407, voltage: 21.6,
       source: "SoftBank NAO V5 URDF <limit effort velocity> of RShoulderRoll: 1.783 N m, 7.19407 rad/s"}
    arm_1_547:
      {stall_torque: 1.547, no_load_speed: 8.26797, voltage: 21.6,
       source: "SoftBank NAO V5 URDF <limit effort velocity> of ElbowYaw / HeadYaw: 1.547 N m, 8.26797 rad/s"}
    arm_1_532:
      {stall_torque: 1.532, no_load_speed: 7.19407, voltage: 21.6,
       source: "SoftBank NAO V5 URDF <limit effort velocity> of HeadPitch: 1.532 N m, 7.19407 rad/s"}
  joints:
    hip_yaw_pitch: [LHipYawPitch, RHipYawPitch]
    motor_3_348: [LHipRoll, LAnkleRoll, RHipRoll, RAnkleRoll]
    motor_3_023: [LHipPitch, LKneePitch, LAnklePitch, RHipPitch, RKneePitch, RAnklePitch]
    arm_1_329: [LShoulderPitch, RShoulderPitch]
    arm_1_7835: [LShoulderRoll]
    arm_1_783: [RShoulderRoll]
    arm_1_547: [LElbowYaw, RElbowYaw, HeadYaw]
    arm_1_532: [HeadPitch]

# Control delay [ticks of 8 ms]. 0: qwalk sends each tick's targets at the start of the tick, and
# the paper's Webots simulation (which the Table 2 figures come from) had no bus latency; the
# robustness tests perturb it.
control_delay: 0
