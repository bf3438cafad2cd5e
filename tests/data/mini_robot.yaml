# Test robot for the wbc_controller unit tests (tests/data/mini_robot.xml).
robot:
  name: mini_robot
  model_file: mini_robot.xml
  base:
    type: planar
    joints: [base_x, base_y, base_yaw]
  locked_joints: {leg_1: 0.0, steer_1: 0.0, drive_1: 0.0, head_pan: 0.0}
  couplings:
    - joint: torso_4
      terms: {torso_2: -1.0, torso_3: -1.0}
      offset: 0.0
  joint_groups:
    base: [base_x, base_y, base_yaw]
    torso: [torso_1, torso_2, torso_3]
    left_arm: [left_arm_1, left_arm_2, left_arm_3]
    right_arm: [right_arm_1, right_arm_2, right_arm_3]
    upper_body: [torso_1, torso_2, torso_3, left_arm_1, left_arm_2, left_arm_3,
                 right_arm_1, right_arm_2, right_arm_3]
  tool_frames: {left_tcp: left_tcp, right_tcp: right_tcp}
  collision:
    geom_prefix: col_
    exclude_pairs:
      - [col_torso_2, col_torso_3]
      - [col_torso_3, col_chest]
      - [col_chest, col_*_upper]
  torso:
    joints: [torso_2, torso_3]
    lengths: [0.3, 0.3]
  platform:
    wheels:
      - {name: w1, position: [0.35, 0.35], leg_direction: [0.7071, 0.7071]}
      - {name: w2, position: [-0.35, 0.35], leg_direction: [-0.7071, 0.7071]}
      - {name: w3, position: [-0.35, -0.35], leg_direction: [-0.7071, -0.7071]}
      - {name: w4, position: [0.35, -0.35], leg_direction: [0.7071, -0.7071]}
