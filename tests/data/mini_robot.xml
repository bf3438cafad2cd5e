<!-- Small Justin-like test robot for wbc_controller unit tests (not a physical model).
     Planar base (base_x, base_y, base_yaw), one steered/driven wheel on a prismatic leg (locked by the
     controller), yaw + two actuated pitch torso joints + one passive pitch joint (tendon coupled,
     q_t2 + q_t3 + q_t4 = 0), two 3-DOF arms, a 1-DOF head (locked). -->
<mujoco model="mini_robot">
  <compiler angle="radian"/>
  <default>
    <joint damping="0.0" armature="0.01"/>
    <default class="collision">
      <geom group="3" contype="1" conaffinity="1"/>
    </default>
    <default class="visual">
      <geom group="2" contype="0" conaffinity="0"/>
    </default>
  </default>
  <worldbody>
    <!-- one body per base joint: Pinocchio merges joints of one body into a composite joint, whose
         computeCoriolisMatrix is wrong in pin 4.1 (wbc_controller rejects composite joints) -->
    <body name="base_x_link" pos="0 0 0.1">
      <joint name="base_x" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>
      <body name="base_y_link">
      <joint name="base_y" type="slide" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>
    <body name="base_link">
      <joint name="base_yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0.1" mass="60" diaginertia="3 3 4"/>
      <geom name="col_base" class="collision" type="capsule" fromto="-0.2 0 0.2 0.2 0 0.2" size="0.25"/>
      <body name="leg_1" pos="0.3 0.3 0">
        <joint name="leg_1" type="slide" axis="0.7071 0.7071 0" range="-0.1 0.1"/>
        <inertial pos="0 0 0" mass="2" diaginertia="0.01 0.01 0.01"/>
        <body name="steer_1">
          <joint name="steer_1" type="hinge" axis="0 0 1"/>
          <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
          <body name="wheel_1">
            <joint name="drive_1" type="hinge" axis="0 1 0"/>
            <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
            <geom name="col_wheel_1" class="collision" type="sphere" size="0.08"/>
          </body>
        </body>
      </body>
      <body name="torso_1" pos="0 0 0.5">
        <joint name="torso_1" type="hinge" axis="0 0 1" range="-2.4 3.4"/>
        <inertial pos="0 0 0.05" mass="5" diaginertia="0.05 0.05 0.05"/>
        <body name="torso_2" pos="0 0 0.1">
          <joint name="torso_2" type="hinge" axis="0 1 0" range="-1.5708 1.5708"/>
          <inertial pos="0 0 0.15" mass="6" diaginertia="0.1 0.1 0.02"/>
          <geom name="col_torso_2" class="collision" type="capsule" fromto="0 0 0.05 0 0 0.25" size="0.08"/>
          <body name="torso_3" pos="0 0 0.3">
            <joint name="torso_3" type="hinge" axis="0 1 0" range="0 2.356"/>
            <inertial pos="0 0 0.15" mass="5" diaginertia="0.08 0.08 0.02"/>
            <geom name="col_torso_3" class="collision" type="capsule" fromto="0 0 0.05 0 0 0.25" size="0.08"/>
            <body name="torso_4" pos="0 0 0.3">
              <joint name="torso_4" type="hinge" axis="0 1 0"/>
              <inertial pos="0 0 0.1" mass="8" diaginertia="0.2 0.15 0.1"/>
              <geom name="col_chest" class="collision" type="capsule" fromto="0 -0.15 0.15 0 0.15 0.15" size="0.12"/>
              <body name="head" pos="0 0 0.35">
                <joint name="head_pan" type="hinge" axis="0 0 1" range="-1 1"/>
                <inertial pos="0 0 0.05" mass="1.5" diaginertia="0.01 0.01 0.01"/>
                <geom name="col_head" class="collision" type="sphere" size="0.1"/>
              </body>
              <body name="left_arm_1" pos="0 0.25 0.2">
                <joint name="left_arm_1" type="hinge" axis="0 1 0" range="-2.9 2.9"/>
                <inertial pos="0 0 -0.1" mass="2" diaginertia="0.02 0.02 0.005"/>
                <body name="left_arm_2">
                  <joint name="left_arm_2" type="hinge" axis="1 0 0" range="-2.0 2.0"/>
                  <inertial pos="0 0 -0.15" mass="2" diaginertia="0.03 0.03 0.005"/>
                  <geom name="col_left_upper" class="collision" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.06"/>
                  <body name="left_arm_3" pos="0 0 -0.3">
                    <joint name="left_arm_3" type="hinge" axis="0 1 0" range="-2.0 2.0"/>
                    <inertial pos="0 0 -0.12" mass="1.5" diaginertia="0.02 0.02 0.004"/>
                    <geom name="col_left_fore" class="collision" type="capsule" fromto="0 0 0 0 0 -0.25" size="0.05"/>
                    <site name="left_tcp" pos="0 0 -0.3" quat="0.7071 0 0.7071 0"/>
                  </body>
                </body>
              </body>
              <body name="right_arm_1" pos="0 -0.25 0.2">
                <joint name="right_arm_1" type="hinge" axis="0 1 0" range="-2.9 2.9"/>
                <inertial pos="0 0 -0.1" mass="2" diaginertia="0.02 0.02 0.005"/>
                <body name="right_arm_2">
                  <joint name="right_arm_2" type="hinge" axis="1 0 0" range="-2.0 2.0"/>
                  <inertial pos="0 0 -0.15" mass="2" diaginertia="0.03 0.03 0.005"/>
                  <geom name="col_right_upper" class="collision" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.06"/>
                  <body name="right_arm_3" pos="0 0 -0.3">
                    <joint name="right_arm_3" type="hinge" axis="0 1 0" range="-2.0 2.0"/>
                    <inertial pos="0 0 -0.12" mass="1.5" diaginertia="0.02 0.02 0.004"/>
                    <geom name="col_right_fore" class="collision" type="capsule" fromto="0 0 0 0 0 -0.25" size="0.05"/>
                    <site name="right_tcp" pos="0 0 -0.3" quat="0.7071 0 0.7071 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
      </body>
    </body>
  </worldbody>
</mujoco>
