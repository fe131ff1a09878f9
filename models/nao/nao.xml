<!--
  NAO V5 (Aldebaran) - qwalk's own MuJoCo model, built from primitive shapes.

  Figures (link masses, centres of mass, inertias, joint anchors, axes, limits, motor torques and
  speeds, sole and IMU frames) are read from the nao_description URDF (NAO V5.0, BSD). No file of
  theirs is copied here; see README.md.

  HipYawPitch: the real NAO has ONE motor for the hip yaw-pitch of both legs. Here LHipYawPitch
  and RHipYawPitch are two hinges (axes (0, 1, -1)/sqrt2 and (0, 1, 1)/sqrt2, so equal angles are
  mirror-symmetric) tied by the joint equality `hip_yaw_pitch_coupling` (RHipYawPitch =
  LHipYawPitch). Each hinge has a position actuator with HALF the motor's torque, kp and damping,
  so together they are the one motor; if they are commanded differently the joint settles at the
  mean of the two targets. The leg IK must produce equal angles (README.md, "IK").

  Frames: every body frame is parallel to the trunk frame at q = 0 (x forward, y left, z up) with
  its origin on its joint axis; the trunk frame is the URDF torso frame.

  Motors (position actuators, kp [N m / rad]), one class per URDF effort / velocity:
    hip_yaw_pitch  half of the one hip yaw-pitch motor   kp 2 x 12.5
    leg_3_348      hip roll, ankle roll                  kp 25
    leg_3_023      hip pitch, knee, ankle pitch          kp 25
    arm_*          shoulders, elbow yaw, head            kp 7.5 x effort (>= 10)
  Stall torque and no-load speed of every motor come from the `servos` section of robot.yaml,
  the single source: qwalk.robots.servos sets forcerange = stall torque, joint damping = stall
  torque / no-load speed (the back-EMF that caps a saturated motor at its no-load speed) and
  actuator_user[0] = the no-load speed. kp, armature and frictionloss stay here.

  No floor, no <option>: qwalk.robots adds the terrain and the 2 ms timestep.
  Collision: feet contype=1 conaffinity=1; every other geom contype=2 conaffinity=0.
-->
<mujoco model="nao">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <default class="nao">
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
      <default class="arm_1_547">
        <joint armature="0.004" frictionloss="0.02"/>
        <position kp="11.6"/>
      </default>
      <default class="arm_1_532">
        <joint armature="0.004" frictionloss="0.02"/>
        <position kp="11.5"/>
      </default>
      <default class="hip_yaw_pitch">
        <joint armature="0.005" frictionloss="0.025"/>
        <position kp="12.5"/>
      </default>
      <default class="leg_3_348">
        <joint armature="0.01" frictionloss="0.05"/>
        <position kp="25"/>
      </default>
      <default class="leg_3_023">
        <joint armature="0.01" frictionloss="0.05"/>
        <position kp="25"/>
      </default>
      <default class="arm_1_329">
        <joint armature="0.004" frictionloss="0.02"/>
        <position kp="10"/>
      </default>
      <default class="arm_1_784">
        <joint armature="0.004" frictionloss="0.02"/>
        <position kp="13.4"/>
      </default>
      <default class="arm_1_783">
        <joint armature="0.004" frictionloss="0.02"/>
        <position kp="13.4"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <body name="trunk" pos="0 0 0.35" childclass="nao">
      <freejoint name="root"/>
      <inertial pos="-0.00413 0 0.04342" mass="1.04956" fullinertia="0.00308361 0.0028835 0.0015924 1.43116e-05 -3.30211e-05 -2.70793e-05"/>
      <geom name="torso" class="body" type="box" pos="-0.005 0 0.035" size="0.05 0.07 0.07"/>
      <site name="imu" size="0.01" pos="-0.008 0.00606 0.027"/>
      <camera name="track" mode="trackcom" pos="1 -1 0.05" xyaxes="0.707 0.707 0 -0.076 0.076 0.994"/>
      <body name="neck" pos="0 0 0.1265">
        <inertial pos="-1e-05 0 -0.02742" mass="0.07842" fullinertia="1.60324e-05 1.70394e-05 5.53372e-06 1.57e-09 3.16276e-09 -5.295e-08"/>
        <joint name="HeadYaw" class="arm_1_547" axis="0 0 1" range="-2.0857 2.0857"/>
        <geom name="neck" class="body" type="capsule" fromto="0 0 -0.005 0 0 0.02" size="0.02"/>
        <body name="head" pos="0 0 0">
          <inertial pos="-0.00112 0 0.05258" mass="0.60533" fullinertia="0.000957766 0.000816836 0.000984976 8.78814e-06 5.33702e-06 -2.99579e-05"/>
          <joint name="HeadPitch" class="arm_1_532" axis="0 1 0" range="-0.6720 0.5149"/>
          <geom name="head" class="body" type="sphere" pos="-0.005 0 0.055" size="0.065"/>
        </body>
      </body>
      <body name="l_pelvis" pos="0 0.05 -0.085">
        <inertial pos="-0.00781 -0.01114 0.02661" mass="0.06981" fullinertia="2.3407e-05 4.76355e-05 4.97021e-05 1.07922e-06 -1.76003e-06 2.76058e-06"/>
        <joint name="LHipYawPitch" class="hip_yaw_pitch" axis="0 0.7071 -0.7071" range="-1.1453 0.7407"/>
        <geom name="l_pelvis" class="body" type="box" pos="-0.01 0 0.015" size="0.02 0.015 0.015"/>
        <body name="l_hip" pos="0 0 0">
          <inertial pos="-0.01549 0.00029 -0.00515" mass="0.14053" fullinertia="2.38445e-05 6.08246e-05 5.43691e-05 -6.53605e-07 7.12893e-06 -2.14072e-07"/>
          <joint name="LHipRoll" class="leg_3_348" axis="1 0 0" range="-0.3794 0.7905"/>
          <geom name="l_hip" class="body" type="box" pos="-0.01 0 -0.005" size="0.025 0.02 0.02"/>
          <body name="l_thigh" pos="0 0 0">
            <inertial pos="0.00138 0.00221 -0.05373" mass="0.38968" fullinertia="0.000509844 0.000465358 0.000301098 2.11296e-06 5.64129e-05 -7.91029e-06"/>
            <joint name="LHipPitch" class="leg_3_023" axis="0 1 0" range="-1.5359 0.4840"/>
            <geom name="l_thigh" class="body" type="capsule" fromto="0 0 -0.02 0 0 -0.085" size="0.035"/>
            <body name="l_tibia" pos="0 0 -0.1">
              <inertial pos="0.00453 0.00225 -0.04936" mass="0.30142" fullinertia="0.000446171 0.000388084 0.000185516 3.70584e-06 -3.09008e-05 6.01953e-06"/>
              <joint name="LKneePitch" class="leg_3_023" axis="0 1 0" range="-0.0923 2.1126"/>
              <geom name="l_tibia" class="body" type="capsule" fromto="0 0 -0.015 0 0 -0.085" size="0.03"/>
              <body name="l_anklepitch" pos="0 0 -0.1029">
                <inertial pos="0.00045 0.00029 0.00685" mass="0.13416" fullinertia="3.22034e-05 6.7943e-05 5.48269e-05 -8.83212e-09 4.27549e-06 2.84849e-07"/>
                <joint name="LAnklePitch" class="leg_3_023" axis="0 1 0" range="-1.1894 0.9226"/>
                <geom name="l_anklepitch" class="body" type="box" pos="0 0 0.01" size="0.025 0.02 0.02"/>
                <body name="l_foot" pos="0 0 0">
                  <inertial pos="0.02542 0.0033 -0.03239" mass="0.17184" fullinertia="8.72911e-05 0.000353024 0.000412846 8.71925e-06 -2.10563e-06 3.73459e-07"/>
                  <joint name="LAnkleRoll" class="leg_3_348" axis="1 0 0" range="-0.3978 0.7690"/>
                  <geom name="l_foot" class="foot" type="box" pos="0.02 0.0034 -0.03761" size="0.08 0.045 0.0075"/>
                  <site name="l_sole" size="0.01" pos="0.02 0.0034 -0.04511"/>
                  <site name="l_pressure_lf" class="pressure" pos="0.095 0.0434 -0.04511"/>
                  <site name="l_pressure_lb" class="pressure" pos="-0.055 0.0434 -0.04511"/>
                  <site name="l_pressure_rf" class="pressure" pos="0.095 -0.0366 -0.04511"/>
                  <site name="l_pressure_rb" class="pressure" pos="-0.055 -0.0366 -0.04511"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="r_pelvis" pos="0 -0.05 -0.085">
        <inertial pos="-0.00781 0.01114 0.02661" mass="0.06981" fullinertia="3.18766e-05 5.18361e-05 5.39657e-05 -1.07152e-06 -1.77295e-06 -7.00664e-06"/>
        <joint name="RHipYawPitch" class="hip_yaw_pitch" axis="0 0.7071 0.7071" range="-1.1453 0.7407"/>
        <geom name="r_pelvis" class="body" type="box" pos="-0.01 0 0.015" size="0.02 0.015 0.015"/>
        <body name="r_hip" pos="0 0 0">
          <inertial pos="-0.01549 -0.00029 -0.00515" mass="0.14053" fullinertia="2.38475e-05 6.0824e-05 5.43727e-05 6.12085e-07 7.10235e-06 2.12392e-07"/>
          <joint name="RHipRoll" class="leg_3_348" axis="1 0 0" range="-0.7905 0.3794"/>
          <geom name="r_hip" class="body" type="box" pos="-0.01 0 -0.005" size="0.025 0.02 0.02"/>
          <body name="r_thigh" pos="0 0 0">
            <inertial pos="0.00138 -0.00221 -0.05373" mass="0.38968" fullinertia="0.000510607 0.0004665 0.000301333 -2.02799e-06 5.69893e-05 7.09563e-06"/>
            <joint name="RHipPitch" class="leg_3_023" axis="0 1 0" range="-1.5359 0.4840"/>
            <geom name="r_thigh" class="body" type="capsule" fromto="0 0 -0.02 0 0 -0.085" size="0.035"/>
            <body name="r_tibia" pos="0 0 -0.1">
              <inertial pos="0.00453 -0.00225 -0.04936" mass="0.30142" fullinertia="0.000446921 0.000387711 0.000183741 -3.96872e-06 -3.94009e-05 -5.00034e-06"/>
              <joint name="RKneePitch" class="leg_3_023" axis="0 1 0" range="-0.0923 2.1126"/>
              <geom name="r_tibia" class="body" type="capsule" fromto="0 0 -0.015 0 0 -0.085" size="0.03"/>
              <body name="r_anklepitch" pos="0 0 -0.1029">
                <inertial pos="0.00045 -0.00029 0.00685" mass="0.13416" fullinertia="3.22017e-05 6.79885e-05 5.48747e-05 4.68321e-08 4.28821e-06 -2.71089e-07"/>
                <joint name="RAnklePitch" class="leg_3_023" axis="0 1 0" range="-1.1863 0.9320"/>
                <geom name="r_anklepitch" class="body" type="box" pos="0 0 0.01" size="0.025 0.02 0.02"/>
                <body name="r_foot" pos="0 0 0">
                  <inertial pos="0.02542 -0.0033 -0.03239" mass="0.17184" fullinertia="8.71513e-05 0.000352156 0.000412125 -8.53992e-06 -2.35184e-06 -4.81708e-07"/>
                  <joint name="RAnkleRoll" class="leg_3_348" axis="1 0 0" range="-0.7690 0.3978"/>
                  <geom name="r_foot" class="foot" type="box" pos="0.02 -0.0034 -0.03761" size="0.08 0.045 0.0075"/>
                  <site name="r_sole" size="0.01" pos="0.02 -0.0034 -0.04511"/>
                  <site name="r_pressure_lf" class="pressure" pos="0.095 0.0366 -0.04511"/>
                  <site name="r_pressure_lb" class="pressure" pos="-0.055 0.0366 -0.04511"/>
                  <site name="r_pressure_rf" class="pressure" pos="0.095 -0.0434 -0.04511"/>
                  <site name="r_pressure_rb" class="pressure" pos="-0.055 -0.0434 -0.04511"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="l_shoulder" pos="0 0.098 0.1">
        <inertial pos="-0.00165 -0.02663 0.00014" mass="0.09304" fullinertia="1.83025e-05 1.39005e-05 2.01862e-05 2.06011e-06 1.88776e-09 -3.66592e-07"/>
        <joint name="LShoulderPitch" class="arm_1_329" axis="0 1 0" range="-2.0857 2.0857"/>
        <geom name="l_shoulder" class="body" type="box" pos="0 -0.01 0" size="0.02 0.02 0.02"/>
        <body name="l_bicep" pos="0 0 0">
          <inertial pos="0.02455 0.00563 0.0033" mass="0.15777" fullinertia="8.7181e-05 0.000274712 0.000241812 -2.53381e-05 -1.4213e-05 4.71439e-07"/>
          <joint name="LShoulderRoll" class="arm_1_784" axis="0 0 1" range="-0.3142 1.3264"/>
          <geom name="l_bicep" class="body" type="capsule" fromto="0.02 0.01 0 0.09 0.015 0" size="0.027"/>
          <body name="l_elbow" pos="0.105 0.015 0">
            <inertial pos="-0.02744 0 -0.00014" mass="0.06483" fullinertia="5.59588e-06 2.66179e-05 2.76294e-05 4.21e-09 2.92241e-07 -1.84e-09"/>
            <joint name="LElbowYaw" class="arm_1_547" axis="1 0 0" range="-2.0857 2.0857"/>
            <geom name="l_elbow" class="body" type="capsule" fromto="0 0 0 0.06 0 0" size="0.022"/>
          </body>
        </body>
      </body>
      <body name="r_shoulder" pos="0 -0.098 0.1">
        <inertial pos="-0.00165 0.02663 0.00014" mass="0.09304" fullinertia="1.83025e-05 1.39005e-05 2.01862e-05 -2.06011e-06 1.88776e-09 3.66592e-07"/>
        <joint name="RShoulderPitch" class="arm_1_329" axis="0 1 0" range="-2.0857 2.0857"/>
        <geom name="r_shoulder" class="body" type="box" pos="0 0.01 0" size="0.02 0.02 0.02"/>
        <body name="r_bicep" pos="0 0 0">
          <inertial pos="0.02455 -0.00563 0.0033" mass="0.15777" fullinertia="0.000103401 0.00027077 0.000254529 5.48849e-05 -1.32643e-05 9.16707e-06"/>
          <joint name="RShoulderRoll" class="arm_1_783" axis="0 0 1" range="-1.3264 0.3142"/>
          <geom name="r_bicep" class="body" type="capsule" fromto="0.02 -0.01 0 0.09 -0.015 0" size="0.027"/>
          <body name="r_elbow" pos="0.105 -0.015 0">
            <inertial pos="-0.02744 0 -0.00014" mass="0.06483" fullinertia="5.59588e-06 2.66179e-05 2.76294e-05 4.21e-09 2.92241e-07 -1.84e-09"/>
            <joint name="RElbowYaw" class="arm_1_547" axis="1 0 0" range="-2.0857 2.0857"/>
            <geom name="r_elbow" class="body" type="capsule" fromto="0 0 0 0.06 0 0" size="0.022"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="LHipYawPitch" joint="LHipYawPitch" class="hip_yaw_pitch" ctrlrange="-1.1453 0.7407"/>
    <position name="LHipRoll" joint="LHipRoll" class="leg_3_348" ctrlrange="-0.3794 0.7905"/>
    <position name="LHipPitch" joint="LHipPitch" class="leg_3_023" ctrlrange="-1.5359 0.4840"/>
    <position name="LKneePitch" joint="LKneePitch" class="leg_3_023" ctrlrange="-0.0923 2.1126"/>
    <position name="LAnklePitch" joint="LAnklePitch" class="leg_3_023" ctrlrange="-1.1894 0.9226"/>
    <position name="LAnkleRoll" joint="LAnkleRoll" class="leg_3_348" ctrlrange="-0.3978 0.7690"/>
    <position name="RHipYawPitch" joint="RHipYawPitch" class="hip_yaw_pitch" ctrlrange="-1.1453 0.7407"/>
    <position name="RHipRoll" joint="RHipRoll" class="leg_3_348" ctrlrange="-0.7905 0.3794"/>
    <position name="RHipPitch" joint="RHipPitch" class="leg_3_023" ctrlrange="-1.5359 0.4840"/>
    <position name="RKneePitch" joint="RKneePitch" class="leg_3_023" ctrlrange="-0.0923 2.1126"/>
    <position name="RAnklePitch" joint="RAnklePitch" class="leg_3_023" ctrlrange="-1.1863 0.9320"/>
    <position name="RAnkleRoll" joint="RAnkleRoll" class="leg_3_348" ctrlrange="-0.7690 0.3978"/>
    <position name="LShoulderPitch" joint="LShoulderPitch" class="arm_1_329" ctrlrange="-2.0857 2.0857"/>
    <position name="LShoulderRoll" joint="LShoulderRoll" class="arm_1_784" ctrlrange="-0.3142 1.3264"/>
    <position name="LElbowYaw" joint="LElbowYaw" class="arm_1_547" ctrlrange="-2.0857 2.0857"/>
    <position name="RShoulderPitch" joint="RShoulderPitch" class="arm_1_329" ctrlrange="-2.0857 2.0857"/>
    <position name="RShoulderRoll" joint="RShoulderRoll" class="arm_1_783" ctrlrange="-1.3264 0.3142"/>
    <position name="RElbowYaw" joint="RElbowYaw" class="arm_1_547" ctrlrange="-2.0857 2.0857"/>
    <position name="HeadYaw" joint="HeadYaw" class="arm_1_547" ctrlrange="-2.0857 2.0857"/>
    <position name="HeadPitch" joint="HeadPitch" class="arm_1_532" ctrlrange="-0.6720 0.5149"/>
  </actuator>

  <equality>
    <!-- One HipYawPitch motor drives both legs: RHipYawPitch = LHipYawPitch at all times. -->
    <joint name="hip_yaw_pitch_coupling" joint1="RHipYawPitch" joint2="LHipYawPitch" polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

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
    <!-- bent-knee stand: trunk origin 0.3 m above the soles, trunk level, soles flat and 0.11 m apart, centre of mass above the sole centres, LHipYawPitch = RHipYawPitch, arms down beside the body, head level -->
    <key name="stand" qpos="0 0 0.3 1 0 0 0 0 0 0 0.00942 -0.49718 1.14567 -0.64849 -0.00942 0 -0.00942 -0.49718 1.14567 -0.64849 0.00942 1.45 0.15 -1.2 1.45 -0.15 1.2" ctrl="0 0.00942 -0.49718 1.14567 -0.64849 -0.00942 0 -0.00942 -0.49718 1.14567 -0.64849 0.00942 1.45 0.15 -1.2 1.45 -0.15 1.2 0 0"/>
  </keyframe>
</mujoco>
