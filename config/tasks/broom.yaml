# "Sweep the floor!" -- Table 7.1 (right column), Sec. 7.1-7.3. Schema: ros_ws/src/task_planner/README.md.
# Table 7.1 frame of the broom, at the head: z up (the floor normal; pressing force limited to -10 N along
# z), x the sweeping direction, y along the head. Its soft rotation (10 Nm/rad about y) leaves the stick's
# inclination free. Both arms hold the broom (config/sim_broom.yaml: the right hand at the top of the stick,
# the left 0.324 m further down). Each hand's Cartesian task controls the same head frame, through its own
# arm: `broom` (right) moves it along the strokes, `broom_left` follows it with no offset. Each takes half of
# Table 7.1's stiffness, pressing limit and the broom's weight, so that the head feels Table 7.1's values;
# a disagreement of the two arms about the head's pose is an internal force of the grip, not a force on the
# floor. The right hand's frame is the broom's grasp frame turned by -125 deg about its y axis (the head's
# long axis), i.e. the sim's broom_tcp turned by -35 deg about y: z is the floor normal with the stick 55 deg
# from the vertical (it starts at 56.6 deg). Its origin is the middle of the head's lower edge, 3 cm along the
# head's x from the sim's broom_tcp: with the stick inclined, the head (a box square to the stick) rests on
# that edge, 2.46 cm below broom_tcp. The planner brings the frame to rest at the floor before pressing;
# at broom_tcp the edge met the floor halfway down that leg, near its peak speed: first touch 20.2 N up in
# process, 19 N up (|F| 24.4 N) in the DDS demo; on the edge 11.8 N in both
# (tests/test_ch7_broom_first_touch.py). The left hand's is the head seen from the left grasp at the start
# pose. Start: ./run.sh --task broom (loads config/sim_broom.yaml).
name: broom
description: "Sweep the floor! -- both hands on the broom, torso, base; pressed with at most 10 N"
actuators: [left_arm, right_arm, torso, base]
tools:
  broom:
    hand: right
    grasp_tcp: {position: [0.03, 0.0, 1.0], rpy: [0.0, -2.181661564992912, 0.0]}   # -125 deg
    mass: 0.35                               # half of the broom (stick 0.4 kg + head 0.3 kg, the sim's body)
    com: [0.0, 0.0, 0.675]                   # in the grasp frame [m]
  broom_left:                                # the same broom head, from the left hand (sim_broom.yaml's grip)
    hand: left
    grasp_tcp: {position: [-0.67575, 0.02053, 0.02166], rpy: [-2.28213, 0.42884, -2.69202]}
    mass: 0.35                               # the other half
    com: [-0.35075, -0.00010, -0.00007]      # the broom's centre of mass in the left grasp frame [m]
surfaces:
  floor_patch:                                       # in front of the robot, along the head's start heading
    position: [0.98, -0.33, 0.0]                       # (6.67 deg left of world x); the head starts at (1.17,
    rpy: [1.5707963267948966, 1.5707963267948966, 0.1164]   # -0.33), the wall below the window at x >= 1.27 m.
    size: [0.5, 0.4]                                   # x = -world z (into the floor), y = forward, z = right
hierarchy:                                   # Table 7.1 order
  name: broom
  projector_type: augmented_dynamic
  levels:
    - name: task_execution
      tasks:
        - {name: broom, type: cartesian_impedance, frame: broom,                  # half of Table 7.1 each:
           stiffness: [500, 250, 150, 100, 5, 250], damping_ratio: [0.7],         # (1000, 500, 300) N/m,
           force_min: [-.inf, -.inf, -5.0, -.inf, -.inf, -.inf],                  # (200, 10, 500) Nm/rad,
           force_max: [.inf, .inf, .inf, .inf, .inf, .inf],                       # z >= -10 N
           parameters: {feedforward: 1}}                                          # Sec. 2.2.1
        - {name: broom_left, type: cartesian_impedance, frame: broom_left,
           stiffness: [500, 250, 150, 100, 5, 250], damping_ratio: [0.7],
           force_min: [-.inf, -.inf, -5.0, -.inf, -.inf, -.inf],
           force_max: [.inf, .inf, .inf, .inf, .inf, .inf],
           parameters: {feedforward: 1}}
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
        - {name: left_arm_singularity, type: manipulability, frame: left_tcp,
           joints: [left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7],
           parameters: {threshold: 0.02, gain: 20.0}}
motion:
  broom:
    surface: floor_patch
    tool_rpy: [-1.5707963267948966, 0.0, 1.5707963267948966]   # tool z up, x forward (the patch's y)
    standoff: 0.05
    depth: 0.05                              # 2 x 150 N/m x 0.05 m = 15 N > 10 N: pressing at the limit
    speed: 0.1                               # at 0.2 m/s the head hops off the floor (up to 8 cm; contact 42 % -> 64 %)
    approach_speed: 0.15
    contact_speed: 0.05
    strokes:                                 # (y, z) on the floor: 44 cm pulled back toward the robot, pushed
      - line: [[0.22, -0.08], [-0.22, -0.08]]   # forward, pulled back, in lanes 8 cm apart. Pulled back past
      - line: [[-0.22, 0.0], [0.22, 0.0]]       # x ~ 1 m the right hand (top of the stick) nears the hip: the
      - line: [[0.22, 0.08], [-0.22, 0.08]]     # base backs off (Ch. 5 admittance) and the torso turns
    approach_alternatives:
      - []
      - [[-0.25, 0.0, -0.15]]                # re-planned: over a via point 25 cm up and 15 cm left
followers:
  broom_left: {leader: broom}                # no offset: the same head frame as the leader's
supervision:
  execution_level: task_execution
  thresholds: {approach: 0.1, contact: 2.0, execute: 2.0, retreat: 0.1}
  stall_time: 0.8
  settle_timeout: 6.0
reactions:
  local_minimum: {action: retry_approach, max_attempts: 1}
  timeout: {action: abort}
