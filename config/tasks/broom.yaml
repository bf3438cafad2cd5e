# "Sweep the floor!" -- Table 7.1 (right column), Sec. 7.1-7.3. Schema: ros_ws/src/task_planner/README.md.
# Table 7.1 frame of the broom, at the head: z up (the floor normal; pressing force limited to -10 N along
# z), x the sweeping direction, y along the head. Its soft rotation (10 Nm/rad about y) leaves the stick's
# inclination free. The frame is fixed to the broom with the stick 55 deg from the vertical (the start pose
# of config/sim_broom.yaml): the broom's grasp frame turned by -125 deg about its y axis (the head's long
# axis); this frame is the sim's broom_tcp (x along the stick, into the floor) turned by -35 deg about y.
# One hand: no two-handed grip was found that the arms reach with the stick clear of the controller's
# collision volumes (d0 = 0.1 m); the left arm takes part through the lower levels (posture, end stops,
# self-collision). Start: ./run.sh --task broom (loads config/sim_broom.yaml).
name: broom
description: "Sweep the floor! -- right hand on the broom (left arm in the lower levels), torso, base; pressed with at most 10 N"
actuators: [left_arm, right_arm, torso, base]
tools:
  broom:
    hand: right
    grasp_tcp: {position: [0.0, 0.0, 1.0], rpy: [0.0, -2.181661564992912, 0.0]}    # -125 deg
    mass: 0.7                                # stick 0.4 kg + head 0.3 kg (the sim's broom body)
    com: [0.0, 0.0, 0.675]                   # in the grasp frame [m]
surfaces:
  floor_patch:
    position: [1.05, -0.35, 0.0]                       # in front of the right hand, where the head starts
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
           force_min: [-.inf, -.inf, -10.0, -.inf, -.inf, -.inf], force_max: [.inf, .inf, .inf, .inf, .inf, .inf],
           parameters: {feedforward: 1}}                                     # Sec. 2.2.1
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
    speed: 0.1                               # at 0.2 m/s the head hops off the floor (up to 8 cm; contact 42 % -> 64 %)
    approach_speed: 0.15
    contact_speed: 0.05
    strokes:                                 # (y = world x, z = -world y) on the floor: forward and back
      - line: [[-0.1, -0.1], [0.1, -0.1]]
      - line: [[0.1, 0.0], [-0.1, 0.0]]
      - line: [[-0.1, 0.1], [0.1, 0.1]]
    approach_alternatives:
      - []
      - [[-0.3, -0.3, 0.0]]
supervision:
  execution_level: task_execution
  thresholds: {approach: 0.1, contact: 2.0, execute: 2.0, retreat: 0.1}
  stall_time: 0.8
  settle_timeout: 6.0
reactions:
  local_minimum: {action: retry_approach, max_attempts: 1}
  timeout: {action: abort}
