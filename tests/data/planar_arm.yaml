# A robot from a URDF with its own YAML (no code changes): planar base + 4-DOF arm.
robot:
  name: planar_arm
  model_file: planar_arm.urdf
  base: {type: planar, joints: [base_x, base_y, base_yaw]}
  joint_groups: {arm: [j1, j2, j3, j4]}
  tool_frames: {tcp: tool}
  collision:
    geom_prefix: ""                  # Pinocchio's URDF parser names collision geometries <link>_<k>
    exclude_pairs: [[base_link_0, link1_0], [link1_0, link2_0]]
