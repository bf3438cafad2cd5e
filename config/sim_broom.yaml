# Start of the broom task ("Sweep the floor!", config/tasks/broom.yaml), loaded after config/sim.yaml.
# In the home pose the 1 m broom would stick forward through the window pane, so both hands start on the
# stick in a sweeping pose instead (torso, head and legs at home). Found by damped least-squares IK in
# MuJoCo, arms only: broom head (broom_tcp) at (1.05, 0, 0.12) m, stick in the x-z plane 50 deg from the
# vertical, head level across it; right grasp (the broom's grasp frame) at (0.284, 0, 0.763) m; left grasp
# 25 cm further down the stick, its x axis along the stick (broom.yaml's follower offset); no contact
# between the arms and the stick, every joint >= 0.42 rad inside its limits.
/justin_sim:
  ros__parameters:
    initial_positions: ["right_arm_1:-0.7054", "right_arm_2:-1.6708", "right_arm_3:0.7315",
                        "right_arm_4:-1.5322", "right_arm_5:-0.0722", "right_arm_6:0.0309",
                        "right_arm_7:0.8392",
                        "left_arm_1:-0.4059", "left_arm_2:-1.5483", "left_arm_3:-0.1206",
                        "left_arm_4:-0.5721", "left_arm_5:0.8123", "left_arm_6:-0.9120",
                        "left_arm_7:-0.0372"]
    attach_tools: ["right:broom"]
