<!--
  Darwin-OP / ROBOTIS OP2 (Robotis) - qwalk's own MuJoCo model, built from primitive shapes.

  Figures (link masses, joint anchors, axes, limits, servo torque and speed) are read from the Robotis
  robotis_op2_description URDF (Apache-2.0, (c) ROBOTIS). Its inertia tensors are placeholders
  (ixx = iyy = 1 kg m^2, izz = 0, every centre of mass at the link origin), so the centres of mass and
  inertias here are those of uniform solids filling our primitive shapes, with the URDF link masses.
  No file of theirs is copied here; see README.md.

  Frames: every body frame is parallel to the trunk frame at q = 0 (x forward, y left, z up) with its
  origin on its joint axis. The trunk frame is the URDF base_link (hip-yaw level; the URDF torso is
  0.0907 m above it). Joint names are the URDF's. At q = 0 the forearms point forward.

  Servos (position actuators, kp = proportional gain [N m / rad]):
    MX-28 (URDF effort / velocity)  all 20 joints; kp 19 = 2.8 N m / 0.15 rad
  Stall torque and no-load speed of every servo come from the `servos` section of robot.yaml,
  the single source: qwalk.robots.servos sets forcerange = stall torque, joint damping = stall
  torque / no-load speed (the back-EMF that caps a saturated servo at its no-load speed) and
  actuator_user[0] = the no-load speed. kp, armature and frictionloss stay here.

  No floor, no <option>: qwalk.robots adds the terrain and the 2 ms timestep.
  Collision: feet contype=1 conaffinity=1; every other geom contype=2 conaffinity=0.
-->

<mujoco model="darwin_op2">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <default class="darwin_op2">
      <geom friction="0.5 0.005 0.0001"/>
      <site group="4" rgba="0.9 0.2 0.2 0.5"/>
      <default class="body">
        <geom contype="2" conaffinity="0" rgba="0.35 0.37 0.42 1"/>
      </default>
      <default class="foot">
        <geom contype="1" conaffinity="1" rgba="0.85 0.85 0.85 1"/>
      </default>
      <default class="pressure">
        <site type="box" size="0.008 0.008 0.008" rgba="0.2 0.8 0.2 0.5"/>
      </default>
      <default class="mx28">
        <joint armature="0.006" frictionloss="0.036"/>
        <position kp="19"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <body name="trunk" pos="0 0 0.22" childclass="darwin_op2">
      <freejoint name="root"/>
      <inertial pos="-0.01 0 0.05" mass="0.9751" fullinertia="0.0019827 0.00182831 0.00147078 0 0 0"/>
      <geom name="torso" class="body" type="box" pos="-0.01 0 0.05" size="0.045 0.05 0.06"/>
      <site name="imu" pos="0 0 0" size="0.006"/>
      <camera name="track" mode="trackcom" pos="0.705 -0.705 0.0813" xyaxes="0.707 0.707 0 -0.076 0.076 0.994"/>
      <body name="l_hip_1" pos="-0.005 0.037 0">
        <inertial pos="0 0 -0.012" mass="0.167" fullinertia="2.85013e-05 4.11933e-05 4.11933e-05 0 0 0"/>
        <joint name="LHipYaw" class="mx28" axis="0 0 -1" range="-1.5708 1.5708"/>
        <geom name="l_hip_1" class="body" type="box" pos="0 0 -0.012" size="0.022 0.016 0.016"/>
        <body name="l_hip_2" pos="0 0 -0.0315">
          <inertial pos="0 0 0" mass="0.119" fullinertia="2.5704e-05 3.57e-05 3.57e-05 0 0 0"/>
          <joint name="LHipRoll" class="mx28" axis="-1 0 0" range="-1.5708 1.5708"/>
          <geom name="l_hip_2" class="body" type="box" pos="0 0 0" size="0.024 0.018 0.018"/>
          <body name="l_hip_3" pos="0 0 0">
            <inertial pos="0 0 -0.054" mass="0.119" fullinertia="0.000122531 0.000122531 2.25873e-05 0 0 0"/>
            <joint name="LHipPitch" class="mx28" axis="0 -1 0" range="-2.0944 1.91986"/>
            <geom name="l_thigh" class="body" type="capsule" fromto="0 0 -0.015 0 0 -0.093" size="0.02"/>
            <body name="LKnee_link" pos="0 0 -0.093">
              <inertial pos="0 0 -0.039" mass="0.0703" fullinertia="6.7622e-05 6.7622e-05 1.08527e-05 0 0 0"/>
              <joint name="LKnee" class="mx28" axis="0 -1 0" range="-2.96706 0"/>
              <geom name="l_shin" class="body" type="capsule" fromto="0 0 0 0 0 -0.078" size="0.018"/>
              <body name="l_ankle" pos="0 0 -0.093">
                <inertial pos="0 0 0" mass="0.167" fullinertia="3.6072e-05 5.01e-05 5.01e-05 0 0 0"/>
                <joint name="LAnklePitch" class="mx28" axis="0 1 0" range="-1.22173 1.5708"/>
                <geom name="l_ankle" class="body" type="box" pos="0 0 0" size="0.024 0.018 0.018"/>
                <body name="l_foot" pos="0 0 0">
                  <inertial pos="-0.00015 0.01145 -0.028" mass="0.0794" fullinertia="3.75833e-05 7.85547e-05 0.000114815 0 0 0"/>
                  <joint name="LAnkleRoll" class="mx28" axis="1 0 0" range="-1.0472 1.0472"/>
                  <geom name="l_foot" class="foot" type="box" pos="-0.00015 0.01145 -0.028" size="0.05425 0.03735 0.005"/>
                  <site name="l_sole" pos="0 0 -0.033" size="0.006"/>
                  <site name="l_pressure_lf" class="pressure" pos="0.0541 0.0488 -0.033"/>
                  <site name="l_pressure_lb" class="pressure" pos="-0.0544 0.0488 -0.033"/>
                  <site name="l_pressure_rf" class="pressure" pos="0.0541 -0.0259 -0.033"/>
                  <site name="l_pressure_rb" class="pressure" pos="-0.0544 -0.0259 -0.033"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="r_hip_1" pos="-0.005 -0.037 0">
        <inertial pos="0 0 -0.012" mass="0.167" fullinertia="2.85013e-05 4.11933e-05 4.11933e-05 0 0 0"/>
        <joint name="RHipYaw" class="mx28" axis="0 0 -1" range="-1.5708 1.5708"/>
        <geom name="r_hip_1" class="body" type="box" pos="0 0 -0.012" size="0.022 0.016 0.016"/>
        <body name="r_hip_2" pos="0 0 -0.0315">
          <inertial pos="0 0 0" mass="0.119" fullinertia="2.5704e-05 3.57e-05 3.57e-05 0 0 0"/>
          <joint name="RHipRoll" class="mx28" axis="-1 0 0" range="-1.5708 1.5708"/>
          <geom name="r_hip_2" class="body" type="box" pos="0 0 0" size="0.024 0.018 0.018"/>
          <body name="r_hip_3" pos="0 0 0">
            <inertial pos="0 0 -0.054" mass="0.119" fullinertia="0.000122531 0.000122531 2.25873e-05 0 0 0"/>
            <joint name="RHipPitch" class="mx28" axis="0 1 0" range="-2.0944 1.91986"/>
            <geom name="r_thigh" class="body" type="capsule" fromto="0 0 -0.015 0 0 -0.093" size="0.02"/>
            <body name="RKnee_link" pos="0 0 -0.093">
              <inertial pos="0 0 -0.039" mass="0.0703" fullinertia="6.7622e-05 6.7622e-05 1.08527e-05 0 0 0"/>
              <joint name="RKnee" class="mx28" axis="0 1 0" range="0 2.96706"/>
              <geom name="r_shin" class="body" type="capsule" fromto="0 0 0 0 0 -0.078" size="0.018"/>
              <body name="r_ankle" pos="0 0 -0.093">
                <inertial pos="0 0 0" mass="0.167" fullinertia="3.6072e-05 5.01e-05 5.01e-05 0 0 0"/>
                <joint name="RAnklePitch" class="mx28" axis="0 -1 0" range="-1.5708 1.22173"/>
                <geom name="r_ankle" class="body" type="box" pos="0 0 0" size="0.024 0.018 0.018"/>
                <body name="r_foot" pos="0 0 0">
                  <inertial pos="-0.00015 -0.01145 -0.028" mass="0.0794" fullinertia="3.75833e-05 7.85547e-05 0.000114815 0 0 0"/>
                  <joint name="RAnkleRoll" class="mx28" axis="1 0 0" range="-1.0472 1.0472"/>
                  <geom name="r_foot" class="foot" type="box" pos="-0.00015 -0.01145 -0.028" size="0.05425 0.03735 0.005"/>
                  <site name="r_sole" pos="0 0 -0.033" size="0.006"/>
                  <site name="r_pressure_lf" class="pressure" pos="0.0541 0.0259 -0.033"/>
                  <site name="r_pressure_lb" class="pressure" pos="-0.0544 0.0259 -0.033"/>
                  <site name="r_pressure_rf" class="pressure" pos="0.0541 -0.0488 -0.033"/>
                  <site name="r_pressure_rb" class="pressure" pos="-0.0544 -0.0488 -0.033"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="l_shoulder_link" pos="0 0.0575 0.0907">
        <inertial pos="0 0.014 -0.006" mass="0.0259" fullinertia="4.48933e-06 4.0404e-06 2.93533e-06 0 0 0"/>
        <joint name="LShoulderPitch" class="mx28" axis="0 1 0" range="-3.14159 3.14159"/>
        <geom name="l_shoulder" class="body" type="box" pos="0 0.014 -0.006" size="0.012 0.014 0.018"/>
        <body name="l_upper_arm" pos="0 0.0245 -0.016">
          <inertial pos="0.01 0 -0.036" mass="0.168" fullinertia="8.31101e-05 8.68826e-05 2.6523e-05 0 1.50899e-05 0"/>
          <joint name="LShoulderRoll" class="mx28" axis="-1 0 0" range="-3.14159 0.785"/>
          <geom name="l_upper_arm" class="body" type="capsule" fromto="0.004 0 -0.012 0.016 0 -0.06" size="0.017"/>
          <body name="l_lower_arm" pos="0.016 0 -0.06">
            <inertial pos="0.07 0 -0.0075" mass="0.0592" fullinertia="7.09858e-06 9.42141e-05 9.27574e-05 0 1.12649e-05 0"/>
            <joint name="LElbow" class="mx28" axis="0 -1 0" range="-1.5708 1.5708"/>
            <geom name="l_lower_arm" class="body" type="capsule" fromto="0.012 0 0 0.128 0 -0.015" size="0.014"/>
          </body>
        </body>
      </body>
      <body name="r_shoulder_link" pos="0 -0.0575 0.0907">
        <inertial pos="0 -0.014 -0.006" mass="0.0259" fullinertia="4.48933e-06 4.0404e-06 2.93533e-06 0 0 0"/>
        <joint name="RShoulderPitch" class="mx28" axis="0 -1 0" range="-3.14159 3.14159"/>
        <geom name="r_shoulder" class="body" type="box" pos="0 -0.014 -0.006" size="0.012 0.014 0.018"/>
        <body name="r_upper_arm" pos="0 -0.0245 -0.016">
          <inertial pos="0.01 0 -0.036" mass="0.168" fullinertia="8.31101e-05 8.68826e-05 2.6523e-05 0 1.50899e-05 0"/>
          <joint name="RShoulderRoll" class="mx28" axis="-1 0 0" range="-0.785 3.14159"/>
          <geom name="r_upper_arm" class="body" type="capsule" fromto="0.004 0 -0.012 0.016 0 -0.06" size="0.017"/>
          <body name="r_lower_arm" pos="0.016 0 -0.06">
            <inertial pos="0.07 0 -0.0075" mass="0.0592" fullinertia="7.09858e-06 9.42141e-05 9.27574e-05 0 1.12649e-05 0"/>
            <joint name="RElbow" class="mx28" axis="0 1 0" range="-1.5708 1.5708"/>
            <geom name="r_lower_arm" class="body" type="capsule" fromto="0.012 0 0 0.128 0 -0.015" size="0.014"/>
          </body>
        </body>
      </body>
      <body name="HeadPan_link" pos="0 0 0.1112">
        <inertial pos="0 0 0.015" mass="0.0243" fullinertia="5.7429e-06 2.9889e-06 5.0868e-06 0 0 0"/>
        <joint name="HeadPan" class="mx28" axis="0 0 1" range="-2.61799 2.61799"/>
        <geom name="neck" class="body" type="box" pos="0 0 0.015" size="0.012 0.022 0.015"/>
        <body name="head" pos="0 0 0.03">
          <inertial pos="0.005 0 0.0568" mass="0.1581" fullinertia="0.000291168 0.000238468 0.000266135 0 0 0"/>
          <joint name="HeadTilt" class="mx28" axis="0 -1 0" range="-2.61799 2.61799"/>
          <geom name="head" class="body" type="box" pos="0.005 0 0.0568" size="0.045 0.055 0.05"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="LHipYaw" joint="LHipYaw" class="mx28" ctrlrange="-1.5708 1.5708"/>
    <position name="LHipRoll" joint="LHipRoll" class="mx28" ctrlrange="-1.5708 1.5708"/>
    <position name="LHipPitch" joint="LHipPitch" class="mx28" ctrlrange="-2.0944 1.91986"/>
    <position name="LKnee" joint="LKnee" class="mx28" ctrlrange="-2.96706 0"/>
    <position name="LAnklePitch" joint="LAnklePitch" class="mx28" ctrlrange="-1.22173 1.5708"/>
    <position name="LAnkleRoll" joint="LAnkleRoll" class="mx28" ctrlrange="-1.0472 1.0472"/>
    <position name="RHipYaw" joint="RHipYaw" class="mx28" ctrlrange="-1.5708 1.5708"/>
    <position name="RHipRoll" joint="RHipRoll" class="mx28" ctrlrange="-1.5708 1.5708"/>
    <position name="RHipPitch" joint="RHipPitch" class="mx28" ctrlrange="-2.0944 1.91986"/>
    <position name="RKnee" joint="RKnee" class="mx28" ctrlrange="0 2.96706"/>
    <position name="RAnklePitch" joint="RAnklePitch" class="mx28" ctrlrange="-1.5708 1.22173"/>
    <position name="RAnkleRoll" joint="RAnkleRoll" class="mx28" ctrlrange="-1.0472 1.0472"/>
    <position name="LShoulderPitch" joint="LShoulderPitch" class="mx28" ctrlrange="-3.14159 3.14159"/>
    <position name="LShoulderRoll" joint="LShoulderRoll" class="mx28" ctrlrange="-3.14159 0.785"/>
    <position name="LElbow" joint="LElbow" class="mx28" ctrlrange="-1.5708 1.5708"/>
    <position name="RShoulderPitch" joint="RShoulderPitch" class="mx28" ctrlrange="-3.14159 3.14159"/>
    <position name="RShoulderRoll" joint="RShoulderRoll" class="mx28" ctrlrange="-0.785 3.14159"/>
    <position name="RElbow" joint="RElbow" class="mx28" ctrlrange="-1.5708 1.5708"/>
    <position name="HeadPan" joint="HeadPan" class="mx28" ctrlrange="-2.61799 2.61799"/>
    <position name="HeadTilt" joint="HeadTilt" class="mx28" ctrlrange="-2.61799 2.61799"/>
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
    <!-- bent-knee stand: trunk origin 0.22 m above the soles, soles flat and 0.09 m apart, centre of mass above the foot-box centres, arms and head at arm_pose -->
    <key name="stand" qpos="0 0 0.22 1 0 0 0 0 -0.051402 0.63231 -1.1528 -0.52046 -0.051402 0 0.051402 -0.63231 1.1528 0.52046 0.051402 0 -0.2 -0.8 0 0.2 0.8 0 0" ctrl="0 -0.051402 0.63231 -1.1528 -0.52046 -0.051402 0 0.051402 -0.63231 1.1528 0.52046 0.051402 0 -0.2 -0.8 0 0.2 0.8 0 0"/>
  </keyframe>
</mujoco>
