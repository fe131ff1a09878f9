<!--
  Chape (ITAndroids) - qwalk's own MuJoCo model, built from primitive shapes.

  Figures (link masses, centres of mass, inertias) are read from the HLVS Chape PROTO; joint anchors,
  axes, limits, link boxes and servo torque / speed from the ITAndroids chape_description URDF
  (Apache-2.0, (c) ITAndroids). No file of theirs is copied here; see README.md.

  Frames: every body frame is parallel to the trunk frame at q = 0 (x forward, y left, z up) with its
  origin on its joint axis. The trunk frame is the URDF base_link (hip-yaw level; the URDF torso and
  the PROTO robot frame are 0.12335 m above it). Joint names are the URDF's. At q = 0 the arms are
  stretched sideways (T-pose).

  Servos (position actuators, kp = proportional gain [N m / rad]):
    MX-28 class at 12 V (PROTO fields "MX24-torque/-vel")  all 20 joints; kp 17 = 2.5 N m / 0.15 rad
  Stall torque and no-load speed of every servo come from the `servos` section of robot.yaml,
  the single source: qwalk.robots.servos sets forcerange = stall torque, joint damping = stall
  torque / no-load speed (the back-EMF that caps a saturated servo at its no-load speed) and
  actuator_user[0] = the no-load speed. kp, armature and frictionloss stay here.

  No floor, no <option>: qwalk.robots adds the terrain and the 2 ms timestep.
  Collision: feet contype=1 conaffinity=1; every other geom contype=2 conaffinity=0.
-->

<mujoco model="chape">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <default class="chape">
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
      <default class="mx28_12v">
        <joint armature="0.006" frictionloss="0.033"/>
        <position kp="17"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <body name="trunk" pos="0 0 0.245" childclass="chape">
      <freejoint name="root"/>
      <inertial pos="-0.0529 -0.01689 0.12448" mass="1.2687" fullinertia="0.00533164 0.00310818 0.00637878 0.00203182 0.000164179 -0.000254602"/>
      <geom name="torso_top" class="body" type="box" pos="-0.0295 0 0.1215" size="0.0415 0.05475 0.01965"/>
      <geom name="torso_mid" class="body" type="box" pos="-0.0235 0 0.0875" size="0.051 0.0511 0.01435"/>
      <geom name="torso_bottom" class="body" type="box" pos="-0.0208 0 0.05427" size="0.0483 0.0496 0.018875"/>
      <site name="imu" pos="0 0 0.12335" size="0.006"/>
      <camera name="track" mode="trackcom" pos="0.83 -0.83 0.0958" xyaxes="0.707 0.707 0 -0.076 0.076 0.994"/>
      <body name="leftPelvisY" pos="-0.0037 0.0375 0">
        <inertial pos="0.00323 0 -0.012063" mass="0.027069" fullinertia="6.18255e-06 1.50191e-05 1.13288e-05 0 -7.335e-07 0"/>
        <joint name="leftHipYaw" class="mx28_12v" axis="0 0 1" range="-1 1"/>
        <geom name="leftPelvisY" class="body" type="box" pos="0.00275 0 -0.016" size="0.02525 0.0135 0.017"/>
        <body name="leftPelvis" pos="0 0 -0.0305">
          <inertial pos="-0.018242 8e-05 -0.013873" mass="0.167108" fullinertia="4.18777e-05 0.000122597 0.000110666 8.11439e-07 -7.16355e-06 7.11275e-07"/>
          <joint name="leftHipRoll[hip]" class="mx28_12v" axis="1 0 0" range="-1.5 1.5"/>
          <geom name="leftPelvis" class="body" type="box" pos="-0.02147 0 -0.0133" size="0.039275 0.0178 0.0253"/>
          <body name="leftThigh" pos="0 0 0">
            <inertial pos="0.000692 -0.000323 -0.062965" mass="0.119043" fullinertia="0.000114935 9.79503e-05 3.28483e-05 -2.1223e-07 -1.9474e-06 1.21194e-06"/>
            <joint name="leftHipPitch" class="mx28_12v" axis="0 1 0" range="-1.5 1.5"/>
            <geom name="leftThigh_top" class="body" type="box" pos="0 0 -0.02435" size="0.0125 0.0225 0.02685"/>
            <geom name="leftThigh_bottom" class="body" type="box" pos="7e-05 0 -0.0781" size="0.0178 0.01775 0.0269"/>
            <body name="leftTibia" pos="0 0 -0.093">
              <inertial pos="0.006548 -0.000592 -0.039045" mass="0.07031" fullinertia="0.000113515 9.33696e-05 4.62955e-05 -2.39921e-07 -1.28585e-05 -9.35674e-07"/>
              <joint name="leftKneePitch" class="mx28_12v" axis="0 1 0" range="0 2"/>
              <geom name="leftTibia" class="body" type="box" pos="0.00181 0 -0.04275" size="0.01969 0.0225 0.05275"/>
              <body name="leftAnkle" pos="0 0 -0.093">
                <inertial pos="-0.018536 -0.000214 0.013873" mass="0.167108" fullinertia="4.18711e-05 0.000120792 0.000108855 -3.93222e-07 7.07701e-06 -7.97811e-07"/>
                <joint name="leftAnklePitch" class="mx28_12v" axis="0 1 0" range="-1 1"/>
                <geom name="leftAnkle" class="body" type="box" pos="-0.02147 0 0.0133" size="0.039275 0.0178 0.0253"/>
                <body name="leftFoot" pos="0 0 0">
                  <inertial pos="0.01977 0.00752 -0.02904" mass="0.11546" fullinertia="0.000157566 0.000308718 0.000254508 2.54715e-05 -4.16987e-05 -2.43619e-05"/>
                  <joint name="leftAnkleRoll" class="mx28_12v" axis="1 0 0" range="-1 1"/>
                  <geom name="leftFoot_bracket" class="body" type="box" pos="0.00275 0 -0.0145" size="0.02525 0.0135 0.017"/>
                  <geom name="l_foot" class="foot" type="box" pos="0.00275 0.013 -0.05" size="0.07005 0.04 0.006"/>
                  <site name="l_sole" pos="0 0 -0.056" size="0.006"/>
                  <site name="l_pressure_lf" class="pressure" pos="0.0728 0.053 -0.056"/>
                  <site name="l_pressure_lb" class="pressure" pos="-0.0673 0.053 -0.056"/>
                  <site name="l_pressure_rf" class="pressure" pos="0.0728 -0.027 -0.056"/>
                  <site name="l_pressure_rb" class="pressure" pos="-0.0673 -0.027 -0.056"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="rightPelvisY" pos="-0.0037 -0.0375 0">
        <inertial pos="0.00323 0 -0.012063" mass="0.027069" fullinertia="6.18255e-06 1.50191e-05 1.13288e-05 0 -7.335e-07 0"/>
        <joint name="rightHipYaw" class="mx28_12v" axis="0 0 1" range="-1 1"/>
        <geom name="rightPelvisY" class="body" type="box" pos="0.00275 0 -0.016" size="0.02525 0.0135 0.017"/>
        <body name="rightPelvis" pos="0 0 -0.0305">
          <inertial pos="-0.018242 -8e-05 -0.013873" mass="0.167108" fullinertia="4.18777e-05 0.000122597 0.000110666 -8.11439e-07 -7.16355e-06 -7.11275e-07"/>
          <joint name="rightHipRoll[hip]" class="mx28_12v" axis="1 0 0" range="-1.5 1.5"/>
          <geom name="rightPelvis" class="body" type="box" pos="-0.02147 0 -0.0133" size="0.039275 0.0178 0.0253"/>
          <body name="rightThigh" pos="0 0 0">
            <inertial pos="0.000692 0.000323 -0.062965" mass="0.119043" fullinertia="0.000114935 9.79503e-05 3.28483e-05 2.1223e-07 -1.9474e-06 -1.21194e-06"/>
            <joint name="rightHipPitch" class="mx28_12v" axis="0 1 0" range="-1.5 1.5"/>
            <geom name="rightThigh_top" class="body" type="box" pos="0 0 -0.02435" size="0.0125 0.0225 0.02685"/>
            <geom name="rightThigh_bottom" class="body" type="box" pos="7e-05 0 -0.0781" size="0.0178 0.01775 0.0269"/>
            <body name="rightTibia" pos="0 0 -0.093">
              <inertial pos="0.006548 0.000592 -0.039045" mass="0.07031" fullinertia="0.000113515 9.33696e-05 4.62955e-05 2.39921e-07 -1.28585e-05 9.35674e-07"/>
              <joint name="rightKneePitch" class="mx28_12v" axis="0 1 0" range="0 2"/>
              <geom name="rightTibia" class="body" type="box" pos="0.00181 0 -0.04275" size="0.01969 0.0225 0.05275"/>
              <body name="rightAnkle" pos="0 0 -0.093">
                <inertial pos="-0.018536 0.000214 0.013873" mass="0.167108" fullinertia="4.18711e-05 0.000120792 0.000108855 3.93222e-07 7.07701e-06 7.97811e-07"/>
                <joint name="rightAnklePitch" class="mx28_12v" axis="0 1 0" range="-1 1"/>
                <geom name="rightAnkle" class="body" type="box" pos="-0.02147 0 0.0133" size="0.039275 0.0178 0.0253"/>
                <body name="rightFoot" pos="0 0 0">
                  <inertial pos="0.01977 -0.00752 -0.02904" mass="0.11546" fullinertia="0.000157566 0.000308718 0.000254508 -2.54715e-05 -4.16987e-05 2.43619e-05"/>
                  <joint name="rightAnkleRoll" class="mx28_12v" axis="1 0 0" range="-1 1"/>
                  <geom name="rightFoot_bracket" class="body" type="box" pos="0.00275 0 -0.0145" size="0.02525 0.0135 0.017"/>
                  <geom name="r_foot" class="foot" type="box" pos="0.00275 -0.013 -0.05" size="0.07005 0.04 0.006"/>
                  <site name="r_sole" pos="0 0 -0.056" size="0.006"/>
                  <site name="r_pressure_lf" class="pressure" pos="0.0728 0.027 -0.056"/>
                  <site name="r_pressure_lb" class="pressure" pos="-0.0673 0.027 -0.056"/>
                  <site name="r_pressure_rf" class="pressure" pos="0.0728 -0.053 -0.056"/>
                  <site name="r_pressure_rb" class="pressure" pos="-0.0673 -0.053 -0.056"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="leftShoulder" pos="0 0.0566 0.12335">
        <inertial pos="0.001394 0.011877 -0.005736" mass="0.025913" fullinertia="5.4768e-06 9.77582e-06 1.05111e-05 -4.51743e-07 3.3407e-07 1.69118e-06"/>
        <joint name="leftShoulderPitch[shoulder]" class="mx28_12v" axis="0 1 0" range="-3.14159 3.14159"/>
        <geom name="leftShoulder" class="body" type="box" pos="0 0.01725 -0.0065" size="0.0225 0.01635 0.01885"/>
        <body name="leftArmUpper" pos="0 0.0254 -0.016">
          <inertial pos="0.000734 0.036239 0.00066" mass="0.168377" fullinertia="0.000113408 3.80884e-05 0.000122028 -1.82514e-06 -8.81434e-07 2.08126e-06"/>
          <joint name="leftShoulderYaw" class="mx28_12v" axis="1 0 0" range="-3.14159 3.14159"/>
          <geom name="leftArmUpper_inner" class="body" type="box" pos="0 0.01385 0" size="0.01775 0.02585 0.0178"/>
          <geom name="leftArmUpper_outer" class="body" type="box" pos="0.0027 0.05875 0" size="0.0253 0.0178 0.01775"/>
          <body name="leftArmLower" pos="0.016 0.06 0">
            <inertial pos="-0.015 0.113 0.016" mass="0.106" fullinertia="0.00185137 0.000166992 0.00185336 -0.000185337 -2.97312e-05 0.000244276"/>
            <joint name="leftElbowYaw" class="mx28_12v" axis="0 0 1" range="-3.14159 3.14159"/>
            <geom name="leftArmLower" class="body" type="box" pos="-0.01605 0.10751 0.002515" size="0.031035 0.117065 0.025015"/>
          </body>
        </body>
      </body>
      <body name="rightShoulder" pos="0 -0.0566 0.12335">
        <inertial pos="0.001394 -0.011877 -0.005736" mass="0.025913" fullinertia="5.4768e-06 9.77582e-06 1.05111e-05 4.51743e-07 3.3407e-07 -1.69118e-06"/>
        <joint name="rightShoulderPitch[shoulder]" class="mx28_12v" axis="0 1 0" range="-3.14159 3.14159"/>
        <geom name="rightShoulder" class="body" type="box" pos="0 -0.01725 -0.0065" size="0.0225 0.01635 0.01885"/>
        <body name="rightArmUpper" pos="0 -0.0254 -0.016">
          <inertial pos="0.000734 -0.036239 0.00066" mass="0.168377" fullinertia="0.000113408 3.80884e-05 0.000122028 1.82514e-06 -8.81434e-07 -2.08126e-06"/>
          <joint name="rightShoulderYaw" class="mx28_12v" axis="1 0 0" range="-3.14159 3.14159"/>
          <geom name="rightArmUpper_inner" class="body" type="box" pos="0 -0.01385 0" size="0.01775 0.02585 0.0178"/>
          <geom name="rightArmUpper_outer" class="body" type="box" pos="0.0027 -0.05875 0" size="0.0253 0.0178 0.01775"/>
          <body name="rightArmLower" pos="0.016 -0.06 0">
            <inertial pos="-0.015 -0.113 0.016" mass="0.106" fullinertia="0.00185137 0.000166992 0.00185336 0.000185337 -2.97312e-05 -0.000244276"/>
            <joint name="rightElbowYaw" class="mx28_12v" axis="0 0 1" range="-3.14159 3.14159"/>
            <geom name="rightArmLower" class="body" type="box" pos="-0.01605 -0.10751 0.002515" size="0.031035 0.117065 0.025015"/>
          </body>
        </body>
      </body>
      <body name="neck" pos="0 0 0.14505">
        <inertial pos="-0.000713 0.001424 0.012432" mass="0.024358" fullinertia="1.13798e-05 5.14111e-06 8.19157e-06 -2.4729e-08 -1.92231e-07 -5.75303e-07"/>
        <joint name="neckYaw" class="mx28_12v" axis="0 0 1" range="-3.14159 3.14159"/>
        <geom name="neck" class="body" type="box" pos="0 0 0.01525" size="0.011 0.0225 0.01625"/>
        <body name="head" pos="0 0 0.029">
          <inertial pos="0.007667 6.4e-05 0.018565" mass="0.158042" fullinertia="0.000115836 0.000123968 0.000117838 -7.64598e-08 1.21992e-05 7.84944e-07"/>
          <joint name="neckPitch" class="mx28_12v" axis="0 1 0" range="-3.14159 3.14159"/>
          <geom name="head_neck" class="body" type="box" pos="0 0 0.0105" size="0.0178 0.01775 0.0225"/>
          <geom name="head" class="body" type="box" pos="0 0 0.0662" size="0.0214 0.049 0.0245"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="leftHipYaw" joint="leftHipYaw" class="mx28_12v" ctrlrange="-1 1"/>
    <position name="leftHipRoll[hip]" joint="leftHipRoll[hip]" class="mx28_12v" ctrlrange="-1.5 1.5"/>
    <position name="leftHipPitch" joint="leftHipPitch" class="mx28_12v" ctrlrange="-1.5 1.5"/>
    <position name="leftKneePitch" joint="leftKneePitch" class="mx28_12v" ctrlrange="0 2"/>
    <position name="leftAnklePitch" joint="leftAnklePitch" class="mx28_12v" ctrlrange="-1 1"/>
    <position name="leftAnkleRoll" joint="leftAnkleRoll" class="mx28_12v" ctrlrange="-1 1"/>
    <position name="rightHipYaw" joint="rightHipYaw" class="mx28_12v" ctrlrange="-1 1"/>
    <position name="rightHipRoll[hip]" joint="rightHipRoll[hip]" class="mx28_12v" ctrlrange="-1.5 1.5"/>
    <position name="rightHipPitch" joint="rightHipPitch" class="mx28_12v" ctrlrange="-1.5 1.5"/>
    <position name="rightKneePitch" joint="rightKneePitch" class="mx28_12v" ctrlrange="0 2"/>
    <position name="rightAnklePitch" joint="rightAnklePitch" class="mx28_12v" ctrlrange="-1 1"/>
    <position name="rightAnkleRoll" joint="rightAnkleRoll" class="mx28_12v" ctrlrange="-1 1"/>
    <position name="leftShoulderPitch[shoulder]" joint="leftShoulderPitch[shoulder]" class="mx28_12v" ctrlrange="-3.14159 3.14159"/>
    <position name="leftShoulderYaw" joint="leftShoulderYaw" class="mx28_12v" ctrlrange="-3.14159 3.14159"/>
    <position name="leftElbowYaw" joint="leftElbowYaw" class="mx28_12v" ctrlrange="-3.14159 3.14159"/>
    <position name="rightShoulderPitch[shoulder]" joint="rightShoulderPitch[shoulder]" class="mx28_12v" ctrlrange="-3.14159 3.14159"/>
    <position name="rightShoulderYaw" joint="rightShoulderYaw" class="mx28_12v" ctrlrange="-3.14159 3.14159"/>
    <position name="rightElbowYaw" joint="rightElbowYaw" class="mx28_12v" ctrlrange="-3.14159 3.14159"/>
    <position name="neckYaw" joint="neckYaw" class="mx28_12v" ctrlrange="-3.14159 3.14159"/>
    <position name="neckPitch" joint="neckPitch" class="mx28_12v" ctrlrange="-3.14159 3.14159"/>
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
    <!-- bent-knee stand: trunk origin 0.245 m above the soles, soles flat and 0.09 m apart, centre of mass above the foot-box centres, arms and head at arm_pose -->
    <key name="stand" qpos="0 0 0.245 1 0 0 0 0 0.047283 -0.38234 1.061 -0.67866 -0.047283 0 -0.047283 -0.38234 1.061 -0.67866 0.047283 0 -1.4 0 0 1.4 0 0 0" ctrl="0 0.047283 -0.38234 1.061 -0.67866 -0.047283 0 -0.047283 -0.38234 1.061 -0.67866 0.047283 0 -1.4 0 0 1.4 0 0 0"/>
  </keyframe>
</mujoco>
