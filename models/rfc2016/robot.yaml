# RFC2016 (01.RFC Berlin): qwalk's own MJCF built from primitive shapes.
# Schema: docs/ARCHITECTURE.md ("robot.yaml per built-in robot"); derivation: models/rfc2016/README.md.
# LICENCE NOTE: the source figures are CC BY-NC-SA 4.0 (non-commercial, share-alike); this model,
# as a work derived from those figures, is under CC BY-NC-SA 4.0 too, not under qwalk's MIT licence.
name: rfc2016
team: 01.RFC Berlin
height: 0.65            # [m]
licence: >-
  CC BY-NC-SA 4.0 (c) 01.RFC Berlin: figures read from the RFC2016 HLVS Webots PROTO and URDF;
  this derived model is CC BY-NC-SA 4.0 as well (non-commercial use only, share alike)
source: >-
  Figures (link masses, centres of mass, inertias, joint anchors, axes, limits, servo torques,
  speeds and damping, bounding boxes, sole frames) read from the 01.RFC Berlin HLVS Webots PROTO
  RFCRobot2016Core.proto (masses) and checked against rfc_description robot.urdf; the MJCF is
  authored by qwalk from primitive shapes (see models/rfc2016/README.md).
model: rfc2016.xml
trunk_body: trunk

legs:                   # hip to ankle
  left: [LeftHipYaw, LeftHipRoll, LeftHipPitch, LeftKnee, LeftFootPitch, LeftFootRoll]
  right: [RightHipYaw, RightHipRoll, RightHipPitch, RightKnee, RightFootPitch, RightFootRoll]

sole_sites: {left: l_sole, right: r_sole}
imu_site: imu
foot_size: [0.1677, 0.1055]     # length x width [m], the PROTO foot bounding box
standing_trunk_height: 0.39     # trunk origin above the sole plane in the `stand` keyframe [m]

# Every non-leg actuated joint [rad]: arms hang beside the body at q = 0; elbows bent 0.3 rad
# forward (LeftElbow axis +y, RightElbow axis -y), head level.
arm_pose:
  LeftShoulderPitch: 0.0
  LeftShoulderRoll: 0.0
  LeftElbow: -0.3
  RightShoulderPitch: 0.0
  RightShoulderRoll: 0.0
  RightElbow: 0.3
  HeadYaw: 0.0
  HeadPitch: 0.0

# Bent-knee seed = the leg angles of the `stand` keyframe (soles flat, 0.15 m apart, trunk 0.39 m
# above them, centre of mass above the sole centres). The PROTO gives both legs the same pitch
# axes (hip and knee +y, foot pitch -y), so both legs have the same signs.
ik_seed:
  LeftHipYaw: 0.0
  LeftHipRoll: 0.0214
  LeftHipPitch: -0.5556
  LeftKnee: 0.9182
  LeftFootPitch: 0.3626
  LeftFootRoll: 0.0214
  RightHipYaw: 0.0
  RightHipRoll: -0.0207
  RightHipPitch: -0.5558
  RightKnee: 0.9185
  RightFootPitch: 0.3627
  RightFootRoll: -0.0207

# WalkParams overrides of the built-in defaults, hand-tuned on a small grid (trunk_height 0.37/0.39,
# foot_distance 0.15/0.17, trunk_pitch 0/0.15/0.3, trunk_x_offset -0.02/0/0.02): the trunk must lean
# forward (with trunk_pitch 0 and trunk_x_offset <= 0 it falls backwards within 1.3 s); this setting
# has walking neighbours on every axis of the grid. Walks 0.12 m/s for 10 s at (0.1, 0, 0).
default_params:
  trunk_height: 0.37
  foot_distance: 0.15
  trunk_pitch: 0.15
  trunk_x_offset: 0.02

search_space:           # robot-specific ranges [lo, hi], reference §3.1 (PPS "rfc" row)
  trunk_height: [0.30, 0.40]
  foot_distance: [0.15, 0.22]
  foot_rise: [0.05, 0.15]
  trunk_x_offset: [-0.05, 0.05]
  trunk_y_offset: [-0.05, 0.05]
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
    MX-106:
      {stall_torque: 10.0, no_load_speed: 5.76, voltage: 14.8,
       source: "RFCRobot2016Core.proto motor maxTorque / maxVelocity; Robotis MX-106 datasheet: 10.0 N m, 55 rpm (5.76 rad/s) at 14.8 V"}
    MX-64:
      {stall_torque: 7.3, no_load_speed: 8.17, voltage: 14.8,
       source: "RFCRobot2016Core.proto motor maxTorque / maxVelocity; Robotis MX-64 datasheet: 7.3 N m, 78 rpm (8.17 rad/s) at 14.8 V"}
    MX-28:
      {stall_torque: 3.1, no_load_speed: 7.02, voltage: 14.8,
       source: "RFCRobot2016Core.proto motor maxTorque / maxVelocity; Robotis MX-28 datasheet: 3.1 N m, 67 rpm (7.02 rad/s) at 14.8 V"}
  joints:
    MX-106: [LeftHipRoll, LeftHipPitch, LeftKnee, LeftFootPitch, RightHipRoll, RightHipPitch, RightKnee, RightFootPitch]
    MX-64: [LeftHipYaw, LeftFootRoll, RightHipYaw, RightFootRoll, LeftShoulderPitch, LeftShoulderRoll, RightShoulderPitch, RightShoulderRoll]
    MX-28: [LeftElbow, RightElbow, HeadYaw, HeadPitch]

# Control delay [ticks of 8 ms]. 0: qwalk sends each tick's targets at the start of the tick, and
# the paper's Webots simulation (which the Table 2 figures come from) had no bus latency; the
# robustness tests perturb it.
control_delay: 0
