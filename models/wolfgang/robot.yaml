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

# WalkParams overrides (qwalk.params.WalkParams; the rest keep their defaults). Hand-tuned only
# until the robot walks on the grass at 125 Hz; the optimizer does better. The 13 optimized engine
# parameters are the Opt-2022 Webots values of the Bit-Bots (the WalkParams defaults), written out
# so that this file does not depend on the code's defaults. Node-level corrections: x_bias cancels
# a forward creep of ~0.05 m/s when stepping in place; the speed multipliers make up for the
# slip on grass.
default_params:
  freq: 1.98138
  double_support_ratio: 0.03192
  foot_distance: 0.15779
  foot_rise: 0.06006
  trunk_height: 0.39593
  trunk_pitch: 0.13486
  trunk_pitch_p_coef_forward: 0.22241
  trunk_pitch_p_coef_turn: 0.16552
  trunk_phase: -0.00477
  trunk_swing: 0.26477
  trunk_x_offset: -0.01776
  trunk_y_offset: -0.00036
  trunk_z_movement: 0.01679
  x_bias: -0.0125               # [m per step]
  x_speed_multiplier: 1.1
  yaw_speed_multiplier: 1.15

search_space:           # robot-specific ranges [lo, hi]
  trunk_height: [0.39, 0.43]
  foot_distance: [0.15, 0.25]
  foot_rise: [0.05, 0.15]
  trunk_x_offset: [-0.05, 0.05]
  trunk_y_offset: [-0.05, 0.05]
  trunk_z_movement: [0.0, 0.05]
