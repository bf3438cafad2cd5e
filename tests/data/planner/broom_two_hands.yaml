# Test data: the broom held with both hands (the left hand a follower 25 cm down the stick, stick 50 deg from
# the vertical). Not the shipped config/tasks/broom.yaml: in this grip the right forearm is inside the
# controller's torso collision volumes (distance -0.096 m), and the self-collision avoidance then drives the
# whole robot into another configuration. Used by the follower tests of tests/test_planner_*.py.
# "Sweep the floor!" -- Table 7.1 (right column), Sec. 7.1-7.3. Schema: ros_ws/src/task_planner/README.md.
# Table 7.1 frame of the broom, at the head: z up (the floor normal; pressing force limited to -10 N along
# z), x the sweeping direction, y along the head. Its soft rotation (10 Nm/rad about y) leaves the stick's
# inclination free. The frame is fixed to the broom with the stick 50 deg from the vertical (the start pose
# of the first two-handed try): the broom's grasp frame turned by -130 deg about its y axis (the head's long
# axis); this frame is the sim's broom_tcp (x along the stick, into the floor) turned by -40 deg about y.
# The left hand holds the stick 25 cm below the right hand (hand-tool contacts are excluded in the sim, so
# the second hand guides without a second weld).
name: broom
description: "Sweep the floor! -- both arms, torso, base; broom pressed with at most 10 N"
actuators: [left_arm, right_arm, torso, base]
tools:
  broom:
    hand: right
    grasp_tcp: {position: [0.0, 0.0, 1.0], rpy: [0.0, -2.2689280275926285, 0.0]}   # -130 deg
    mass: 0.7                                # stick 0.4 kg + head 0.3 kg (the sim's broom body)
    com: [0.0, 0.0, 0.675]                   # in the grasp frame [m]
surfaces:
  floor_patch:
    position: [1.05, 0.0, 0.0]                         # in front of the robot, where the head starts
    rpy: [1.5707963267948966, 1.5707963267948966, 0.0]   # x = -world z (into the floor), y = world x
    size: [0.4, 0.4]
hierarchy:                                   # Table 7.1 order
  name: broom
  projector_type: augmented_dynamic
  levels:
    - name: task_execution
      tasks:
        - {name: broom, type: cartesian_impedance, frame: broom,
           stiffness: [1000, 500, 300, 200, 10, 500], damping_ratio: [0.7],       # Table 7.1
           force_min: [-.inf, -.inf, -10.0, -.inf, -.inf, -.inf], force_max: [.inf, .inf, .inf, .inf, .inf, .inf]}
        - {name: left_hand, type: cartesian_impedance, frame: left_grasp,
           stiffness: [300, 300, 300, 20, 20, 20], damping_ratio: [0.7]}
    - name: safety
      tasks:
        - {name: self_collision, type: self_collision, damping_ratio: [1.0], parameters: {d0: 0.1, f_max: 50.0}}
        - {name: platform_collision, type: platform_collision, damping_ratio: [1.0],   # base off the table and
           parameters: {d0: 0.2, f_max: 200.0}}                                       # window (environment.yaml)
    - name: posture_and_limits
      tasks:
        - {name: posture, type: joint_impedance,
           joints: [torso_1, torso_2, torso_3,
                    left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7,
                    right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
           stiffness: [20.0], damping_ratio: [0.7]}
        - {name: end_stops, type: end_stops, stiffness: [100.0], parameters: {margin: 0.15}}
    - name: singularity
      tasks:
        - {name: right_arm_singularity, type: manipulability, frame: right_tcp,
           joints: [right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
           parameters: {threshold: 0.02, gain: 20.0}}
motion:
  broom:
    surface: floor_patch
    tool_rpy: [-1.5707963267948966, 0.0, 1.5707963267948966]   # tool = world axes: z up, x forward
    standoff: 0.05
    depth: 0.05                              # 300 N/m x 0.05 m = 15 N > 10 N: pressing at the limit
    speed: 0.1                               # at 0.2 m/s the head lifted off in the forward strokes (contact 43 % -> 61 %)
    approach_speed: 0.15
    contact_speed: 0.05
    strokes:                                 # (y = world x, z = -world y) on the floor: forward and back
      - line: [[-0.1, -0.1], [0.1, -0.1]]
      - line: [[0.1, 0.0], [-0.1, 0.0]]
      - line: [[-0.1, 0.1], [0.1, 0.1]]
    approach_alternatives:
      - []
      - [[-0.3, -0.3, 0.0]]
followers:
  left_hand:
    leader: broom
    offset: {position: [0.0, 0.0, 0.25], rpy: [0.0, -1.5707963267948966, 2.0943951023931953]}   # in right_grasp:
    # 25 cm down the stick, turned 120 deg about it and -90 deg about y: the left hand's x axis points down the stick
supervision:
  execution_level: task_execution
  thresholds: {approach: 0.1, contact: 2.0, execute: 2.0, retreat: 0.1}
  stall_time: 0.8
  settle_timeout: 6.0
reactions:
  local_minimum: {action: retry_approach, max_attempts: 1}
  timeout: {action: abort}
