# NUgus (NUbots): qwalk's own MJCF built from primitive shapes.
# Schema: docs/ARCHITECTURE.md ("robot.yaml per built-in robot"); derivation: models/nugus/README.md.
name: nugus
team: NUbots (The University of Newcastle, Australia)
height: 0.90            # [m]
licence: >-
  Apache-2.0 (figures read from the NUbots HLVS Webots PROTO, NUgus.proto / NUgusMain.proto,
  whose header states the Apache License 2.0; the LICENSE file beside it in the reference folder
  is MIT)
source: >-
  Figures (link masses, joint anchors, axes, limits, servo torques, speeds and damping, bounding
  boxes, sole and IMU frames) read from the NUbots HLVS Webots PROTO of the NUgus (NUgusMain.proto);
  the MJCF is authored by qwalk from primitive shapes (see models/nugus/README.md).
model: nugus.xml
trunk_body: trunk

legs:                   # hip to ankle
  left: [left_hip_yaw, left_hip_roll, left_hip_pitch, left_knee_pitch, left_ankle_pitch, left_ankle_roll]
  right: [right_hip_yaw, right_hip_roll, right_hip_pitch, right_knee_pitch, right_ankle_pitch, right_ankle_roll]

sole_sites: {left: l_sole, right: r_sole}
imu_site: imu
foot_size: [0.2138, 0.1255]     # length x width [m], the foot box (bounding box of the PROTO foot)
standing_trunk_height: 0.47     # trunk origin above the sole plane in the `stand` keyframe [m]

# Every non-leg actuated joint [rad]: at q = 0 the NUgus arms point forward; shoulder pitch pi/2
# lets them hang beside the body, elbows bent 0.3 rad forward, head level.
arm_pose:
  left_shoulder_pitch: 1.5708
  left_shoulder_roll: 0.0
  left_elbow_pitch: -0.3
  right_shoulder_pitch: 1.5708
  right_shoulder_roll: 0.0
  right_elbow_pitch: -0.3
  neck_yaw: 0.0
  head_pitch: 0.0

# Bent-knee seed = the leg angles of the `stand` keyframe (soles flat, 0.15 m apart, trunk 0.47 m
# above them, centre of mass above the sole centres). All pitch axes are +y on both sides, so both
# legs have the same signs: hip pitch < 0 (thigh forward), knee > 0, ankle pitch < 0.
ik_seed:
  left_hip_yaw: 0.0
  left_hip_roll: 0.0264
  left_hip_pitch: -0.3486
  left_knee_pitch: 0.798
  left_ankle_pitch: -0.4494
  left_ankle_roll: -0.0264
  right_hip_yaw: 0.0
  right_hip_roll: -0.0264
  right_hip_pitch: -0.3486
  right_knee_pitch: 0.798
  right_ankle_pitch: -0.4494
  right_ankle_roll: 0.0264

# WalkParams overrides of the built-in defaults, hand-tuned: the stand height and the narrowest
# foot distance of the search range. Walks 0.15 m/s for 10 s at the command (0.1, 0, 0).
default_params:
  trunk_height: 0.47
  foot_distance: 0.15

search_space:           # robot-specific ranges [lo, hi], reference §3.1 (PPS "nugus" row)
  trunk_height: [0.40, 0.50]
  foot_distance: [0.15, 0.25]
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
       source: "NUgus PROTO MX106 maxTorque / maxVelocity; Robotis MX-106 datasheet: 10.0 N m, 55 rpm (5.76 rad/s) at 14.8 V"}
    MX-64:
      {stall_torque: 7.3, no_load_speed: 8.17, voltage: 14.8,
       source: "NUgus PROTO MX64 maxTorque / maxVelocity; Robotis MX-64 datasheet: 7.3 N m, 78 rpm (8.17 rad/s) at 14.8 V"}
  joints:
    MX-106: [left_hip_yaw, left_hip_roll, left_hip_pitch, left_knee_pitch, left_ankle_pitch, left_ankle_roll, right_hip_yaw, right_hip_roll, right_hip_pitch, right_knee_pitch, right_ankle_pitch, right_ankle_roll]
    MX-64: [left_shoulder_pitch, left_shoulder_roll, left_elbow_pitch, right_shoulder_pitch, right_shoulder_roll, right_elbow_pitch, neck_yaw, head_pitch]

# Control delay [ticks of 8 ms]. 0: qwalk sends each tick's targets at the start of the tick, and
# the paper's Webots simulation (which the Table 2 figures come from) had no bus latency; the
# robustness tests perturb it.
control_delay: 0
