# Start of the broom task ("Sweep the floor!", config/tasks/broom.yaml), loaded after config/sim.yaml.
# In the home pose the 1 m broom would stick forward through the window pane, so the right hand starts in a
# sweeping pose instead (torso, left arm, head and legs at home). Found by damped least-squares IK in MuJoCo,
# right arm only: broom head (broom_tcp) at (1.05, -0.35, 0.12) m, stick in the x-z plane 55 deg from the
# vertical, head level across it; the right grasp (the broom's grasp frame) is then at (0.231, -0.35, 0.694) m.
# Every pair of the controller's collision model is >= 0.144 m apart (d0 of broom.yaml: 0.1 m), every joint
# >= 0.5 rad inside its limits, and the stick touches nothing but the hand.
/justin_sim:
  ros__parameters:
    initial_positions: ["right_arm_1:-0.8063", "right_arm_2:-0.9918", "right_arm_3:0.9315",
                        "right_arm_4:-1.5903", "right_arm_5:0.3626", "right_arm_6:-0.4780",
                        "right_arm_7:0.6117"]
    attach_tools: ["right:broom"]
