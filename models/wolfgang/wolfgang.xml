<!--
  Wolfgang-OP (Hamburg Bit-Bots) - qwalk's own MuJoCo model, built from primitive shapes.

  Figures (link masses, centres of mass, inertias, joint anchors, axes, limits, servo torques and
  speeds) are read from the Bit-Bots wolfgang_description URDF and the HLVS Wolfgang PROTO
  (MIT licence, (c) Hamburg Bit-Bots). No file of theirs is copied here; see README.md.

  Frames: every body frame is parallel to the trunk frame at q = 0 (x forward, y left, z up) with its
  origin on its joint axis; the feet are the exception: their frame is the URDF sole orientation
  (pitched 15 deg at q = 0), so the ankle-roll axis is -x and the sole plane is z = const.
  The trunk frame is the URDF base_link / torso frame.

  Servos (position actuators, kp = proportional gain [N m / rad]), one class per type:
    mx106  MX-106      hip yaw/roll/pitch, ankle pitch/roll
    xh540  XH540-W270  knees
    mx64   MX-64       shoulders, elbows, head
  Stall torque and no-load speed of every servo come from the `servos` section of robot.yaml,
  the single source: qwalk.robots.servos sets forcerange = stall torque, joint damping = stall
  torque / no-load speed (the back-EMF that caps a saturated servo at its no-load speed) and
  actuator_user[0] = the no-load speed. kp, armature and frictionloss stay here.

  No floor, no <option>: qwalk.robots adds the terrain and the 2 ms timestep.
  Collision: feet contype=1 conaffinity=1; every other geom contype=2 conaffinity=0.
-->
<mujoco model="wolfgang">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <default class="wolfgang">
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
      <default class="xh540">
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
    <body name="trunk" pos="0 0 0.43" childclass="wolfgang">
      <freejoint name="root"/>
      <inertial pos="-0.005643 -0.00263 0.109548" mass="2.084" fullinertia="0.0183908 0.0158784 0.00780317 -6.80188e-05 -0.00140821 0.000104103"/>
      <geom name="torso" class="body" type="box" pos="-0.002 0 0.118" size="0.098 0.077 0.115"/>
      <site name="imu" pos="-0.03697 -0.04746 0.224" size="0.01"/>
      <camera name="track" mode="trackcom" pos="1.3 -1.3 0.15" xyaxes="0.707 0.707 0 -0.076 0.076 0.994"/>
      <body name="l_hip_1" pos="0 0.055 0">
        <inertial pos="0 0 -0.010315" mass="0.0689735" fullinertia="2.18955e-05 0.000110523 0.00010714 0 0 0"/>
        <joint name="LHipYaw" class="mx106" axis="0 0 -1" range="-1.5708 1.5708"/>
        <geom name="l_hip_1" class="body" type="box" pos="0 0.002 -0.0249" size="0.05 0.025 0.0275"/>
        <body name="l_hip_2" pos="-0.046 0 -0.0414">
          <inertial pos="0.048644 0.000003 -0.015528" mass="0.319807" fullinertia="0.000121333 0.000268673 0.000268098 -6.18224e-07 -3.88286e-06 7.4113e-08"/>
          <joint name="LHipRoll" class="mx106" axis="1 0 0" range="-1.6 1.9"/>
          <geom name="l_hip_2" class="body" type="box" pos="0.0461 0 -0.0181" size="0.0431 0.023 0.0326"/>
          <body name="l_upper_leg" pos="0.0691 -0.026 0">
            <inertial pos="0.004631 0.026322 -0.132966" mass="0.242311" fullinertia="0.000495112 0.000454597 0.000120828 -2.53391e-06 2.80694e-05 4.33262e-06"/>
            <joint name="LHipPitch" class="mx106" axis="0 -1 0" range="-0.79 2.77"/>
            <geom name="l_thigh" class="body" type="capsule" fromto="0 0.0355 0 -0.0044 0.0355 -0.1688" size="0.03"/>
            <body name="l_lower_leg" pos="-0.00436 0.049 -0.16879">
              <inertial pos="0.017347 -0.01887 -0.059236" mass="0.0880635" fullinertia="0.000275435 0.000238923 8.57017e-05 5.50768e-06 4.44814e-05 -2.48703e-05"/>
              <joint name="LKnee" class="xh540" axis="0 1 0" range="-0.2 2.8"/>
              <geom name="l_shank" class="body" type="capsule" fromto="0 -0.0135 0 0.044 -0.0135 -0.1642" size="0.028"/>
              <body name="l_ankle" pos="0.044 -0.0505 -0.16421">
                <inertial pos="-0.023781 0.026014 0.009704" mass="0.319807" fullinertia="0.000124662 0.00027281 0.000260535 -4.63282e-07 -3.39823e-05 -8.73785e-07"/>
                <joint name="LAnklePitch" class="mx106" axis="0 1 0" range="-1.42 0.37"/>
                <geom name="l_ankle" class="body" type="box" pos="-0.0269 0.026 0.0115" size="0.0501 0.023 0.0426"/>
                <body name="l_foot" pos="-0.06675 0.026 -0.01788" quat="0.991445 0 -0.130528 0">
                  <inertial pos="0.090961 0.012107 -0.030146" mass="0.274879" fullinertia="0.000331964 0.000941637 0.00122324 -3.19972e-05 -1.82403e-05 5.31292e-06"/>
                  <joint name="LAnkleRoll" class="mx106" axis="-1 0 0" range="-1.58 1.4"/>
                  <geom name="l_foot" class="foot" type="box" pos="0.08597 0.01502 -0.0444" size="0.0995 0.053 0.0085"/>
                  <site name="l_sole" pos="0.09077 0.01522 -0.0529" size="0.01"/>
                  <site name="l_pressure_lf" class="pressure" pos="0.18047 0.06302 -0.0529"/>
                  <site name="l_pressure_lb" class="pressure" pos="-0.00853 0.06302 -0.0529"/>
                  <site name="l_pressure_rf" class="pressure" pos="0.18047 -0.03298 -0.0529"/>
                  <site name="l_pressure_rb" class="pressure" pos="-0.00853 -0.03298 -0.0529"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="r_hip_1" pos="0 -0.055 0">
        <inertial pos="0 0 -0.010315" mass="0.0689735" fullinertia="2.18955e-05 0.000110523 0.00010714 0 0 0"/>
        <joint name="RHipYaw" class="mx106" axis="0 0 -1" range="-1.5708 1.5708"/>
        <geom name="r_hip_1" class="body" type="box" pos="0 0.002 -0.0249" size="0.05 0.025 0.0275"/>
        <body name="r_hip_2" pos="-0.046 0 -0.0414">
          <inertial pos="0.048641 -0.000014 -0.015528" mass="0.319807" fullinertia="0.000121331 0.000268627 0.000268049 6.67775e-07 -3.87647e-06 -6.08422e-08"/>
          <joint name="RHipRoll" class="mx106" axis="1 0 0" range="-1.9 1.6"/>
          <geom name="r_hip_2" class="body" type="box" pos="0.0461 0 -0.018" size="0.0431 0.023 0.0326"/>
          <body name="r_upper_leg" pos="0.0691 0.0265 0">
            <inertial pos="0.00494 -0.028323 -0.133144" mass="0.242311" fullinertia="0.000501721 0.000458929 0.000113409 8.33596e-06 1.67753e-05 -4.69166e-06"/>
            <joint name="RHipPitch" class="mx106" axis="0 1 0" range="-2.77 0.79"/>
            <geom name="r_thigh" class="body" type="capsule" fromto="0 -0.0375 0 -0.0039 -0.0375 -0.169" size="0.03"/>
            <body name="r_lower_leg" pos="-0.00392 -0.051 -0.16904">
              <inertial pos="0.017347 0.018356 -0.059237" mass="0.0880635" fullinertia="0.000274901 0.000238908 8.52477e-05 -6.2973e-06 4.45185e-05 2.66359e-05"/>
              <joint name="RKnee" class="xh540" axis="0 -1 0" range="-2.8 0.2"/>
              <geom name="r_shank" class="body" type="capsule" fromto="0 0.0135 0 0.044 0.0135 -0.1642" size="0.028"/>
              <body name="r_ankle" pos="0.044 0.0505 -0.16421">
                <inertial pos="-0.023778 -0.026003 0.009705" mass="0.319807" fullinertia="0.000124668 0.000272856 0.00026058 3.97095e-07 -3.39948e-05 8.77727e-07"/>
                <joint name="RAnklePitch" class="mx106" axis="0 -1 0" range="-0.37 1.42"/>
                <geom name="r_ankle" class="body" type="box" pos="-0.0269 -0.026 0.0115" size="0.0501 0.023 0.0426"/>
                <body name="r_foot" pos="-0.06675 -0.026 -0.01788" quat="0.991444 0 -0.130529 0">
                  <inertial pos="0.090961 -0.012047 -0.030146" mass="0.274879" fullinertia="0.000332431 0.000941636 0.00122371 3.28107e-05 -1.82403e-05 -5.25552e-06"/>
                  <joint name="RAnkleRoll" class="mx106" axis="-1 0 0" range="-1.4 1.58"/>
                  <geom name="r_foot" class="foot" type="box" pos="0.08597 -0.01502 -0.0444" size="0.0995 0.053 0.0085"/>
                  <site name="r_sole" pos="0.09077 -0.01522 -0.0529" size="0.01"/>
                  <site name="r_pressure_lf" class="pressure" pos="0.18047 0.03298 -0.0529"/>
                  <site name="r_pressure_lb" class="pressure" pos="-0.00853 0.03298 -0.0529"/>
                  <site name="r_pressure_rf" class="pressure" pos="0.18047 -0.06302 -0.0529"/>
                  <site name="r_pressure_rb" class="pressure" pos="-0.00853 -0.06302 -0.0529"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="l_shoulder" pos="-0.0015 0.0765 0.2035">
        <inertial pos="0.01354 0.028402 -0.000002" mass="0.041445" fullinertia="1.85473e-05 2.76649e-05 3.49573e-05 -7.63056e-06 9.61637e-10 8.91173e-10"/>
        <joint name="LShoulderPitch" class="mx64" axis="0 1 0" range="-3.1416 3.1416"/>
        <geom name="l_shoulder" class="body" type="box" pos="0 0.0335 0" size="0.032 0.0335 0.025"/>
        <body name="l_upper_arm" pos="0.01695 0.042 0">
          <inertial pos="-0.023923 0.000098 -0.032582" mass="0.228498" fullinertia="0.000371127 0.000241455 0.000179491 7.48787e-08 -2.79779e-06 8.09333e-07"/>
          <joint name="LShoulderRoll" class="mx64" axis="-1 0 0" range="-3.1416 0.33"/>
          <geom name="l_upper_arm" class="body" type="capsule" fromto="0 0 -0.02 -0.0235 0 -0.144" size="0.022"/>
          <body name="l_lower_arm" pos="-0.0235 -0.024 -0.144">
            <inertial pos="0.060513 0.023555 -0.000436" mass="0.207774" fullinertia="8.90323e-05 0.00110076 0.001088 -2.2161e-08 1.14799e-05 -5.11369e-09"/>
            <joint name="LElbow" class="mx64" axis="0 -1 0" range="-1.5708 0.78"/>
            <geom name="l_lower_arm" class="body" type="capsule" fromto="0 0.0235 0 0.2252 0.0235 0" size="0.02"/>
          </body>
        </body>
      </body>
      <body name="r_shoulder" pos="-0.0015 -0.0765 0.2035">
        <inertial pos="0.01354 -0.028402 -0.000002" mass="0.041445" fullinertia="1.85473e-05 2.76649e-05 3.49573e-05 7.63056e-06 9.41388e-10 -8.71823e-10"/>
        <joint name="RShoulderPitch" class="mx64" axis="0 -1 0" range="-3.1416 3.1416"/>
        <geom name="r_shoulder" class="body" type="box" pos="0 -0.0335 0" size="0.032 0.0335 0.025"/>
        <body name="r_upper_arm" pos="0.01695 -0.042 0">
          <inertial pos="-0.023923 0.000098 -0.032582" mass="0.228498" fullinertia="0.000371127 0.000241455 0.000179491 7.55803e-08 -2.7992e-06 8.09482e-07"/>
          <joint name="RShoulderRoll" class="mx64" axis="-1 0 0" range="-0.33 3.1416"/>
          <geom name="r_upper_arm" class="body" type="capsule" fromto="0 0 -0.02 -0.0235 0 -0.144" size="0.022"/>
          <body name="r_lower_arm" pos="-0.0235 0.024 -0.144">
            <inertial pos="0.060513 -0.023555 -0.000436" mass="0.207774" fullinertia="8.90324e-05 0.00110076 0.001088 2.95776e-08 -1.15821e-06 4.96509e-09"/>
            <joint name="RElbow" class="mx64" axis="0 1 0" range="-0.78 1.5708"/>
            <geom name="r_lower_arm" class="body" type="capsule" fromto="0 -0.0235 0 0.2262 -0.0235 0" size="0.02"/>
          </body>
        </body>
      </body>
      <body name="neck" pos="-0.0095 0 0.2345">
        <inertial pos="0.018691 0.000077 0.022014" mass="0.148233" fullinertia="3.89355e-05 5.76318e-05 6.25414e-05 5.28722e-07 -4.95698e-06 -2.28288e-08"/>
        <joint name="HeadPan" class="mx64" axis="0 0 1" range="-2.3562 2.3562"/>
        <geom name="neck" class="body" type="box" pos="0.0173 0 0.0221" size="0.0318 0.0205 0.0221"/>
        <body name="head" pos="0.036 -0.0235 0.024">
          <inertial pos="0.000412 0.020065 0.067494" mass="0.301358" fullinertia="0.000344265 0.000421898 0.000333713 -1.05828e-06 -2.07263e-05 -5.11723e-05"/>
          <joint name="HeadTilt" class="mx64" axis="0 -1 0" range="-1.923 1.24"/>
          <geom name="head" class="body" type="box" pos="0.0008 0.017 0.04" size="0.0635 0.0365 0.065"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="LHipYaw" joint="LHipYaw" class="mx106" ctrlrange="-1.5708 1.5708"/>
    <position name="LHipRoll" joint="LHipRoll" class="mx106" ctrlrange="-1.6 1.9"/>
    <position name="LHipPitch" joint="LHipPitch" class="mx106" ctrlrange="-0.79 2.77"/>
    <position name="LKnee" joint="LKnee" class="xh540" ctrlrange="-0.2 2.8"/>
    <position name="LAnklePitch" joint="LAnklePitch" class="mx106" ctrlrange="-1.42 0.37"/>
    <position name="LAnkleRoll" joint="LAnkleRoll" class="mx106" ctrlrange="-1.58 1.4"/>
    <position name="RHipYaw" joint="RHipYaw" class="mx106" ctrlrange="-1.5708 1.5708"/>
    <position name="RHipRoll" joint="RHipRoll" class="mx106" ctrlrange="-1.9 1.6"/>
    <position name="RHipPitch" joint="RHipPitch" class="mx106" ctrlrange="-2.77 0.79"/>
    <position name="RKnee" joint="RKnee" class="xh540" ctrlrange="-2.8 0.2"/>
    <position name="RAnklePitch" joint="RAnklePitch" class="mx106" ctrlrange="-0.37 1.42"/>
    <position name="RAnkleRoll" joint="RAnkleRoll" class="mx106" ctrlrange="-1.4 1.58"/>
    <position name="LShoulderPitch" joint="LShoulderPitch" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="LShoulderRoll" joint="LShoulderRoll" class="mx64" ctrlrange="-3.1416 0.33"/>
    <position name="LElbow" joint="LElbow" class="mx64" ctrlrange="-1.5708 0.78"/>
    <position name="RShoulderPitch" joint="RShoulderPitch" class="mx64" ctrlrange="-3.1416 3.1416"/>
    <position name="RShoulderRoll" joint="RShoulderRoll" class="mx64" ctrlrange="-0.33 3.1416"/>
    <position name="RElbow" joint="RElbow" class="mx64" ctrlrange="-0.78 1.5708"/>
    <position name="HeadPan" joint="HeadPan" class="mx64" ctrlrange="-2.3562 2.3562"/>
    <position name="HeadTilt" joint="HeadTilt" class="mx64" ctrlrange="-1.923 1.24"/>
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
    <!-- bent-knee stand: trunk origin 0.4 m above the soles, soles flat and 0.16 m apart,
         centre of mass above the foot centres, arms down with elbows bent, head level -->
    <key name="stand" qpos="0 0 0.4 1 0 0 0 0 0.03689 0.34418 1.14959 -0.54361 0.03689 0 -0.03198 -0.34272 -1.14996 0.54543 -0.03198 0 0 -1.2 0 0 1.2 0 0" ctrl="0 0.03689 0.34418 1.14959 -0.54361 0.03689 0 -0.03198 -0.34272 -1.14996 0.54543 -0.03198 0 0 -1.2 0 0 1.2 0 0"/>
  </keyframe>
</mujoco>
