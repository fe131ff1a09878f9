<!--
  RFC2016 (01.RFC Berlin) - qwalk's own MuJoCo model, built from primitive shapes.

  LICENCE: the figures come from the 01.RFC Berlin RFC2016 HLVS PROTO / URDF, licensed
  CC BY-NC-SA 4.0 (attribution, NON-COMMERCIAL, share-alike). This model is a derived work of
  those figures and is therefore CC BY-NC-SA 4.0 as well, not MIT like the rest of qwalk.
  No file of theirs is copied here; see README.md.

  Figures: link masses, centres of mass, inertias (PROTO physics), joint anchors, axes, limits,
  servo torques and speeds (PROTO HingeJointWithBacklash / RotationalMotor), bounding boxes.

  Frames: every body frame is parallel to the trunk frame at q = 0 (x forward, y left, z up) with
  its origin on its joint axis; the trunk frame is the PROTO torso Solid frame (= URDF base).

  Servos (position actuators, kp [N m / rad]), as the PROTO assigns them:
    MX-106  hip roll, hip pitch, knee, foot pitch  kp 45
    MX-64   hip yaw, foot roll, shoulders           kp 25.5
    MX-28   elbows, head                            kp 12
  Stall torque and no-load speed of every servo come from the `servos` section of robot.yaml,
  the single source: qwalk.robots.servos sets forcerange = stall torque, joint damping = stall
  torque / no-load speed (the back-EMF that caps a saturated servo at its no-load speed) and
  actuator_user[0] = the no-load speed. kp, armature and frictionloss stay here.

  No floor, no <option>: qwalk.robots adds the terrain and the 2 ms timestep.
  Collision: feet contype=1 conaffinity=1; every other geom contype=2 conaffinity=0.
-->
<mujoco model="rfc2016">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <default class="rfc2016">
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
      <default class="mx28">
        <joint armature="0.006" frictionloss="0.05"/>
        <position kp="12"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <body name="trunk" pos="0 0 0.5" childclass="rfc2016">
      <freejoint name="root"/>
      <inertial pos="-0.0342531 0.000133938 0.0915154" mass="2.15094" fullinertia="0.00709436 0.0054625 0.00513213 1.56704e-05 0.000147108 1.2279e-07"/>
      <geom name="torso" class="body" type="box" pos="-0.030906 0 0.089331" size="0.05385 0.0901 0.09867"/>
      <site name="imu" size="0.01" pos="0 0 0"/>
      <camera name="track" mode="trackcom" pos="1.2 -1.2 0.1" xyaxes="0.707 0.707 0 -0.076 0.076 0.994"/>
      <body name="head_yaw" pos="-0.032156 0 0.18215">
        <inertial pos="0.011 -0.0003 0.02" mass="0.0457827" fullinertia="1.34153e-05 1.54235e-05 1.75285e-05 0 0 0"/>
        <joint name="HeadYaw" class="mx28" axis="0 0 1" range="-1.5000 1.5000"/>
        <geom name="head_yaw" class="body" type="box" pos="0.0133 -0.0033 0.01925" size="0.0253 0.02255 0.01925"/>
        <body name="head_pitch" pos="0 -0.000522 0.0207">
          <inertial pos="0.0327 0.0006 0.0533" mass="0.0589269" fullinertia="0.000101306 0.000138769 8.3444e-05 0 0 0"/>
          <joint name="HeadPitch" class="mx28" axis="0 1 0" range="-1.4000 1.4000"/>
          <geom name="head_pitch" class="body" type="box" pos="0.031024 0.00052381 0.032907" size="0.05548 0.03421 0.06314"/>
        </body>
      </body>
      <body name="l_hip_yaw" pos="-0.034656 0.0575 0.018069">
        <inertial pos="-0.018393 1.6903e-10 -0.030957" mass="0.0339411" fullinertia="8.08463e-06 3.28097e-05 3.18434e-05 0 0 0"/>
        <joint name="LeftHipYaw" class="mx64" axis="0 0 -1" range="-1.5708 1.5708"/>
        <geom name="l_hip_yaw" class="body" type="box" pos="-0.017708 0 -0.042911" size="0.05 0.01774 0.02"/>
        <body name="l_hip_roll" pos="-0.042797 0 -0.060211">
          <inertial pos="0.0238 0.0002 -0.0147" mass="0.183094" fullinertia="0.000111323 0.000217242 0.000199238 0 0 0"/>
          <joint name="LeftHipRoll" class="mx106" axis="1 0 0" range="-2.0944 1.0000"/>
          <geom name="l_hip_roll" class="body" type="box" pos="0.022589 0.00315 -0.01805" size="0.05 0.02765 0.03255"/>
          <body name="l_hip_pitch" pos="0.042489 0.00067 0">
            <inertial pos="-0.0005 -0.0007 -0.1374" mass="0.156006" fullinertia="0.00032126 0.00029709 5.93051e-05 -1.7809e-05 1.00689e-05 9.12007e-06"/>
            <joint name="LeftHipPitch" class="mx106" axis="0 1 0" range="-2.0944 2.0944"/>
            <geom name="l_hip_pitch" class="body" type="box" pos="-0.00074171 -0.00031164 -0.08673" size="0.0236 0.03062 0.1016"/>
            <body name="l_knee" pos="-0.001479 -5e-05 -0.172994">
              <inertial pos="0.0045 -0.0017 -0.0935" mass="0.0780783" fullinertia="0.00029093 0.000246545 6.96945e-05 1.5542e-05 -3.30076e-05 -6.38765e-06"/>
              <joint name="LeftKnee" class="mx106" axis="0 1 0" range="0.0100 2.5000"/>
              <geom name="l_knee" class="body" type="box" pos="0.0014115 -0.00072004 -0.085727" size="0.02783 0.032 0.1024"/>
              <body name="l_foot_pitch" pos="-0.001479 -0.000131 -0.172993">
                <inertial pos="-0.0211 -0.0004 0.0146" mass="0.166554" fullinertia="8.90889e-05 0.000176768 0.000157077 0 0 0"/>
                <joint name="LeftFootPitch" class="mx106" axis="0 -1 0" range="-2.0944 2.0944"/>
                <geom name="l_foot_pitch" class="body" type="box" pos="-0.02295 0.0024113 0.0168" size="0.04695 0.025 0.0313"/>
                <body name="l_foot" pos="0 0 0">
                  <inertial pos="-0.0083 0.0098 -0.0335" mass="0.5" fullinertia="0.000581845 0.0012899 0.00163511 0 0 0"/>
                  <joint name="LeftFootRoll" class="mx64" axis="-1 0 0" range="-2.0944 2.0944"/>
                  <geom name="l_foot" class="foot" type="box" pos="-0.016426 0.010411 -0.028971" size="0.08384 0.05274 0.01"/>
                  <site name="l_sole" size="0.01" pos="-0.016426 0.010411 -0.038971"/>
                  <site name="l_pressure_lf" class="pressure" pos="0.062416 0.058148 -0.038971"/>
                  <site name="l_pressure_lb" class="pressure" pos="-0.095268 0.058148 -0.038971"/>
                  <site name="l_pressure_rf" class="pressure" pos="0.062416 -0.037325 -0.038971"/>
                  <site name="l_pressure_rb" class="pressure" pos="-0.095268 -0.037325 -0.038971"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="l_shoulder_pitch" pos="-0.032156 0.082 0.159404">
        <inertial pos="-0.0003 0.0198 -0.0105" mass="0.0465001" fullinertia="1.1309e-05 1.30703e-05 8.47152e-06 -1.08347e-07 4.91414e-07 2.80324e-07"/>
        <joint name="LeftShoulderPitch" class="mx64" axis="0 1 0" range="-2.0944 2.0944"/>
        <geom name="l_shoulder_pitch" class="body" type="box" pos="-0.0033 0.02055 -0.0129" size="0.02255 0.0178 0.0253"/>
        <body name="l_shoulder_roll" pos="-0.000522 0.02055 0.0004">
          <inertial pos="0.0005 0.0003 -0.1206" mass="0.0564882" fullinertia="8.34701e-05 8.5988e-05 1.36292e-05 3.56587e-06 -3.56353e-06 6.32559e-07"/>
          <joint name="LeftShoulderRoll" class="mx64" axis="-1 0 0" range="-3.1420 0.0300"/>
          <geom name="l_shoulder_roll" class="body" type="box" pos="0.00052221 0.0033 -0.0745" size="0.0225 0.02255 0.0855"/>
          <body name="l_elbow" pos="0.000522 0.000522 -0.148">
            <inertial pos="1.0382e-06 0.021478 -0.09094" mass="0.0252155" fullinertia="6.20548e-05 7.14102e-05 9.39328e-06 5.87799e-09 -3.0675e-09 -8.8451e-10"/>
            <joint name="LeftElbow" class="mx28" axis="0 1 0" range="-2.0944 2.0944"/>
            <geom name="l_elbow" class="body" type="box" pos="0 0.021478 -0.076698" size="0.04 0.0015 0.0915"/>
          </body>
        </body>
      </body>
      <body name="r_hip_yaw" pos="-0.034656 -0.0575 0.018069">
        <inertial pos="-0.018393 1.6903e-10 -0.030957" mass="0.0339411" fullinertia="8.08463e-06 3.28097e-05 3.18434e-05 0 0 0"/>
        <joint name="RightHipYaw" class="mx64" axis="0 0 -1" range="-1.5708 1.5708"/>
        <geom name="r_hip_yaw" class="body" type="box" pos="-0.017708 0 -0.042911" size="0.05 0.01774 0.02"/>
        <body name="r_hip_roll" pos="-0.042797 0 -0.060211">
          <inertial pos="0.0238 0.0002 -0.0147" mass="0.183094" fullinertia="0.000111323 0.000217242 0.000199238 0 0 0"/>
          <joint name="RightHipRoll" class="mx106" axis="1 0 0" range="-2.0944 1.0000"/>
          <geom name="r_hip_roll" class="body" type="box" pos="0.022589 0.00315 -0.01805" size="0.05 0.02765 0.03255"/>
          <body name="r_hip_pitch" pos="0.042489 0.00067 0">
            <inertial pos="-0.0005 -0.0007 -0.1374" mass="0.156006" fullinertia="0.00032126 0.00029709 5.93051e-05 -1.7809e-05 1.00689e-05 9.12007e-06"/>
            <joint name="RightHipPitch" class="mx106" axis="0 1 0" range="-2.0944 2.0944"/>
            <geom name="r_hip_pitch" class="body" type="box" pos="-0.00074171 -0.00031164 -0.08673" size="0.0236 0.03062 0.1016"/>
            <body name="r_knee" pos="-0.001479 -5e-05 -0.172994">
              <inertial pos="0.0043 -0.0028 -0.0894" mass="0.0780783" fullinertia="0.000308037 0.000264017 6.8688e-05 1.45025e-05 -3.01754e-05 1.16844e-06"/>
              <joint name="RightKnee" class="mx106" axis="0 1 0" range="0.0100 2.5000"/>
              <geom name="r_knee" class="body" type="box" pos="0.0014115 -0.00072004 -0.085727" size="0.02783 0.032 0.1024"/>
              <body name="r_foot_pitch" pos="-0.001479 -0.000131 -0.172993">
                <inertial pos="-0.0211 -0.0004 0.0146" mass="0.166554" fullinertia="8.90889e-05 0.000176768 0.000157077 0 0 0"/>
                <joint name="RightFootPitch" class="mx106" axis="0 -1 0" range="-2.0944 2.0944"/>
                <geom name="r_foot_pitch" class="body" type="box" pos="-0.02295 0.0024113 0.0168" size="0.04695 0.025 0.0313"/>
                <body name="r_foot" pos="0 0 0">
                  <inertial pos="-0.0083 -0.011 -0.0335" mass="0.5" fullinertia="0.000509847 0.00108659 0.00150357 -0.000124064 1.25887e-05 -1.42279e-05"/>
                  <joint name="RightFootRoll" class="mx64" axis="-1 0 0" range="-2.0944 2.0944"/>
                  <geom name="r_foot" class="foot" type="box" pos="-0.016434 -0.011589 -0.028971" size="0.08383 0.05274 0.01"/>
                  <site name="r_sole" size="0.01" pos="-0.016434 -0.011589 -0.038971"/>
                  <site name="r_pressure_lf" class="pressure" pos="0.062401 0.036148 -0.038971"/>
                  <site name="r_pressure_lb" class="pressure" pos="-0.095268 0.036148 -0.038971"/>
                  <site name="r_pressure_rf" class="pressure" pos="0.062401 -0.059325 -0.038971"/>
                  <site name="r_pressure_rb" class="pressure" pos="-0.095268 -0.059325 -0.038971"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="r_shoulder_pitch" pos="-0.032156 -0.082 0.159404">
        <inertial pos="0.0003 -0.0198 -0.0105" mass="0.0465001" fullinertia="1.1309e-05 1.30703e-05 8.47152e-06 -5.18324e-07 1.59581e-07 -2.80324e-07"/>
        <joint name="RightShoulderPitch" class="mx64" axis="0 -1 0" range="-2.0944 2.0944"/>
        <geom name="r_shoulder_pitch" class="body" type="box" pos="0.0033 -0.02055 -0.0129" size="0.02255 0.0178 0.0253"/>
        <body name="r_shoulder_roll" pos="0.000522 -0.02055 0.0004">
          <inertial pos="-0.0005 -0.0003 -0.1206" mass="0.0564882" fullinertia="8.34701e-05 8.5988e-05 1.36292e-05 -3.54934e-06 3.54701e-06 -6.32559e-07"/>
          <joint name="RightShoulderRoll" class="mx64" axis="-1 0 0" range="-0.0300 3.1420"/>
          <geom name="r_shoulder_roll" class="body" type="box" pos="-0.00052221 -0.0033 -0.0745" size="0.0225 0.02255 0.0855"/>
          <body name="r_elbow" pos="-0.000522 -0.000522 -0.148">
            <inertial pos="-1.0382e-06 -0.021478 -0.09094" mass="0.0252155" fullinertia="6.20548e-05 7.14102e-05 9.39328e-06 -4.75347e-09 1.6939e-09 8.8451e-10"/>
            <joint name="RightElbow" class="mx28" axis="0 -1 0" range="-2.0944 2.0944"/>
            <geom name="r_elbow" class="body" type="box" pos="0 -0.021478 -0.076698" size="0.04 0.0015 0.0915"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="LeftHipYaw" joint="LeftHipYaw" class="mx64" ctrlrange="-1.5708 1.5708"/>
    <position name="LeftHipRoll" joint="LeftHipRoll" class="mx106" ctrlrange="-2.0944 1.0000"/>
    <position name="LeftHipPitch" joint="LeftHipPitch" class="mx106" ctrlrange="-2.0944 2.0944"/>
    <position name="LeftKnee" joint="LeftKnee" class="mx106" ctrlrange="0.0100 2.5000"/>
    <position name="LeftFootPitch" joint="LeftFootPitch" class="mx106" ctrlrange="-2.0944 2.0944"/>
    <position name="LeftFootRoll" joint="LeftFootRoll" class="mx64" ctrlrange="-2.0944 2.0944"/>
    <position name="RightHipYaw" joint="RightHipYaw" class="mx64" ctrlrange="-1.5708 1.5708"/>
    <position name="RightHipRoll" joint="RightHipRoll" class="mx106" ctrlrange="-2.0944 1.0000"/>
    <position name="RightHipPitch" joint="RightHipPitch" class="mx106" ctrlrange="-2.0944 2.0944"/>
    <position name="RightKnee" joint="RightKnee" class="mx106" ctrlrange="0.0100 2.5000"/>
    <position name="RightFootPitch" joint="RightFootPitch" class="mx106" ctrlrange="-2.0944 2.0944"/>
    <position name="RightFootRoll" joint="RightFootRoll" class="mx64" ctrlrange="-2.0944 2.0944"/>
    <position name="LeftShoulderPitch" joint="LeftShoulderPitch" class="mx64" ctrlrange="-2.0944 2.0944"/>
    <position name="LeftShoulderRoll" joint="LeftShoulderRoll" class="mx64" ctrlrange="-3.1420 0.0300"/>
    <position name="LeftElbow" joint="LeftElbow" class="mx28" ctrlrange="-2.0944 2.0944"/>
    <position name="RightShoulderPitch" joint="RightShoulderPitch" class="mx64" ctrlrange="-2.0944 2.0944"/>
    <position name="RightShoulderRoll" joint="RightShoulderRoll" class="mx64" ctrlrange="-0.0300 3.1420"/>
    <position name="RightElbow" joint="RightElbow" class="mx28" ctrlrange="-2.0944 2.0944"/>
    <position name="HeadYaw" joint="HeadYaw" class="mx28" ctrlrange="-1.5000 1.5000"/>
    <position name="HeadPitch" joint="HeadPitch" class="mx28" ctrlrange="-1.4000 1.4000"/>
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
    <!-- bent-knee stand: trunk origin 0.39 m above the soles, trunk level, soles flat and 0.15 m apart, centre of mass above the sole centres, arms down, elbows slightly bent, head level -->
    <key name="stand" qpos="0 0 0.39 1 0 0 0 0 0 0 0.02136 -0.55562 0.91824 0.36262 0.02136 0 0 -0.3 0 -0.02072 -0.55581 0.91855 0.36274 -0.02072 0 0 0.3" ctrl="0 0.02136 -0.55562 0.91824 0.36262 0.02136 0 -0.02072 -0.55581 0.91855 0.36274 -0.02072 0 0 -0.3 0 0 0.3 0 0"/>
  </keyframe>
</mujoco>
