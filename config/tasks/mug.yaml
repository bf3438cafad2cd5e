# "Clean the mug!" -- Table 7.1 (left column), Sec. 7.1-7.3. Schema: ros_ws/src/task_planner/README.md.
# The mug stands on the table (a hollow cup, inner radius 4.5 cm, 10 cm deep); the left hand's Cartesian
# task holds its pose (the thesis' mug-holding hand) while the sponge, pressed onto the cup's bottom,
# circles on it.
name: mug
description: "Clean the mug! -- both arms, torso; sponge pressed onto the mug's bottom, circling; force limits +-20 N"
actuators: [left_arm, right_arm, torso]      # Table 7.1 "both arms, torso" (no base)
tools:
  sponge:
    hand: right
    grasp_tcp: {position: [0.0, 0.0, 0.13], rpy: [0.0, -1.5707963267948966, 0.0]}  # = sim sponge_tcp
    mass: 0.07                             # holder 0.05 kg + pad 0.02 kg (the sim's body)
    com: [0.0, 0.0, 0.06]                  # in the grasp frame [m]
surfaces:
  mug_bottom:
    position: [0.45, -0.95, 0.7305]          # inside the cup on its bottom plate: 10 cm below the sim's mug_rim
    rpy: [0.0, 1.5707963267948966, 0.0]      # x = down, into the bottom
    size: [0.07, 0.07]                       # inner diameter 9 cm minus a margin
hierarchy:                                   # Table 7.1 order
  name: mug
  projector_type: augmented_dynamic
  levels:
    - name: task_execution
      tasks:
        - {name: sponge, type: cartesian_impedance, frame: sponge,
           stiffness: [400, 400, 800, 30, 30, 60], damping_ratio: [0.7],          # Table 7.1
           force_min: [-20, -20, -20, -.inf, -.inf, -.inf], force_max: [20, 20, 20, .inf, .inf, .inf],
           parameters: {feedforward: 1}}                                         # Sec. 2.2.1
        - {name: left_hand, type: cartesian_impedance, frame: left_tcp,
           stiffness: [400, 400, 800, 30, 30, 60], damping_ratio: [0.7],
           force_min: [-20, -20, -20, -.inf, -.inf, -.inf], force_max: [20, 20, 20, .inf, .inf, .inf],
           parameters: {feedforward: 1}}                                         # Sec. 2.2.1
    - name: posture
      tasks:
        - {name: posture, type: joint_impedance,
           joints: [torso_1, torso_2, torso_3,
                    left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7,
                    right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
           stiffness: [20.0], damping_ratio: [0.7]}
    - name: end_stops
      tasks:
        - {name: end_stops, type: end_stops, stiffness: [100.0], parameters: {margin: 0.15}}
    - name: singularity
      tasks:
        - {name: right_arm_singularity, type: manipulability, frame: right_tcp,
           joints: [right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
           parameters: {threshold: 0.02, gain: 20.0}}
        - {name: left_arm_singularity, type: manipulability, frame: left_tcp,
           joints: [left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7],
           parameters: {threshold: 0.02, gain: 20.0}}
motion:
  sponge:
    surface: mug_bottom
    tool_rpy: [0.0, 0.0, 0.0]                # sponge x (pressing) down into the bottom
    standoff: 0.16                           # 6 cm above the rim: in and out along the cup's axis
    depth: 0.02                              # reference 2 cm behind the bottom (Sec. 7.3): 400 N/m x 0.02 m = 8 N
    speed: 0.08
    approach_speed: 0.12
    contact_speed: 0.04
    strokes:
      - circle: {center: [0.0, 0.0], radius: 0.015, turns: 3}   # pad half-diagonal 2.5 cm, inner radius 4.5 cm
    approach_alternatives:
      - []
      - [[-0.25, 0.0, -0.15]]                # from above, 15 cm towards the robot
supervision:
  execution_level: task_execution
  thresholds: {approach: 0.1, contact: 0.5, execute: 0.5, retreat: 0.1}
  stall_time: 0.8
  settle_timeout: 6.0
  conflict_levels:
    posture: {threshold: 20.0, rise_rate: 1.0}
reactions:
  local_minimum: {action: retry_approach, max_attempts: 1}
  conflict: {action: relax, task: posture, parameter: stiffness, factor: 0.5, max_attempts: 2}
  timeout: {action: abort}
