<!--
  Bez (UTRA, 18 DoF) - qwalk's own MuJoCo model, built from primitive shapes.

  Figures (link masses, centres of mass, inertias) are read from the HLVS Bez PROTO; joint anchors,
  axes, limits, link boxes and servo torque / speed from the UTRA bez_description URDF
  (Apache-2.0, (c) UTRA). No file of theirs is copied here; see README.md.

  Frames: every body frame is parallel to the trunk frame at q = 0 (x forward, y left, z up) with its
  origin on its joint axis. The trunk frame is the URDF base_link (hip level; the URDF torso and the
  PROTO robot frame are 0.156 m above it). Joint names are the URDF's, brackets and spaces included.

  Servos (position actuators, kp = proportional gain [N m / rad]):
    MX-28 (14.8 V)  all 18 joints; kp 20 = 3.1 N m / 0.15 rad
  Stall torque and no-load speed of every servo come from the `servos` section of robot.yaml,
  the single source: qwalk.robots.servos sets forcerange = stall torque, joint damping = stall
  torque / no-load speed (the back-EMF that caps a saturated servo at its no-load speed) and
  actuator_user[0] = the no-load speed. kp, armature and frictionloss stay here.

  No floor, no <option>: qwalk.robots adds the terrain and the 2 ms timestep.
  Collision: feet contype=1 conaffinity=1; every other geom contype=2 conaffinity=0.
-->

<mujoco model="bez">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <default class="bez">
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
        <joint armature="0.006" frictionloss="0.04"/>
        <position kp="20"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <body name="trunk" pos="0 0 0.175" childclass="bez">
      <freejoint name="root"/>
      <inertial pos="0.00819639 -0.00173267 0.104091" mass="1.539" fullinertia="0.00435015 0.0052258 0.00356771 5.69195e-06 4.38825e-05 -1.59953e-05"/>
      <geom name="torso" class="body" type="box" pos="0.012 0 0.106" size="0.0525 0.0725 0.076"/>
      <site name="imu" pos="0 0 0.156" size="0.006"/>
      <camera name="track" mode="trackcom" pos="0.783 -0.783 0.0904" xyaxes="0.707 0.707 0 -0.076 0.076 0.994"/>
      <body name="left_hip_side" pos="0.0135 0.035 0">
        <inertial pos="0.000369 0 0.01689" mass="0.009364" fullinertia="2e-06 5e-06 4e-06 0 0 0"/>
        <joint name="left_leg_motor_0" class="mx28" axis="0 0 -1" range="-1.309 0.524"/>
        <geom name="left_hip_side" class="body" type="box" pos="0 0 0.01" size="0.02425 0.011 0.0195"/>
        <body name="left_hip_front" pos="0 0 0">
          <inertial pos="-0.02093 0 -0.011313" mass="0.153186" fullinertia="4.1e-05 0.000118 0.000106 0 -2e-06 0"/>
          <joint name="left_leg_motor_1 [hip]" class="mx28" axis="1 0 0" range="-0.785398 1.5708"/>
          <geom name="left_hip_front" class="body" type="box" pos="-0.023 0 -0.012" size="0.04 0.024425 0.0253"/>
          <body name="left_thigh" pos="0 0 0">
            <inertial pos="0.001942 0.000142 -0.046941" mass="0.021438" fullinertia="2.5e-05 1.6e-05 1e-05 2e-06 0 0"/>
            <joint name="left_leg_motor_2" class="mx28" axis="0 -1 0" range="-0.785398 2.35619"/>
            <geom name="left_thigh" class="body" type="box" pos="0 0 -0.045" size="0.011 0.024 0.0555"/>
            <body name="left_calve" pos="0 0 -0.089">
              <inertial pos="0 0 -0.003915" mass="0.086547" fullinertia="5.4e-05 4.6e-05 1.9e-05 0 0 -1e-06"/>
              <joint name="left_leg_motor_3" class="mx28" axis="0 -1 0" range="-2.793 0"/>
              <geom name="left_calve" class="body" type="box" pos="0 0 -0.0389" size="0.0159415 0.024 0.0528415"/>
              <body name="left_ankle" pos="0 0 -0.0866">
                <inertial pos="-2.1e-05 0 1.1e-05" mass="0.153186" fullinertia="4.1e-05 0.000118 0.000106 0 2e-06 0"/>
                <joint name="left_leg_motor_4" class="mx28" axis="0 -1 0" range="-0.785398 1.5708"/>
                <geom name="left_ankle" class="body" type="box" pos="-0.02 0 0.013" size="0.0453845 0.021 0.02"/>
                <body name="left_foot" pos="0 0 0">
                  <inertial pos="-0.00238451 0.00189971 -0.0145845" mass="0.103216" fullinertia="9.3657e-05 0.000156446 0.000207925 1.72304e-06 1.4393e-05 -2.40495e-06"/>
                  <joint name="left_leg_motor_5" class="mx28" axis="1 0 0" range="-0.785398 0.785398"/>
                  <geom name="l_foot" class="foot" type="box" pos="0.002 -0.001 -0.024" size="0.045 0.037 0.006"/>
                  <site name="l_sole" pos="0 0 -0.03" size="0.006"/>
                  <site name="l_pressure_lf" class="pressure" pos="0.047 0.036 -0.03"/>
                  <site name="l_pressure_lb" class="pressure" pos="-0.043 0.036 -0.03"/>
                  <site name="l_pressure_rf" class="pressure" pos="0.047 -0.038 -0.03"/>
                  <site name="l_pressure_rb" class="pressure" pos="-0.043 -0.038 -0.03"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_side" pos="0.0135 -0.035 0">
        <inertial pos="0.000369 0 0.01689" mass="0.009364" fullinertia="2e-06 5e-06 4e-06 0 0 0"/>
        <joint name="right_leg_motor_0" class="mx28" axis="0 0 1" range="-1.309 0.524"/>
        <geom name="right_hip_side" class="body" type="box" pos="0 0 0.01" size="0.02425 0.011 0.0195"/>
        <body name="right_hip_front" pos="0 0 0">
          <inertial pos="-0.02093 0 -0.011313" mass="0.153186" fullinertia="4.1e-05 0.000118 0.000106 0 -2e-06 0"/>
          <joint name="right_leg_motor_1 [hip]" class="mx28" axis="-1 0 0" range="-0.785398 1.5708"/>
          <geom name="right_hip_front" class="body" type="box" pos="-0.023 0 -0.012" size="0.04 0.024425 0.0253"/>
          <body name="right_thigh" pos="0 0 0">
            <inertial pos="0.001942 -0.000142 -0.046941" mass="0.021438" fullinertia="2.5e-05 1.6e-05 1e-05 -2e-06 0 0"/>
            <joint name="right_leg_motor_2" class="mx28" axis="0 -1 0" range="-0.785398 2.35619"/>
            <geom name="right_thigh" class="body" type="box" pos="0 0 -0.045" size="0.011 0.024 0.0555"/>
            <body name="right_calve" pos="0 0 -0.089">
              <inertial pos="0 0 -0.003915" mass="0.086547" fullinertia="5.4e-05 4.6e-05 1.9e-05 0 0 -1e-06"/>
              <joint name="right_leg_motor_3" class="mx28" axis="0 -1 0" range="-2.793 0"/>
              <geom name="right_calve" class="body" type="box" pos="0 0 -0.0389" size="0.0159415 0.024 0.0528415"/>
              <body name="right_ankle" pos="0 0 -0.0866">
                <inertial pos="-2.1e-05 0 1.1e-05" mass="0.153186" fullinertia="4.1e-05 0.000118 0.000106 0 2e-06 0"/>
                <joint name="right_leg_motor_4" class="mx28" axis="0 -1 0" range="-0.785398 1.5708"/>
                <geom name="right_ankle" class="body" type="box" pos="-0.02 0 0.013" size="0.0453845 0.021 0.02"/>
                <body name="right_foot" pos="0 0 0">
                  <inertial pos="-0.00238451 -0.00189971 -0.0145845" mass="0.103216" fullinertia="9.3657e-05 0.000156446 0.000207925 -1.72304e-06 1.4393e-05 2.40495e-06"/>
                  <joint name="right_leg_motor_5" class="mx28" axis="-1 0 0" range="-0.785398 0.785398"/>
                  <geom name="r_foot" class="foot" type="box" pos="0.002 0.001 -0.024" size="0.045 0.037 0.006"/>
                  <site name="r_sole" pos="0 0 -0.03" size="0.006"/>
                  <site name="r_pressure_lf" class="pressure" pos="0.047 0.038 -0.03"/>
                  <site name="r_pressure_lb" class="pressure" pos="-0.043 0.038 -0.03"/>
                  <site name="r_pressure_rf" class="pressure" pos="0.047 -0.036 -0.03"/>
                  <site name="r_pressure_rb" class="pressure" pos="-0.043 -0.036 -0.03"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="left_bicep" pos="-0.0157 0.0725 0.156">
        <inertial pos="0 0.02579 -0.04955" mass="0.000213" fullinertia="0.0002824 0.0002744 2.433e-05 0 0 1.165e-05"/>
        <joint name="left_arm_motor_0 [shoulder]" class="mx28" axis="0 -1 0" range="-1.5708 3.92699"/>
        <geom name="left_bicep" class="body" type="box" pos="0 0.025 -0.05" size="0.02 0.02388 0.0615"/>
        <body name="left_forearm" pos="0 0 -0.1">
          <inertial pos="-2.18341e-05 0.0245011 -0.0548401" mass="0.0458" fullinertia="0.000114108 0.000108118 1.201e-05 4.98908e-10 8.9484e-07 5.25799e-09"/>
          <joint name="left_arm_motor_1" class="mx28" axis="0 -1 0" range="0 3.14159"/>
          <geom name="left_forearm" class="body" type="box" pos="-0.0055 0.025 -0.09" size="0.0175 0.0245 0.072"/>
        </body>
      </body>
      <body name="right_bicep" pos="-0.0157 -0.0725 0.156">
        <inertial pos="0 -0.02579 -0.04955" mass="0.000213" fullinertia="0.0002824 0.0002744 2.433e-05 0 0 -1.165e-05"/>
        <joint name="right_arm_motor_0 [shoulder]" class="mx28" axis="0 -1 0" range="-1.5708 3.92699"/>
        <geom name="right_bicep" class="body" type="box" pos="0 -0.025 -0.05" size="0.02 0.02388 0.0615"/>
        <body name="right_forearm" pos="0 0 -0.1">
          <inertial pos="-2.18341e-05 0.0243919 -0.0548401" mass="0.0458" fullinertia="0.000114353 0.000108118 1.22545e-05 -4.93919e-08 -1.10516e-06 -5.20541e-07"/>
          <joint name="right_arm_motor_1" class="mx28" axis="0 -1 0" range="0 3.14159"/>
          <geom name="right_forearm" class="body" type="box" pos="-0.0055 -0.025 -0.09" size="0.0175 0.0245 0.072"/>
        </body>
      </body>
      <body name="neck" pos="0.024 0 0.21475">
        <inertial pos="0 -0.000648 0.009245" mass="0.011294" fullinertia="5.489e-06 1.433e-06 4.955e-06 0 0 0"/>
        <joint name="head_motor_0" class="mx28" axis="0 0 1" range="-1.5708 1.5708"/>
        <geom name="neck" class="body" type="box" pos="0 0 0.017" size="0.011 0.02615 0.0165"/>
        <body name="head" pos="0 0 0.024">
          <inertial pos="0.0234185 0.00179767 0.0263437" mass="0.292" fullinertia="0.000210593 0.000211026 0.000161036 1.02969e-06 -5.54645e-05 2.6098e-06"/>
          <joint name="head_motor_1" class="mx28" axis="0 1 0" range="-2.35619 2.35619"/>
          <geom name="head" class="body" type="box" pos="-0.01 0 0.025" size="0.0356 0.047 0.03895"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="left_leg_motor_0" joint="left_leg_motor_0" class="mx28" ctrlrange="-1.309 0.524"/>
    <position name="left_leg_motor_1 [hip]" joint="left_leg_motor_1 [hip]" class="mx28" ctrlrange="-0.785398 1.5708"/>
    <position name="left_leg_motor_2" joint="left_leg_motor_2" class="mx28" ctrlrange="-0.785398 2.35619"/>
    <position name="left_leg_motor_3" joint="left_leg_motor_3" class="mx28" ctrlrange="-2.793 0"/>
    <position name="left_leg_motor_4" joint="left_leg_motor_4" class="mx28" ctrlrange="-0.785398 1.5708"/>
    <position name="left_leg_motor_5" joint="left_leg_motor_5" class="mx28" ctrlrange="-0.785398 0.785398"/>
    <position name="right_leg_motor_0" joint="right_leg_motor_0" class="mx28" ctrlrange="-1.309 0.524"/>
    <position name="right_leg_motor_1 [hip]" joint="right_leg_motor_1 [hip]" class="mx28" ctrlrange="-0.785398 1.5708"/>
    <position name="right_leg_motor_2" joint="right_leg_motor_2" class="mx28" ctrlrange="-0.785398 2.35619"/>
    <position name="right_leg_motor_3" joint="right_leg_motor_3" class="mx28" ctrlrange="-2.793 0"/>
    <position name="right_leg_motor_4" joint="right_leg_motor_4" class="mx28" ctrlrange="-0.785398 1.5708"/>
    <position name="right_leg_motor_5" joint="right_leg_motor_5" class="mx28" ctrlrange="-0.785398 0.785398"/>
    <position name="left_arm_motor_0 [shoulder]" joint="left_arm_motor_0 [shoulder]" class="mx28" ctrlrange="-1.5708 3.92699"/>
    <position name="left_arm_motor_1" joint="left_arm_motor_1" class="mx28" ctrlrange="0 3.14159"/>
    <position name="right_arm_motor_0 [shoulder]" joint="right_arm_motor_0 [shoulder]" class="mx28" ctrlrange="-1.5708 3.92699"/>
    <position name="right_arm_motor_1" joint="right_arm_motor_1" class="mx28" ctrlrange="0 3.14159"/>
    <position name="head_motor_0" joint="head_motor_0" class="mx28" ctrlrange="-1.5708 1.5708"/>
    <position name="head_motor_1" joint="head_motor_1" class="mx28" ctrlrange="-2.35619 2.35619"/>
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
    <!-- bent-knee stand: trunk origin 0.175 m above the soles, soles flat and 0.1 m apart, centre of mass above the foot-box centres, arms and head at arm_pose -->
    <key name="stand" qpos="0 0 0.175 1 0 0 0 0 0.10308 0.57639 -1.1829 0.60654 -0.10308 0 0.10308 0.57639 -1.1829 0.60654 -0.10308 0 0.5 0 0.5 0 0" ctrl="0 0.10308 0.57639 -1.1829 0.60654 -0.10308 0 0.10308 0.57639 -1.1829 0.60654 -0.10308 0 0.5 0 0.5 0 0"/>
  </keyframe>
</mujoco>
