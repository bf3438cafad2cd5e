# Rollin'-Justin-like robot for the whole-body impedance controller (wbc_controller.model).
# Schema: wbc_controller/model/config.py.  Units: m, rad, unless stated otherwise.
robot:
  name: justin
  model_file: ../../ros_ws/src/justin_sim/justin_sim/models/justin.xml   # relative to this file
  base:
    type: planar                       # r = (x, y, yaw), Sec. 5.1.1
    joints: [base_x, base_y, base_yaw]
  # Removed from the controller's coordinates (wheels: velocity-controlled base; legs: locked at
  # mid stroke; head: position-controlled pan-tilt, Table 2.1).
  locked_joints:
    leg_fl_length: 0.075
    leg_rl_length: 0.075
    leg_rr_length: 0.075
    leg_fr_length: 0.075
    wheel_fl_steer: 0.0
    wheel_rl_steer: 0.0
    wheel_rr_steer: 0.0
    wheel_fr_steer: 0.0
    wheel_fl_drive: 0.0
    wheel_rl_drive: 0.0
    wheel_rr_drive: 0.0
    wheel_fr_drive: 0.0
    head_pan: 0.0
    head_tilt: 0.0
  couplings:                           # tendon-coupled torso, q_t2 + q_t3 + q_t4 = 0 (3.41)
    - joint: torso_4
      terms: {torso_2: -1.0, torso_3: -1.0}
      offset: 0.0
  joint_groups:
    base: [base_x, base_y, base_yaw]
    torso: [torso_1, torso_2, torso_3]
    left_arm: [left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7]
    right_arm: [right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7]
    upper_body: [torso_1, torso_2, torso_3,
                 left_arm_1, left_arm_2, left_arm_3, left_arm_4, left_arm_5, left_arm_6, left_arm_7,
                 right_arm_1, right_arm_2, right_arm_3, right_arm_4, right_arm_5, right_arm_6, right_arm_7]
  tool_frames:
    left_tcp: left_tcp
    right_tcp: right_tcp
    left_grasp: left_grasp
    right_grasp: right_grasp
    torso_center: torso_center
  joint_limits:                        # Table 3.2 (q_t1 in [-140, 200] deg); others from the MJCF
    torso_1: [-2.443461, 3.490659]
  collision:
    geom_prefix: col_
    platform_volumes: [col_base*]        # the base and its wheels: kept off obstacles (Fig. 6.3)
    # Pairs that touch by design or cannot collide (neighbouring links of a chain, the base
    # volumes among themselves).  fnmatch patterns; both orders are excluded.
    exclude_pairs:
      - [col_base*, col_base*]
      - [col_base*, col_torso_hip]
      - [col_torso_hip, col_torso_lower]
      - [col_torso_lower, col_torso_upper]
      - [col_torso_upper, col_chest]
      - [col_chest, col_neck]
      - [col_neck, col_head]
      - [col_chest, col_*_shoulder]
      - [col_chest, col_*_upperarm]
      - [col_neck, col_*_shoulder]
      - [col_*_shoulder, col_*_upperarm]
      - [col_left_upperarm, col_left_upperarm_lower]
      - [col_right_upperarm, col_right_upperarm_lower]
      - [col_left_upperarm_lower, col_left_elbow]
      - [col_right_upperarm_lower, col_right_elbow]
      - [col_left_elbow, col_left_forearm]
      - [col_right_elbow, col_right_forearm]
      - [col_left_forearm, col_left_wrist]
      - [col_right_forearm, col_right_wrist]
      - [col_left_wrist, col_left_palm]
      - [col_right_wrist, col_right_palm]
      - [col_left_wrist, col_left_fingers]
      - [col_right_wrist, col_right_fingers]
      # two links apart, closer than d0 = 0.15 m at the neutral pose by construction
      - [col_left_forearm, col_left_palm]
      - [col_right_forearm, col_right_palm]
      - [col_left_forearm, col_left_fingers]
      - [col_right_forearm, col_right_fingers]
      - [col_left_upperarm, col_left_elbow]
      - [col_right_upperarm, col_right_elbow]
      - [col_left_upperarm_lower, col_left_forearm]
      - [col_right_upperarm_lower, col_right_forearm]
      - [col_base, col_torso_lower]
      - [col_torso_hip, col_torso_upper]
      - [col_torso_upper, col_*_shoulder]
      - [col_head, col_*_shoulder]
  torso:                               # (3.42): torso_2 -> torso_3 -> chest joint offsets in the MJCF
    joints: [torso_2, torso_3]
    lengths: [0.28, 0.28]
  platform:                            # wheel steering axes at the locked leg length (Fig. 3.7)
    # steer axis = leg origin (0.183848, 0.183848) + 0.12 along the leg at lambda = 0.075
    wheels:
      - {name: fl, position: [0.322, 0.322], leg_direction: [0.707107, 0.707107]}
      - {name: rl, position: [-0.322, 0.322], leg_direction: [-0.707107, 0.707107]}
      - {name: rr, position: [-0.322, -0.322], leg_direction: [-0.707107, -0.707107]}
      - {name: fr, position: [0.322, -0.322], leg_direction: [0.707107, -0.707107]}
