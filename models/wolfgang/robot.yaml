# Wolfgang-OP (Hamburg Bit-Bots): qwalk's own MJCF built from primitive shapes.
# Schema: docs/CONTRACTS.md ("robot.yaml per built-in robot").
name: wolfgang
team: Hamburg Bit-Bots
height: 0.83            # [m]
licence: MIT            # licence of the source figures (c) Hamburg Bit-Bots
source: >-
  Figures (masses, centres of mass, inertias, joint anchors, axes, limits, servo torques and speeds)
  read from bit-bots/wolfgang_robot wolfgang_description (URDF) and the HLVS Wolfgang PROTO;
  the MJCF is authored by qwalk from primitive shapes (see models/wolfgang/README.md).
model: wolfgang.xml
trunk_body: trunk

legs:                   # hip to ankle
  left: [LHipYaw, LHipRoll, LHipPitch, LKnee, LAnklePitch, LAnkleRoll]
  right: [RHipYaw, RHipRoll, RHipPitch, RKnee, RAnklePitch, RAnkleRoll]

sole_sites: {left: l_sole, right: r_sole}
imu_site: imu
foot_size: [0.199, 0.106]       # length x width [m]
standing_trunk_height: 0.40     # trunk origin above the sole plane in the `stand` keyframe [m]

# Every non-leg actuated joint [rad]: arms down beside the body, elbows bent 0.37 rad, head level.
arm_pose:
  LShoulderPitch: 0.0
  LShoulderRoll: 0.0
  LElbow: -1.2
  RShoulderPitch: 0.0
  RShoulderRoll: 0.0
  RElbow: 1.2
  HeadPan: 0.0
  HeadTilt: 0.0

# Bent-knee seed = the leg angles of the `stand` keyframe (soles flat, 0.16 m apart, trunk 0.40 m
# above them). Same signs as the Bit-Bots reference seed (LHipPitch 0.7, LKnee 1.0, LAnklePitch -0.4,
# right leg negated): positive LKnee / negative RKnee bend both knees forward.
ik_seed:
  LHipYaw: 0.0
  LHipRoll: 0.037
  LHipPitch: 0.344
  LKnee: 1.15
  LAnklePitch: -0.544
  LAnkleRoll: 0.037
  RHipYaw: 0.0
  RHipRoll: -0.032
  RHipPitch: -0.343
  RKnee: -1.15
  RAnklePitch: 0.545
  RAnkleRoll: -0.032

default_params: {}      # WalkParams overrides: decided by the walk engineer

search_space:           # robot-specific ranges [lo, hi]
  trunk_height: [0.39, 0.43]
  foot_distance: [0.15, 0.25]
  foot_rise: [0.05, 0.15]
  trunk_x_offset: [-0.05, 0.05]
  trunk_y_offset: [-0.05, 0.05]
  trunk_z_movement: [0.0, 0.05]
