# "Wipe the window!" -- Table 7.1 (centre column), Sec. 7.1-7.3. Schema: ros_ws/src/task_planner/README.md.
# Units: m, rad, s, N/m, Nm/rad, N, J, W. Frames: world x forward (to the window), y left, z up.
name: window
description: "Wipe the window! -- one arm, torso, base; wiper pressed with at most +10 N along tool x"
actuators: [right_arm, torso, base]          # Table 7.1 "one arm, torso, base"
tools:
  wiper:
    hand: right                              # welded to right_grasp (sim: attach_tools ['right:wiper'])
    grasp_tcp: {position: [0.0, 0.0, 0.27], rpy: [0.0, -1.5707963267948966, 0.0]}  # = sim wiper_tcp
    mass: 0.23                             # handle 0.15 kg + blade 0.08 kg (the sim's body)
    com: [0.0, 0.0, 0.1556522]             # in the grasp frame [m]
surfaces:                                    # object database (Sec. 7.1); x = normal INTO the surface
  window_pane:
    position: [1.29, 0.0, 1.3]               # front face of the pane (sim site window_center)
    rpy: [0.0, 0.0, 0.0]
    size: [1.1, 1.0]                         # extent along surface y, z
hierarchy:                                   # wbc_controller hierarchy schema; Table 7.1 task order
  name: window
  projector_type: augmented_dynamic
  levels:
    - name: task_execution
      tasks:
        - {name: wiper, type: cartesian_impedance, frame: wiper,   # tool frame -> sent on right_grasp
           stiffness: [100, 500, 1000, 500, 10, 10],                # Table 7.1, tool axes x, y, z
           damping_ratio: [0.7],
           force_min: [-.inf, -.inf, -.inf, -.inf, -.inf, -.inf],   # (-inf/+10, +-inf, +-inf) N
           force_max: [10.0, .inf, .inf, .inf, .inf, .inf],
           parameters: {feedforward: 1}}                            # Sec. 2.2.1: the strokes' inertial forces
    - name: safety
      tasks:
        - {name: self_collision, type: self_collision, damping_ratio: [1.0], parameters: {d0: 0.1, f_max: 50.0}}
        - {name: platform_collision, type: platform_collision, damping_ratio: [1.0],   # base off the table and
           parameters: {d0: 0.2, f_max: 200.0}}                                       # window (environment.yaml)
    - name: singularity
      tasks:
        - {name: right_arm_singularity, type: manipulability, frame: right_tcp,
           joints: [right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
           parameters: {threshold: 0.02, gain: 20.0}}
    - name: posture_and_limits
      tasks:
        - {name: posture, type: joint_impedance,
           joints: [torso_1, torso_2, torso_3,
                    left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7,
                    right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7],
           stiffness: [10.0], damping_ratio: [0.7]}   # soft: its null-space reaction on the base (below)
        - {name: end_stops, type: end_stops, stiffness: [100.0], parameters: {margin: 0.15}}
      # The posture's projected torque pushes the base by the force that would hold the wiper still
      # (wbc_controller README, "standing base"). As the strokes carry the arm 40 cm sideways, that
      # reaction reached 25 N at 20 Nm/rad, over the base's 15 N dead band: the base crept toward the
      # pane at 3 cm/s (6.3 cm over the first stroke) and the pressing force rose to 11.0-11.3 N. At
      # 10 Nm/rad: 1.4 cm over the first stroke, 7 cm over all three, the force within 9.5-10.7 N.
motion:
  wiper:
    surface: window_pane
    tool_rpy: [0.0, 0.0, 0.0]                # tool x = surface normal (pressing), blade (tool y) horizontal
    standoff: 0.08                           # in front of the pane before/after contact
    depth: 0.15                              # reference 15 cm behind the pane (Sec. 7.3): 100 N/m x 0.15 m > 10 N
    speed: 0.12                              # mean speed along the strokes
    approach_speed: 0.15
    contact_speed: 0.05
    strokes:                                 # (y, z) on the pane; the right half, three horizontal passes
      - line: [[0.05, 0.2], [-0.35, 0.2]]
      - line: [[-0.35, 0.0], [0.05, 0.0]]
      - line: [[0.05, -0.2], [-0.35, -0.2]]
    approach_alternatives:                   # re-planned approaches (via points, surface frame)
      - []
      - [[-0.35, -0.3, -0.3]]                # from below-right, 35 cm in front of the pane
supervision:                                 # Sec. 7.2 storage-function supervision
  execution_level: task_execution
  thresholds: {approach: 0.1, contact: 2.0, execute: 2.0, retreat: 0.1}   # [J]
  rate_window: 0.2
  stall_rate: 0.05
  stall_time: 0.8
  converged_hold: 0.2
  settle_timeout: 6.0
  conflict_levels:
    singularity: {threshold: 0.5, rise_rate: 0.2}
reactions:
  local_minimum: {action: retry_approach, max_attempts: 1}
  conflict: {action: relax, task: wiper, parameter: stiffness, factor: 0.5, max_attempts: 1}
  timeout: {action: abort}
transition_time: 0.5
