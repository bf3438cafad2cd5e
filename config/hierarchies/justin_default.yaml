# The default whole-body hierarchy of Fig. 6.3 (Sec. 6.2), highest priority first.
# Schema: wbc_controller/hierarchy_spec.py (mirrors wbc_msgs/HierarchySpec). Units: stiffness
# [N/m] x3 then [Nm/rad] x3 for Cartesian tasks, [Nm/rad] for joint tasks; limits [N], [Nm].
name: justin_default
projector_type: augmented_dynamic
levels:
  - name: safety_and_task_execution      # tight, strong repulsion shares the top level with the task
    tasks:
      - {name: self_collision_strong, type: self_collision, damping_ratio: [1.0],
         parameters: {d0: 0.06, f_max: 100.0}}
      - {name: platform_collision_strong, type: platform_collision, damping_ratio: [1.0],
         parameters: {d0: 0.08, f_max: 400.0}}   # obstacles: the controller's environment_file
      - {name: right_tcp, type: cartesian_impedance, frame: right_tcp,
         stiffness: [500, 500, 500, 50, 50, 50], damping_ratio: [0.7]}
      - {name: left_tcp, type: cartesian_impedance, frame: left_tcp,
         stiffness: [500, 500, 500, 50, 50, 50], damping_ratio: [0.7]}
  - name: extended_avoidance             # weaker, largely extended fields
    tasks:
      - {name: self_collision_soft, type: self_collision, damping_ratio: [1.0],
         parameters: {d0: 0.15, f_max: 25.0}}
      - {name: platform_collision_soft, type: platform_collision, damping_ratio: [1.0],
         parameters: {d0: 0.25, f_max: 60.0}}
  - name: constraints_and_optimization   # singularities, end stops, torso workspace and posture
    tasks:
      - {name: right_arm_singularity, type: manipulability, frame: right_tcp,
         joints: [right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
         parameters: {threshold: 0.02, gain: 20.0}}
      - {name: left_arm_singularity, type: manipulability, frame: left_tcp,
         joints: [left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7],
         parameters: {threshold: 0.02, gain: 20.0}}
      - {name: end_stops, type: end_stops, stiffness: [100.0], parameters: {margin: 0.15}}
      - {name: torso_impedance, type: joint_impedance, joints: [torso_1, torso_2, torso_3],
         stiffness: [200.0], damping_ratio: [0.7]}
      - {name: arm_posture, type: joint_impedance,
         joints: [left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7,
                  right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
         stiffness: [10.0], damping_ratio: [0.7]}
