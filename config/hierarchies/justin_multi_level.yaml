# A hierarchy for the multi-level compliance formulation (Sec. 5.2, formulation: multi_level):
# tasks with fixed rows above the last level; the last level takes the remaining null space.
name: justin_multi_level
projector_type: augmented_dynamic    # used only by the projector_stack formulation
levels:
  - name: right_tcp
    tasks:
      - {name: right_tcp, type: cartesian_impedance, frame: right_tcp,
         stiffness: [500, 500, 500, 50, 50, 50], damping_ratio: [0.7]}
  - name: left_tcp
    tasks:
      - {name: left_tcp, type: cartesian_impedance, frame: left_tcp,
         stiffness: [300, 300, 300, 30, 30, 30], damping_ratio: [0.7]}
  - name: posture
    tasks:
      - {name: posture, type: joint_impedance,
         joints: [torso_1, torso_2, torso_3,
                  left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7,
                  right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
         stiffness: [20.0], damping_ratio: [0.7]}
