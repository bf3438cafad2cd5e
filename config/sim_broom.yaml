# Start of the broom task ("Sweep the floor!", config/tasks/broom.yaml), loaded after config/sim.yaml.
# Table 7.1 sweeps with both arms: the right hand holds the broom at the top of its stick, the left hand
# 0.324 m further down with its x axis along the stick; both are welded to it (justin_sim attaches the
# second hand where it is, closing the loop through the arms). In the home pose the 1 m broom would stick
# forward through the window pane, so torso and both arms start in a sweeping pose (head and legs at home).
# Found by an IK search in the null space of the grip that maximised the smallest distance of the
# controller's collision pairs, then the right hand rolled about the stick (33 deg) until the head lies
# level: broom head (broom_tcp) at (1.170, -0.330, 0.120) m, stick 56.6 deg from the vertical and 6.7 deg
# left of the x axis, Table 7.1 frame z 1.6 deg from the vertical (about the head's long axis, the soft
# 10 Nm/rad). Every pair of the controller's collision model is >= 0.101 m apart (d0 of broom.yaml:
# 0.1 m), every joint >= 0.58 rad inside its limits, and the stick touches nothing but the hands.
/justin_sim:
  ros__parameters:
    initial_positions: ["torso_1:-1.0893", "torso_2:-0.0885", "torso_3:1.0986", "torso_4:-1.0101",
                        "left_arm_1:-0.1743", "left_arm_2:-1.3596", "left_arm_3:1.6887", "left_arm_4:0.6101",
                        "left_arm_5:1.1087", "left_arm_6:0.7472", "left_arm_7:-0.2418",
                        "right_arm_1:0.2783", "right_arm_2:-1.5094", "right_arm_3:0.3655",
                        "right_arm_4:-1.2390", "right_arm_5:0.2370", "right_arm_6:0.3053",
                        "right_arm_7:-0.0981"]
    attach_tools: ["right:broom", "left:broom"]
