# Parameters of the wbc_controller node: `--ros-args --params-file config/controller.yaml`.
# Declared once in wbc_controller/controller_node.py (PARAMETERS), validated at start-up.
wbc_controller:
  ros__parameters:
    robot_yaml: config/robots/justin.yaml                   # relative to the working directory
    hierarchy_file: config/hierarchies/justin_default.yaml  # Fig. 6.3
    environment_file: config/environment.yaml               # obstacles of the platform collision avoidance
    admittance_mass: [150.0, 150.0, 30.0]      # M_adm (5.1) [kg, kg, kg m^2]
    admittance_damping: [600.0, 600.0, 120.0]  # D_adm (5.1) [kg/s, kg/s, kg m^2/s]
    coupling_compensation: true                # (5.14)
    joint_damping: 2.0                         # [N m s/rad], on the lowest level (Fig. 6.3)
    friction_compensation: true                # + D q_dot, D = the model file's joint damping
    torque_limit_joints: [torso_1, torso_2, torso_3,
                          left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7,
                          right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7]
    torque_limit_values: [300.0, 600.0, 400.0,                              # justin_sim README
                          176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0,    # DLR LWR III
                          176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0]
    default_torque_limit: 100.0
    max_base_speed: [0.6, 0.8]                 # [m/s, rad/s]
    max_base_accel: [1.0, 2.0]                 # [m/s^2, rad/s^2]
    transition_time: 0.5                       # [s]
    base_force_threshold: [15.0, 12.0]         # base moves only above this force [N, N m] (Sec. 6.2 #3)
    formulation: projector_stack               # projector_stack (Ch. 4) | multi_level (Sec. 5.2)
    platform_singularity: true                 # keep the ICR off the steering axes, legs give way (Sec. 3.2)
    platform_field: [0.2, 2.0]                 # d0 [m], F_max [N] of the ICR field (3.8)-(3.10)
    control_period: 0.001                      # [s]
    state_timeout: 0.05                        # watchdog [s wall]
    hold_damping: 5.0                          # [N m s/rad]
    publish_decimation: 10
    base_frame: base_link
