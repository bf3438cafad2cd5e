<mujoco model="justin">
  <compiler angle="radian" autolimits="true" inertiafromgeom="auto"/>
  <option timestep="0.001" integrator="implicitfast"/>
  <default>
    <default class="justin">
      <joint damping="0" armature="0"/>
      <default class="visual"><geom type="capsule" contype="0" conaffinity="0" group="2" density="0"/></default>
      <default class="collision"><geom contype="2" conaffinity="0" group="3" density="0" rgba="0.2 0.6 1 0.3" condim="3" friction="0.8 0.01 0.001" solref="0.005 1"/></default>
    </default>
  </default>
  <worldbody>
    <body name="base_x_link" childclass="justin">
      <inertial pos="0 0 0" mass="0.001" diaginertia="1e-06 1e-06 1e-06"/>
      <joint name="base_x" type="slide" axis="1 0 0"/>
      <body name="base_y_link">
        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-06 1e-06 1e-06"/>
        <joint name="base_y" type="slide" axis="0 1 0"/>
        <body name="base_link">
          <inertial pos="0 0 0.33" mass="130" diaginertia="5.01042 7.04167 8.58542"/>
          <joint name="base_yaw" axis="0 0 1"/>
          <geom class="visual" type="box" size="0.35 0.275 0.2" pos="0 0 0.33" rgba="0.55 0.55 0.6 1"/>
          <geom class="collision" name="col_base" type="capsule" size="0.28" fromto="-0.08 0 0.30 0.08 0 0.30"/>
          <site name="base" pos="0 0 0" size="0.02"/>
          <body name="leg_fl" pos="0.183848 0.183848 0.15">
            <inertial pos="0.0424264 0.0424264 0" mass="2" diaginertia="0.0012 0.003 0.003"/>
            <joint name="leg_fl_length" type="slide" axis="0.707107 0.707107 0" range="0 0.15" armature="1" damping="0"/>
            <geom class="visual" type="capsule" size="0.03" fromto="0 0 0 0.0848528 0.0848528 0" rgba="0.4 0.4 0.4 1"/>
            <geom class="collision" name="col_base_wheel_fl" type="sphere" size="0.13" pos="0.0848528 0.0848528 0"/>
            <body name="steer_fl" pos="0.0848528 0.0848528 -0.07">
              <inertial pos="0 0 0.04" mass="1" diaginertia="0.000933333 0.000933333 0.0008"/>
              <joint name="wheel_fl_steer" axis="0 0 1" armature="0.05" damping="0"/>
              <geom class="visual" type="cylinder" size="0.02 0.04" pos="0 0 0.04" rgba="0.2 0.2 0.2 1"/>
              <body name="wheel_fl">
                <inertial pos="0 0 0" mass="2" diaginertia="0.00361667 0.0064 0.00361667"/>
                <joint name="wheel_fl_drive" axis="0 1 0" armature="0.01" damping="0"/>
                <geom class="visual" type="cylinder" size="0.08 0.025" euler="1.5707963 0 0" rgba="0.1 0.1 0.1 1"/>
                <geom class="visual" type="box" size="0.06 0.027 0.01" rgba="0.9 0.6 0.1 1"/>
              </body>
            </body>
          </body>
          <body name="leg_rl" pos="-0.183848 0.183848 0.15">
            <inertial pos="-0.0424264 0.0424264 0" mass="2" diaginertia="0.0012 0.003 0.003"/>
            <joint name="leg_rl_length" type="slide" axis="-0.707107 0.707107 0" range="0 0.15" armature="1" damping="0"/>
            <geom class="visual" type="capsule" size="0.03" fromto="0 0 0 -0.0848528 0.0848528 0" rgba="0.4 0.4 0.4 1"/>
            <geom class="collision" name="col_base_wheel_rl" type="sphere" size="0.13" pos="-0.0848528 0.0848528 0"/>
            <body name="steer_rl" pos="-0.0848528 0.0848528 -0.07">
              <inertial pos="0 0 0.04" mass="1" diaginertia="0.000933333 0.000933333 0.0008"/>
              <joint name="wheel_rl_steer" axis="0 0 1" armature="0.05" damping="0"/>
              <geom class="visual" type="cylinder" size="0.02 0.04" pos="0 0 0.04" rgba="0.2 0.2 0.2 1"/>
              <body name="wheel_rl">
                <inertial pos="0 0 0" mass="2" diaginertia="0.00361667 0.0064 0.00361667"/>
                <joint name="wheel_rl_drive" axis="0 1 0" armature="0.01" damping="0"/>
                <geom class="visual" type="cylinder" size="0.08 0.025" euler="1.5707963 0 0" rgba="0.1 0.1 0.1 1"/>
                <geom class="visual" type="box" size="0.06 0.027 0.01" rgba="0.9 0.6 0.1 1"/>
              </body>
            </body>
          </body>
          <body name="leg_rr" pos="-0.183848 -0.183848 0.15">
            <inertial pos="-0.0424264 -0.0424264 0" mass="2" diaginertia="0.0012 0.003 0.003"/>
            <joint name="leg_rr_length" type="slide" axis="-0.707107 -0.707107 0" range="0 0.15" armature="1" damping="0"/>
            <geom class="visual" type="capsule" size="0.03" fromto="0 0 0 -0.0848528 -0.0848528 0" rgba="0.4 0.4 0.4 1"/>
            <geom class="collision" name="col_base_wheel_rr" type="sphere" size="0.13" pos="-0.0848528 -0.0848528 0"/>
            <body name="steer_rr" pos="-0.0848528 -0.0848528 -0.07">
              <inertial pos="0 0 0.04" mass="1" diaginertia="0.000933333 0.000933333 0.0008"/>
              <joint name="wheel_rr_steer" axis="0 0 1" armature="0.05" damping="0"/>
              <geom class="visual" type="cylinder" size="0.02 0.04" pos="0 0 0.04" rgba="0.2 0.2 0.2 1"/>
              <body name="wheel_rr">
                <inertial pos="0 0 0" mass="2" diaginertia="0.00361667 0.0064 0.00361667"/>
                <joint name="wheel_rr_drive" axis="0 1 0" armature="0.01" damping="0"/>
                <geom class="visual" type="cylinder" size="0.08 0.025" euler="1.5707963 0 0" rgba="0.1 0.1 0.1 1"/>
                <geom class="visual" type="box" size="0.06 0.027 0.01" rgba="0.9 0.6 0.1 1"/>
              </body>
            </body>
          </body>
          <body name="leg_fr" pos="0.183848 -0.183848 0.15">
            <inertial pos="0.0424264 -0.0424264 0" mass="2" diaginertia="0.0012 0.003 0.003"/>
            <joint name="leg_fr_length" type="slide" axis="0.707107 -0.707107 0" range="0 0.15" armature="1" damping="0"/>
            <geom class="visual" type="capsule" size="0.03" fromto="0 0 0 0.0848528 -0.0848528 0" rgba="0.4 0.4 0.4 1"/>
            <geom class="collision" name="col_base_wheel_fr" type="sphere" size="0.13" pos="0.0848528 -0.0848528 0"/>
            <body name="steer_fr" pos="0.0848528 -0.0848528 -0.07">
              <inertial pos="0 0 0.04" mass="1" diaginertia="0.000933333 0.000933333 0.0008"/>
              <joint name="wheel_fr_steer" axis="0 0 1" armature="0.05" damping="0"/>
              <geom class="visual" type="cylinder" size="0.02 0.04" pos="0 0 0.04" rgba="0.2 0.2 0.2 1"/>
              <body name="wheel_fr">
                <inertial pos="0 0 0" mass="2" diaginertia="0.00361667 0.0064 0.00361667"/>
                <joint name="wheel_fr_drive" axis="0 1 0" armature="0.01" damping="0"/>
                <geom class="visual" type="cylinder" size="0.08 0.025" euler="1.5707963 0 0" rgba="0.1 0.1 0.1 1"/>
                <geom class="visual" type="box" size="0.06 0.027 0.01" rgba="0.9 0.6 0.1 1"/>
              </body>
            </body>
          </body>
          <body name="torso_1_link" pos="0 0 0.55">
            <inertial pos="0 0 0.035" mass="2" diaginertia="0.00801667 0.00801667 0.0144"/>
            <joint name="torso_1" axis="0 0 1" range="-2.443461 3.490659" armature="0.5" damping="2"/>
            <geom class="visual" type="cylinder" size="0.12 0.035" pos="0 0 0.035" rgba="0.7 0.7 0.75 1"/>
            <geom class="collision" name="col_torso_hip" type="sphere" size="0.15" pos="0 0 0.06"/>
            <body name="torso_2_link" pos="0 0 0.07">
              <inertial pos="0 0 0.14" mass="2.5" diaginertia="0.0203333 0.0203333 0.008"/>
              <joint name="torso_2" axis="0 1 0" range="-1.570796 1.570796" armature="0.5" damping="2"/>
              <geom class="visual" type="capsule" size="0.07" fromto="0 0 0 0 0 0.28" rgba="0.7 0.7 0.75 1"/>
              <geom class="collision" name="col_torso_lower" type="capsule" size="0.11" fromto="0 0 0.08 0 0 0.23"/>
              <body name="torso_3_link" pos="0 0 0.28">
                <inertial pos="0 0 0.14" mass="2.5" diaginertia="0.0203333 0.0203333 0.008"/>
                <joint name="torso_3" axis="0 1 0" range="0 2.356194" armature="0.5" damping="2"/>
                <geom class="visual" type="capsule" size="0.07" fromto="0 0 0 0 0 0.28" rgba="0.7 0.7 0.75 1"/>
                <geom class="collision" name="col_torso_upper" type="capsule" size="0.11" fromto="0 0 0.05 0 0 0.23"/>
                <body name="chest" pos="0 0 0.28">
                  <inertial pos="0 0 0.15" mass="3" diaginertia="0.044525 0.025625 0.0389"/>
                  <joint name="torso_4" axis="0 1 0" range="-2.356194 0" armature="0" damping="0"/>
                  <geom class="visual" type="box" size="0.10 0.17 0.125" pos="0 0 0.15" rgba="0.7 0.7 0.75 1"/>
                  <geom class="collision" name="col_chest" type="capsule" size="0.13" fromto="0 -0.09 0.16 0 0.09 0.16"/>
                  <site name="torso_center" pos="0 0 0" size="0.02"/>
                  <body name="head_pan_link" pos="0 0 0.30">
                    <inertial pos="0 0 0.04" mass="0.5" diaginertia="0.000379167 0.000379167 0.000225"/>
                    <joint name="head_pan" axis="0 0 1" range="-1.570796 1.570796" armature="0.02" damping="0.5"/>
                    <geom class="visual" type="cylinder" size="0.03 0.04" pos="0 0 0.04" rgba="0.5 0.5 0.5 1"/>
                    <geom class="collision" name="col_neck" type="capsule" size="0.06" fromto="0 0 0 0 0 0.08"/>
                    <body name="head_tilt_link" pos="0 0 0.08">
                      <inertial pos="0.03 0 0.1" mass="2.5" diaginertia="0.0150833 0.0135 0.0150833"/>
                      <joint name="head_tilt" axis="0 1 0" range="-0.785398 1.047198" armature="0.02" damping="0.5"/>
                      <geom class="visual" type="sphere" size="0.11" pos="0.03 0 0.10" rgba="0.9 0.9 0.95 1"/>
                      <geom class="collision" name="col_head" type="sphere" size="0.13" pos="0.03 0 0.10"/>
                      <site name="head_camera" pos="0.13 0 0.10" size="0.01"/>
                    </body>
                  </body>
                  <body name="left_arm_base" pos="0 0.22 0.20" quat="-0.5 0.5 0.5 0.5">
                    <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                    <body name="left_link_1" pos="0 0 0">
                      <inertial pos="0 0 0.055" mass="2.5" diaginertia="0.00477083 0.00477083 0.0045"/>
                      <joint name="left_arm_1" axis="0 0 1" range="-2.967060 2.967060" armature="0.2" damping="0.5" actuatorfrcrange="-176 176"/>
                      <geom class="visual" type="cylinder" size="0.055 0.055" pos="0 0 0.055" rgba="0.8 0.8 0.85 1"/>
                      <geom class="collision" name="col_left_shoulder" type="sphere" size="0.09" pos="0 0 0"/>
                      <body name="left_link_2" pos="0 0 0.11">
                        <inertial pos="0 0 0.1" mass="2.5" diaginertia="0.0105833 0.0105833 0.0045"/>
                        <joint name="left_arm_2" axis="0 1 0" range="-2.094395 2.094395" armature="0.2" damping="0.5" actuatorfrcrange="-176 176"/>
                        <geom class="visual" type="cylinder" size="0.055 0.1" pos="0 0 0.1" rgba="0.8 0.8 0.85 1"/>
                        <geom class="collision" name="col_left_upperarm" type="capsule" size="0.075" fromto="0 0 0 0 0 0.17"/>
                        <body name="left_link_3" pos="0 0 0.2">
                          <inertial pos="0 0 0.1" mass="2.5" diaginertia="0.0105833 0.0105833 0.0045"/>
                          <joint name="left_arm_3" axis="0 0 1" range="-2.967060 2.967060" armature="0.1" damping="0.5" actuatorfrcrange="-100 100"/>
                          <geom class="visual" type="cylinder" size="0.055 0.1" pos="0 0 0.1" rgba="0.8 0.8 0.85 1"/>
                          <geom class="collision" name="col_left_upperarm_lower" type="capsule" size="0.07" fromto="0 0 0.03 0 0 0.17"/>
                          <body name="left_link_4" pos="0 0 0.2">
                            <inertial pos="0 0 0.1" mass="2" diaginertia="0.00846667 0.00846667 0.0036"/>
                            <joint name="left_arm_4" axis="0 1 0" range="-2.094395 2.094395" armature="0.1" damping="0.5" actuatorfrcrange="-100 100"/>
                            <geom class="visual" type="cylinder" size="0.055 0.1" pos="0 0 0.1" rgba="0.8 0.8 0.85 1"/>
                            <geom class="collision" name="col_left_elbow" type="sphere" size="0.08" pos="0 0 0"/>
                            <body name="left_link_5" pos="0 0 0.2">
                              <inertial pos="0 0 0.095" mass="2" diaginertia="0.00781667 0.00781667 0.0036"/>
                              <joint name="left_arm_5" axis="0 0 1" range="-2.967060 2.967060" armature="0.1" damping="0.3" actuatorfrcrange="-100 100"/>
                              <geom class="visual" type="cylinder" size="0.055 0.095" pos="0 0 0.095" rgba="0.8 0.8 0.85 1"/>
                              <geom class="collision" name="col_left_forearm" type="capsule" size="0.065" fromto="0 0 0.03 0 0 0.16"/>
                              <body name="left_link_6" pos="0 0 0.19">
                                <inertial pos="0 0 0" mass="1.5" diaginertia="0.0018 0.0018 0.0027"/>
                                <joint name="left_arm_6" axis="0 1 0" range="-2.094395 2.094395" armature="0.05" damping="0.3" actuatorfrcrange="-38 38"/>
                                <geom class="visual" type="sphere" size="0.055" rgba="0.8 0.8 0.85 1"/>
                                <geom class="collision" name="col_left_wrist" type="sphere" size="0.065" pos="0 0 0"/>
                                <body name="left_link_7" pos="0 0 0">
                                  <inertial pos="0 0 0.039" mass="1" diaginertia="0.001407 0.001407 0.0018"/>
                                  <joint name="left_arm_7" axis="1 0 0" range="-1.570796 1.570796" armature="0.05" damping="0.3" actuatorfrcrange="-38 38"/>
                                  <geom class="visual" type="cylinder" size="0.055 0.039" pos="0 0 0.039" rgba="0.8 0.8 0.85 1"/>
                                  <body name="left_hand" pos="0 0 0.078">
                                    <inertial pos="0 0 0.08" mass="2" diaginertia="0.00453333 0.00593333 0.00193333"/>
                                    <geom class="visual" type="box" size="0.045 0.02 0.08" pos="0 0 0.08" rgba="0.3 0.3 0.35 1"/>
                                    <geom class="collision" name="col_left_palm" type="capsule" size="0.055" fromto="0 0 0.02 0 0 0.09"/>
                                    <geom class="collision" name="col_left_fingers" type="sphere" size="0.06" pos="0 0 0.14"/>
                                    <site name="left_grasp" pos="0 0 0.08" size="0.01" rgba="0 1 0 1"/>
                                    <site name="left_tcp" pos="0 0 0.17" size="0.012" rgba="1 0 0 1"/>
                                  </body>
                                </body>
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                  <body name="right_arm_base" pos="0 -0.22 0.20" quat="0.5 0.5 -0.5 0.5">
                    <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                    <body name="right_link_1" pos="0 0 0">
                      <inertial pos="0 0 0.055" mass="2.5" diaginertia="0.00477083 0.00477083 0.0045"/>
                      <joint name="right_arm_1" axis="0 0 1" range="-2.967060 2.967060" armature="0.2" damping="0.5" actuatorfrcrange="-176 176"/>
                      <geom class="visual" type="cylinder" size="0.055 0.055" pos="0 0 0.055" rgba="0.8 0.8 0.85 1"/>
                      <geom class="collision" name="col_right_shoulder" type="sphere" size="0.09" pos="0 0 0"/>
                      <body name="right_link_2" pos="0 0 0.11">
                        <inertial pos="0 0 0.1" mass="2.5" diaginertia="0.0105833 0.0105833 0.0045"/>
                        <joint name="right_arm_2" axis="0 1 0" range="-2.094395 2.094395" armature="0.2" damping="0.5" actuatorfrcrange="-176 176"/>
                        <geom class="visual" type="cylinder" size="0.055 0.1" pos="0 0 0.1" rgba="0.8 0.8 0.85 1"/>
                        <geom class="collision" name="col_right_upperarm" type="capsule" size="0.075" fromto="0 0 0 0 0 0.17"/>
                        <body name="right_link_3" pos="0 0 0.2">
                          <inertial pos="0 0 0.1" mass="2.5" diaginertia="0.0105833 0.0105833 0.0045"/>
                          <joint name="right_arm_3" axis="0 0 1" range="-2.967060 2.967060" armature="0.1" damping="0.5" actuatorfrcrange="-100 100"/>
                          <geom class="visual" type="cylinder" size="0.055 0.1" pos="0 0 0.1" rgba="0.8 0.8 0.85 1"/>
                          <geom class="collision" name="col_right_upperarm_lower" type="capsule" size="0.07" fromto="0 0 0.03 0 0 0.17"/>
                          <body name="right_link_4" pos="0 0 0.2">
                            <inertial pos="0 0 0.1" mass="2" diaginertia="0.00846667 0.00846667 0.0036"/>
                            <joint name="right_arm_4" axis="0 1 0" range="-2.094395 2.094395" armature="0.1" damping="0.5" actuatorfrcrange="-100 100"/>
                            <geom class="visual" type="cylinder" size="0.055 0.1" pos="0 0 0.1" rgba="0.8 0.8 0.85 1"/>
                            <geom class="collision" name="col_right_elbow" type="sphere" size="0.08" pos="0 0 0"/>
                            <body name="right_link_5" pos="0 0 0.2">
                              <inertial pos="0 0 0.095" mass="2" diaginertia="0.00781667 0.00781667 0.0036"/>
                              <joint name="right_arm_5" axis="0 0 1" range="-2.967060 2.967060" armature="0.1" damping="0.3" actuatorfrcrange="-100 100"/>
                              <geom class="visual" type="cylinder" size="0.055 0.095" pos="0 0 0.095" rgba="0.8 0.8 0.85 1"/>
                              <geom class="collision" name="col_right_forearm" type="capsule" size="0.065" fromto="0 0 0.03 0 0 0.16"/>
                              <body name="right_link_6" pos="0 0 0.19">
                                <inertial pos="0 0 0" mass="1.5" diaginertia="0.0018 0.0018 0.0027"/>
                                <joint name="right_arm_6" axis="0 1 0" range="-2.094395 2.094395" armature="0.05" damping="0.3" actuatorfrcrange="-38 38"/>
                                <geom class="visual" type="sphere" size="0.055" rgba="0.8 0.8 0.85 1"/>
                                <geom class="collision" name="col_right_wrist" type="sphere" size="0.065" pos="0 0 0"/>
                                <body name="right_link_7" pos="0 0 0">
                                  <inertial pos="0 0 0.039" mass="1" diaginertia="0.001407 0.001407 0.0018"/>
                                  <joint name="right_arm_7" axis="1 0 0" range="-1.570796 1.570796" armature="0.05" damping="0.3" actuatorfrcrange="-38 38"/>
                                  <geom class="visual" type="cylinder" size="0.055 0.039" pos="0 0 0.039" rgba="0.8 0.8 0.85 1"/>
                                  <body name="right_hand" pos="0 0 0.078">
                                    <inertial pos="0 0 0.08" mass="2" diaginertia="0.00453333 0.00593333 0.00193333"/>
                                    <geom class="visual" type="box" size="0.045 0.02 0.08" pos="0 0 0.08" rgba="0.3 0.3 0.35 1"/>
                                    <geom class="collision" name="col_right_palm" type="capsule" size="0.055" fromto="0 0 0.02 0 0 0.09"/>
                                    <geom class="collision" name="col_right_fingers" type="sphere" size="0.06" pos="0 0 0.14"/>
                                    <site name="right_grasp" pos="0 0 0.08" size="0.01" rgba="0 1 0 1"/>
                                    <site name="right_tcp" pos="0 0 0.17" size="0.012" rgba="1 0 0 1"/>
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
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="torso_coupling"><joint joint="torso_2" coef="1"/><joint joint="torso_3" coef="1"/><joint joint="torso_4" coef="1"/></fixed>
    <fixed name="torso_sum23" range="0 2.356194"><joint joint="torso_2" coef="1"/><joint joint="torso_3" coef="1"/></fixed>
  </tendon>
  <equality>
    <tendon name="torso_coupling" tendon1="torso_coupling" polycoef="0 0 0 0 0" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
  </equality>
  <actuator>
    <velocity name="base_x_vel" joint="base_x" kv="200000" forcerange="-1e6 1e6"/>
    <velocity name="base_y_vel" joint="base_y" kv="200000" forcerange="-1e6 1e6"/>
    <velocity name="base_yaw_vel" joint="base_yaw" kv="50000" forcerange="-1e6 1e6"/>
    <position name="leg_fl_length_pos" joint="leg_fl_length" kp="20000" kv="500" ctrlrange="0 0.15" forcerange="-5000 5000"/>
    <velocity name="wheel_fl_steer_vel" joint="wheel_fl_steer" kv="20" forcerange="-500 500"/>
    <velocity name="wheel_fl_drive_vel" joint="wheel_fl_drive" kv="20" forcerange="-500 500"/>
    <position name="leg_rl_length_pos" joint="leg_rl_length" kp="20000" kv="500" ctrlrange="0 0.15" forcerange="-5000 5000"/>
    <velocity name="wheel_rl_steer_vel" joint="wheel_rl_steer" kv="20" forcerange="-500 500"/>
    <velocity name="wheel_rl_drive_vel" joint="wheel_rl_drive" kv="20" forcerange="-500 500"/>
    <position name="leg_rr_length_pos" joint="leg_rr_length" kp="20000" kv="500" ctrlrange="0 0.15" forcerange="-5000 5000"/>
    <velocity name="wheel_rr_steer_vel" joint="wheel_rr_steer" kv="20" forcerange="-500 500"/>
    <velocity name="wheel_rr_drive_vel" joint="wheel_rr_drive" kv="20" forcerange="-500 500"/>
    <position name="leg_fr_length_pos" joint="leg_fr_length" kp="20000" kv="500" ctrlrange="0 0.15" forcerange="-5000 5000"/>
    <velocity name="wheel_fr_steer_vel" joint="wheel_fr_steer" kv="20" forcerange="-500 500"/>
    <velocity name="wheel_fr_drive_vel" joint="wheel_fr_drive" kv="20" forcerange="-500 500"/>
    <motor name="torso_1" joint="torso_1" ctrlrange="-300 300"/>
    <motor name="torso_2" joint="torso_2" ctrlrange="-600 600"/>
    <motor name="torso_3" joint="torso_3" ctrlrange="-400 400"/>
    <position name="head_pan_pos" joint="head_pan" kp="200" kv="10" ctrlrange="-1.570796 1.570796" forcerange="-30 30"/>
    <position name="head_tilt_pos" joint="head_tilt" kp="200" kv="10" ctrlrange="-0.785398 1.047198" forcerange="-30 30"/>
    <motor name="left_arm_1" joint="left_arm_1" ctrlrange="-176 176"/>
    <motor name="left_arm_2" joint="left_arm_2" ctrlrange="-176 176"/>
    <motor name="left_arm_3" joint="left_arm_3" ctrlrange="-100 100"/>
    <motor name="left_arm_4" joint="left_arm_4" ctrlrange="-100 100"/>
    <motor name="left_arm_5" joint="left_arm_5" ctrlrange="-100 100"/>
    <motor name="left_arm_6" joint="left_arm_6" ctrlrange="-38 38"/>
    <motor name="left_arm_7" joint="left_arm_7" ctrlrange="-38 38"/>
    <motor name="right_arm_1" joint="right_arm_1" ctrlrange="-176 176"/>
    <motor name="right_arm_2" joint="right_arm_2" ctrlrange="-176 176"/>
    <motor name="right_arm_3" joint="right_arm_3" ctrlrange="-100 100"/>
    <motor name="right_arm_4" joint="right_arm_4" ctrlrange="-100 100"/>
    <motor name="right_arm_5" joint="right_arm_5" ctrlrange="-100 100"/>
    <motor name="right_arm_6" joint="right_arm_6" ctrlrange="-38 38"/>
    <motor name="right_arm_7" joint="right_arm_7" ctrlrange="-38 38"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0 0 0.1 0 0 0.1 0 0 0.1 0 0 0.1 0 0 0 0.2 0.4 -0.6 0 0 0.505 -1.346 -1.167 -1.571 -0.73 -0.948 0.043 -0.505 -1.346 1.167 -1.571 0.73 -0.948 -0.043" ctrl="0 0 0 0.1 0 0 0.1 0 0 0.1 0 0 0.1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
