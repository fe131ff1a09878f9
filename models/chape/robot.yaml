# Chape (ITAndroids): qwalk's own MJCF built from primitive shapes.
# Schema: docs/ARCHITECTURE.md ("robot.yaml per built-in robot").
name: chape
team: ITAndroids (Instituto Tecnologico de Aeronautica)
height: 0.53            # [m]
licence: Apache-2.0  # licence of the source figures (c) ITAndroids, chape_description + HLVS Chape PROTO
source: >-
  Figures (masses, centres of mass, inertias from the HLVS Chape PROTO; joint anchors, axes, limits,
  link boxes, servo torque and speed from the ITAndroids chape_description URDF) read by qwalk; the
  MJCF is authored by qwalk from primitive shapes (see models/chape/README.md).
model: chape.xml
trunk_body: trunk

legs:                   # hip to ankle
  left: [leftHipYaw, "leftHipRoll[hip]", leftHipPitch, leftKneePitch, leftAnklePitch, leftAnkleRoll]
  right: [rightHipYaw, "rightHipRoll[hip]", rightHipPitch, rightKneePitch, rightAnklePitch, rightAnkleRoll]

sole_sites: {left: l_sole, right: r_sole}
imu_site: imu
foot_size: [0.14, 0.08]       # length x width [m]
standing_trunk_height: 0.245     # trunk origin above the sole plane in the `stand` keyframe [m]

# Every non-leg actuated joint [rad]: arms down beside the body (q = 0 is a T-pose), 0.17 rad out, head level.
arm_pose:
  "leftShoulderPitch[shoulder]": 0.0
  leftShoulderYaw: -1.4
  leftElbowYaw: 0.0
  "rightShoulderPitch[shoulder]": 0.0
  rightShoulderYaw: 1.4
  rightElbowYaw: 0.0
  neckYaw: 0.0
  neckPitch: 0.0

# Bent-knee seed = the leg angles of the `stand` keyframe (soles flat, 0.09 m apart, trunk 0.245 m
# above them, centre of mass above the foot-box centres).
ik_seed:
  leftHipYaw: 0.0
  "leftHipRoll[hip]": 0.0473
  leftHipPitch: -0.3823
  leftKneePitch: 1.061
  leftAnklePitch: -0.6787
  leftAnkleRoll: -0.0473
  rightHipYaw: -0.0
  "rightHipRoll[hip]": -0.0473
  rightHipPitch: -0.3823
  rightKneePitch: 1.061
  rightAnklePitch: -0.6787
  rightAnkleRoll: 0.0473

default_params:         # WalkParams overrides, hand-tuned to walk forward on the grass
  freq: 1.98138
  double_support_ratio: 0.03192
  trunk_pitch: 0.13486
  trunk_pitch_p_coef_forward: 0.22241
  trunk_pitch_p_coef_turn: 0.16552
  trunk_phase: -0.00477
  trunk_swing: 0.26477
  trunk_z_movement: 0.0
  trunk_height: 0.245
  foot_distance: 0.09
  foot_rise: 0.05
  trunk_x_offset: 0.025
  trunk_y_offset: 0.012
  x_speed_multiplier: 1.15

search_space:           # robot-specific ranges [lo, hi] (reference §3.1, PPS walk_engine_optimization.py)
  trunk_height: [0.22, 0.27]
  foot_distance: [0.08, 0.12]
  foot_rise: [0.01, 0.15]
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
  supply_voltage: 12.0     # [V], the voltage of the PROTO figures (an MX-28 at 12 V)
  types:
    MX-28:
      {stall_torque: 2.5, no_load_speed: 5.76, voltage: 12.0,
       source: "Chape.proto MX24-torque / MX24-vel and the URDF effort / velocity; Robotis MX-28 datasheet: 2.5 N m, 55 rpm (5.76 rad/s) at 12 V"}
  joints:
    MX-28: [leftHipYaw, "leftHipRoll[hip]", leftHipPitch, leftKneePitch, leftAnklePitch, leftAnkleRoll, rightHipYaw, "rightHipRoll[hip]", rightHipPitch, rightKneePitch, rightAnklePitch, rightAnkleRoll, "leftShoulderPitch[shoulder]", leftShoulderYaw, leftElbowYaw, "rightShoulderPitch[shoulder]", rightShoulderYaw, rightElbowYaw, neckYaw, neckPitch]

# Control delay [ticks of 8 ms]. 0: qwalk sends each tick's targets at the start of the tick, and
# the paper's Webots simulation (which the Table 2 figures come from) had no bus latency; the
# robustness tests perturb it.
control_delay: 0
