<!--
  NUgus (NUbots) - qwalk's own MuJoCo model, built from primitive shapes.

  Figures (link masses, joint anchors, axes, limits, servo torques and speeds, bounding
  boxes, sole and IMU frames) are read from the NUbots HLVS Webots PROTO (NUgusMain.proto, MIT /
  Apache-2.0, (c) NUbots). No file of theirs is copied here; see README.md for how each figure was
  used and where the PROTO is inconsistent.

  Frames: every body frame is parallel to the trunk frame at q = 0 (x forward, y left, z up) with
  its origin on its joint axis; the trunk frame is the PROTO's Robot frame (at hip-yaw height).

  Servos (position actuators, kp [N m / rad]), as the PROTO assigns them:
    MX-106  all leg joints               kp 45
    MX-64   shoulders, elbows, neck/head  kp 25.5
  Stall torque and no-load speed of every servo come from the `servos` section of robot.yaml,
  the single source: qwalk.robots.servos sets forcerange = stall torque, joint damping = stall
  torque / no-load speed (the back-EMF that caps a saturated servo at its no-load speed) and
  actuator_user[0] = the no-load speed. kp, armature and frictionloss stay here.

  No floor, no <option>: qwalk.robots adds the terrain and the 2 ms timestep.
  Collision: feet contype=1 conaffinity=1; every other geom contype=2 conaffinity=0.
-->
<mujoco model="nugus">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <default class="nugus">
      <geom friction="0.5 0.005 0.0001"/>
      <site group="4" rgba="0.9 0.2 0.2 0.5"/>
      <default class="body">
        <geom contype="2" conaffinity="0" rgba="0.35 0.37 0.42 1"/>
      </default>
      <default class="foot">
        <geom contype="1" conaffinity="1" rgba="0.85 0.85 0.85 1"/>
      </default>
      <default class="pressure">
        <site type="box" size="0.012 0.012 0.01" rgba="0.2 0.8 0.2 0.5"/>
      </default>
      <default class="mx106">
        <joint armature="0.025" frictionloss="0.1"/>
        <position kp="45"/>
      </default>
      <default class="mx64">
        <joint armature="0.012" frictionloss="0.09"/>
        <position kp="25.5"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <body name="trunk" pos="0 0 0.5" childclass="nugus">
      <freejoint name="root"/>
      <inertial pos="0.005 0.00888 0.10215" mass="2.539" fullinertia="0.0165111 0.0159011 0.00981766 0 0 0"/>
      <geom name="torso" class="body" type="box" pos="-0.001241 2.1e-05 0.11554" size="0.07375 0.07849 0.1155"/>
      <site name="imu" size="0.01" pos="0 0 0.2"/>
      <camera name="track" mode="trackcom" pos="1.5 -1.5 0.1" xyaxes="0.707 0.707 0 -0.076 0.076 0.994"/>
      <body name="r_shoulder_pitch" pos="0.005 -0.115 0.18">
        <inertial pos="-0.00500005 -0.00649997 -0.00124997" mass="0.025434" fullinertia="2.464e-05 2.97927e-05 2.19775e-05 0 0 0"/>
        <joint name="right_shoulder_pitch" class="mx64" axis="0 1 0" range="-3.1416 3.1416"/>
        <geom name="r_shoulder_pitch" class="body" type="box" pos="-0.005 -0.0065 -0.00125" size="0.04 0.0315 0.04375"/>
        <body name="r_shoulder_roll" pos="-0.00500009 -0.015 1.96162e-08">
          <inertial pos="0.0950001 0.0124989 0.0150001" mass="0.297" fullinertia="0.000339696 0.00162608 0.00156483 0 0 0"/>
          <joint name="right_shoulder_roll" class="mx64" axis="0 0 1" range="-3.1416 3.1416"/>
          <geom name="r_shoulder_roll" class="body" type="box" pos="0.095 0.012499 0.015" size="0.12 0.0375 0.045"/>
          <body name="r_elbow_pitch" pos="0.19 0.00999887 0.0400001">
            <inertial pos="0.1 0.00499941 0.00200009" mass="0.26" fullinertia="0.000192837 0.00149284 0.00140834 0 0 0"/>
            <joint name="right_elbow_pitch" class="mx64" axis="0 1 0" range="-3.1416 3.1416"/>
            <geom name="r_elbow_pitch" class="body" type="box" pos="0.1 0.0049994 0.0020001" size="0.125 0.025 0.04"/>
          </body>
        </body>
      </body>
      <body name="l_shoulder_pitch" pos="0.005 0.115 0.18">
        <inertial pos="-0.00499992 0.015 -0.000899961" mass="0.025434" fullinertia="2.49514e-05 3.08862e-05 2.11954e-05 0 0 0"/>
        <joint name="left_shoulder_pitch" class="mx64" axis="0 1 0" range="-3.1416 3.1416"/>
        <geom name="l_shoulder_pitch" class="body" type="box" pos="-0.0049999 0.015 -0.00089996" size="0.04 0.03 0.0452"/>
        <body name="l_shoulder_roll" pos="-0.00499991 0.015 3.871e-08">
          <inertial pos="0.095 -0.0125006 0.015" mass="0.297" fullinertia="0.0003397 0.00162608 0.00156483 0 0 0"/>
          <joint name="left_shoulder_roll" class="mx64" axis="0 0 1" range="-3.1416 3.1416"/>
          <geom name="l_shoulder_roll" class="body" type="box" pos="0.095 -0.012501 0.015" size="0.12 0.0375 0.045"/>
          <body name="l_elbow_pitch" pos="0.19 -0.0100011 0.0399901">
            <inertial pos="0.1 -0.00500059 0.00200008" mass="0.26" fullinertia="0.000192837 0.00149284 0.00140834 0 0 0"/>
            <joint name="left_elbow_pitch" class="mx64" axis="0 1 0" range="-3.1416 3.1416"/>
            <geom name="l_elbow_pitch" class="body" type="box" pos="0.1 -0.0050006 0.0020001" size="0.125 0.025 0.04"/>
          </body>
        </body>
      </body>
      <body name="r_hip_yaw" pos="0 -0.055 0">
        <inertial pos="0 0.005 -0.035" mass="0.067" fullinertia="7.25839e-05 8.31919e-05 0.000101059 0 0 0"/>
        <joint name="right_hip_yaw" class="mx106" axis="0 0 1" range="-3.1416 3.1416"/>
        <geom name="r_hip_yaw" class="body" type="box" pos="0 0.005 -0.035" size="0.05 0.045 0.035"/>
        <body name="r_hip_roll" pos="0 0 -0.06">
          <inertial pos="-0.0025 1.5817e-08 -0.0025" mass="0.306" fullinertia="0.000138976 0.000291976 0.000215477 0 0 0"/>
          <joint name="right_hip_roll" class="mx106" axis="1 0 0" range="-3.1416 3.1416"/>
          <geom name="r_hip_roll" class="body" type="box" pos="-0.0025 1.5817e-08 -0.0025" size="0.0425 0.0175 0.0325"/>
          <body name="r_hip_pitch" pos="0.01 -6.32679e-08 0.01">
            <inertial pos="-0.00327534 1.26788e-07 -0.0826123" mass="0.387" fullinertia="0.00100665 0.0011957 0.000601852 0 0 0"/>
            <joint name="right_hip_pitch" class="mx106" axis="0 1 0" range="-3.1416 3.1416"/>
            <geom name="r_hip_pitch" class="body" type="box" pos="-0.0032753 1.2679e-07 -0.082612" size="0.05537 0.04 0.07876"/>
            <body name="r_knee_pitch" pos="0.00999583 -6.32416e-08 -0.19975">
              <inertial pos="-0.0104088 6.58543e-08 -0.0903798" mass="0.177" fullinertia="0.000899448 0.0010363 0.000243056 0 0 0"/>
              <joint name="right_knee_pitch" class="mx106" axis="0 1 0" range="-3.1416 3.1416"/>
              <geom name="r_knee_pitch" class="body" type="box" pos="-0.010409 6.5854e-08 -0.09038" size="0.05674 0.03 0.1198"/>
              <body name="r_ankle_pitch" pos="-0.01 6.32679e-08 -0.2">
                <inertial pos="-0.02 8.04735e-08 0.0175" mass="0.306" fullinertia="0.000148539 0.000270939 0.000204002 0 0 0"/>
                <joint name="right_ankle_pitch" class="mx106" axis="0 1 0" range="-3.1416 3.1416"/>
                <geom name="r_ankle_pitch" class="body" type="box" pos="-0.02 8.0474e-08 0.0175" size="0.04 0.02 0.0325"/>
                <body name="r_foot" pos="-0.04 1.73072e-07 8e-08">
                  <inertial pos="0.0611248 -0.0107504 -0.0238749" mass="0.205" fullinertia="0.000358249 0.000869705 0.0010496 0 0 0"/>
                  <joint name="right_ankle_roll" class="mx106" axis="1 0 0" range="-3.1416 3.1416"/>
                  <geom name="r_foot" class="foot" type="box" pos="0.061125 -0.01075 -0.023875" size="0.1069 0.06275 0.03613"/>
                  <site name="r_sole" size="0.01" pos="0.061125 -0.01075 -0.06"/>
                  <site name="r_pressure_lf" class="pressure" pos="0.163 0.047 -0.06"/>
                  <site name="r_pressure_lb" class="pressure" pos="-0.040751 0.047 -0.06"/>
                  <site name="r_pressure_rf" class="pressure" pos="0.163 -0.068501 -0.06"/>
                  <site name="r_pressure_rb" class="pressure" pos="-0.040751 -0.068501 -0.06"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="l_hip_yaw" pos="0 0.055 0">
        <inertial pos="0 -0.005 -0.035" mass="0.067" fullinertia="7.25839e-05 8.31919e-05 0.000101059 0 0 0"/>
        <joint name="left_hip_yaw" class="mx106" axis="0 0 1" range="-3.1416 3.1416"/>
        <geom name="l_hip_yaw" class="body" type="box" pos="0 -0.005 -0.035" size="0.05 0.045 0.035"/>
        <body name="l_hip_roll" pos="0 0 -0.06">
          <inertial pos="-0.0025 1.5817e-08 -0.0025" mass="0.306" fullinertia="0.000138976 0.000291976 0.000215477 0 0 0"/>
          <joint name="left_hip_roll" class="mx106" axis="1 0 0" range="-3.1416 3.1416"/>
          <geom name="l_hip_roll" class="body" type="box" pos="-0.0025 1.5817e-08 -0.0025" size="0.0425 0.0175 0.0325"/>
          <body name="l_hip_pitch" pos="0.01 -6.32679e-08 0.01">
            <inertial pos="-0.00327534 1.26788e-07 -0.0826123" mass="0.387" fullinertia="0.00100665 0.0011957 0.000601852 0 0 0"/>
            <joint name="left_hip_pitch" class="mx106" axis="0 1 0" range="-3.1416 3.1416"/>
            <geom name="l_hip_pitch" class="body" type="box" pos="-0.0032753 1.2679e-07 -0.082612" size="0.05537 0.04 0.07876"/>
            <body name="l_knee_pitch" pos="0.00999583 -6.32416e-08 -0.19975">
              <inertial pos="-0.0104088 6.58543e-08 -0.0903798" mass="0.177" fullinertia="0.000899448 0.0010363 0.000243056 0 0 0"/>
              <joint name="left_knee_pitch" class="mx106" axis="0 1 0" range="-3.1416 3.1416"/>
              <geom name="l_knee_pitch" class="body" type="box" pos="-0.010409 6.5854e-08 -0.09038" size="0.05674 0.03 0.1198"/>
              <body name="l_ankle_pitch" pos="-0.01 6.32679e-08 -0.2">
                <inertial pos="-0.02 8.04735e-08 0.0175" mass="0.306" fullinertia="0.000148539 0.000270939 0.000204002 0 0 0"/>
                <joint name="left_ankle_pitch" class="mx106" axis="0 1 0" range="-3.1416 3.1416"/>
                <geom name="l_ankle_pitch" class="body" type="box" pos="-0.02 8.0474e-08 0.0175" size="0.04 0.02 0.0325"/>
                <body name="l_foot" pos="-0.04 1.73072e-07 8e-08">
                  <inertial pos="0.061125 0.0107502 -0.0238749" mass="0.205" fullinertia="0.000358243 0.000869705 0.0010496 0 0 0"/>
                  <joint name="left_ankle_roll" class="mx106" axis="1 0 0" range="-3.1416 3.1416"/>
                  <geom name="l_foot" class="foot" type="box" pos="0.061125 0.01075 -0.023875" size="0.1069 0.06275 0.03613"/>
                  <site name="l_sole" size="0.01" pos="0.061125 0.01075 -0.06"/>
                  <site name="l_pressure_lf" class="pressure" pos="0.163 0.0685 -0.06"/>
                  <site name="l_pressure_lb" class="pressure" pos="-0.040751 0.0685 -0.06"/>
                  <site name="l_pressure_rf" class="pressure" pos="0.163 -0.047 -0.06"/>
                  <site name="l_pressure_rb" class="pressure" pos="-0.040751 -0.047 -0.06"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="neck_yaw" pos="0 0 0.26">
        <inertial pos="7.98194e-06 -0.002854 -0.017064" mass="0.135" fullinertia="7.29978e-05 6.2943e-05 4.7563e-05 0 0 0"/>
        <joint name="neck_yaw" class="mx64" axis="0 0 1" range="-3.1416 3.1416"/>
        <geom name="neck_yaw" class="body" type="box" pos="7.9819e-06 -0.002854 -0.017064" size="0.02041 0.0253 0.03134"/>
        <body name="head_pitch" pos="0 0 0">
          <inertial pos="0 0 0.069" mass="0.419" fullinertia="0.00216316 0.00216316 0.00216316 0 0 0"/>
          <joint name="head_pitch" class="mx64" axis="0 1 0" range="-3.1416 3.1416"/>
          <geom name="head_pitch" class="body" type="sphere" pos="0 0 0.069" size="0.088"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="left_hip_yaw" joint="left_hip_yaw" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="left_hip_roll" joint="left_hip_roll" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="left_hip_pitch" joint="left_hip_pitch" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="left_knee_pitch" joint="left_knee_pitch" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="left_ankle_pitch" joint="left_ankle_pitch" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="left_ankle_roll" joint="left_ankle_roll" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="right_hip_yaw" joint="right_hip_yaw" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="right_hip_roll" joint="right_hip_roll" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="right_hip_pitch" joint="right_hip_pitch" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="right_knee_pitch" joint="right_knee_pitch" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="right_ankle_pitch" joint="right_ankle_pitch" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="right_ankle_roll" joint="right_ankle_roll" class="mx106" ctrlrange="-3.1416 3.1416"/>
    <position name="left_shoulder_pitch" joint="left_shoulder_pitch" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="left_shoulder_roll" joint="left_shoulder_roll" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="left_elbow_pitch" joint="left_elbow_pitch" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="right_shoulder_pitch" joint="right_shoulder_pitch" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="right_shoulder_roll" joint="right_shoulder_roll" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="right_elbow_pitch" joint="right_elbow_pitch" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="neck_yaw" joint="neck_yaw" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="head_pitch" joint="head_pitch" class="mx64" ctrlrange="-3.1416 3.1416"/>
  </actuator>


  <sensor>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
    <touch name="l_pressure_lf" site="l_pressure_lf"/>
    <touch name="l_pressure_lb" site="l_pressure_lb"/>
    <touch name="l_pressure_rf" site="l_pressure_rf"/>
    <touch name="l_pressure_rb" site="l_pressure_rb"/>
    <touch name="r_pressure_lf" site="r_pressure_lf"/>
    <touch name="r_pressure_lb" site="r_pressure_lb"/>
    <touch name="r_pressure_rf" site="r_pressure_rf"/>
    <touch name="r_pressure_rb" site="r_pressure_rb"/>
  </sensor>

  <keyframe>
    <!-- bent-knee stand: trunk origin 0.47 m above the soles, trunk level, soles flat and 0.15 m apart, centre of mass above the sole centres, arms down with elbows bent, head level -->
    <key name="stand" qpos="0 0 0.47 1 0 0 0 1.5708 0 -0.3 1.5708 0 -0.3 0 -0.02642 -0.34857 0.79795 -0.44938 0.02642 0 0.02642 -0.34857 0.79795 -0.44938 -0.02642 0 0" ctrl="0 0.02642 -0.34857 0.79795 -0.44938 -0.02642 0 -0.02642 -0.34857 0.79795 -0.44938 0.02642 1.5708 0 -0.3 1.5708 0 -0.3 0 0"/>
  </keyframe>
</mujoco>
