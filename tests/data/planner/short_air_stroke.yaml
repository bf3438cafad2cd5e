# VALID short task for the node-level test (tests/test_planner_node.py): the window parameterization
# of Table 7.1 on a virtual "surface" in free air 4 cm in front of the wiper's home pose (no contact),
# one 5 cm stroke; every phase takes well under a second of sim time.
name: short_air_stroke
description: "node test: one short stroke in the air with the wiper (right hand)"
actuators: [right_arm, torso, base]
tools:
  wiper:
    hand: right
    grasp_tcp: {position: [0.0, 0.0, 0.27], rpy: [0.0, -1.5707963267948966, 0.0]}
surfaces:
  air:
    position: [0.7757, -0.3128, 0.8891]      # home wiper_tcp + 4 cm along its x
    rpy: [0.6229, -0.2333, -0.0947]          # = home wiper_tcp orientation: no turn in the approach
    size: [0.2, 0.2]
hierarchy:
  name: short_air_stroke
  projector_type: augmented_dynamic
  levels:
    - name: task_execution
      tasks:
        - {name: wiper, type: cartesian_impedance, frame: wiper,
           stiffness: [100, 500, 1000, 500, 10, 10], damping_ratio: [0.7],
           force_min: [-.inf, -.inf, -.inf, -.inf, -.inf, -.inf], force_max: [10.0, .inf, .inf, .inf, .inf, .inf]}
    - name: posture
      tasks:
        - {name: posture, type: joint_impedance,
           joints: [torso_1, torso_2, torso_3,
                    left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7,
                    right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
           stiffness: [20.0], damping_ratio: [0.7]}
motion:
  wiper:
    surface: air
    standoff: 0.02
    depth: 0.0
    speed: 0.1
    approach_speed: 0.1
    contact_speed: 0.1
    strokes:
      - line: [[0.0, 0.0], [0.05, 0.0]]
supervision:
  execution_level: task_execution
  thresholds: {approach: 0.1, contact: 0.1, execute: 0.1, retreat: 0.1}
  rate_window: 0.2
  stall_rate: 0.05
  stall_time: 0.5
  converged_hold: 0.2
  settle_timeout: 3.0
reactions:
  local_minimum: {action: abort}
  timeout: {action: abort}
transition_time: 0.3
