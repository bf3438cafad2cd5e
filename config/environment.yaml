# The controller's world model: static obstacles the platform collision avoidance keeps the base
# away from (Fig. 6.3). Schema: wbc_controller/environment.py. Boxes in the odometry frame (the
# simulator's world at start-up): extents = full side lengths [m], position = centre [m], yaw [rad].
# The robot moves on the floor, so each obstacle is the box of its footprint from the floor up
# (the platform must not pass under the table top: the torso would hit it). Matches
# ros_ws/src/justin_sim/justin_sim/models/scene.xml.
environment:
  obstacles:
    - {name: table, extents: [0.8, 0.6, 0.72], position: [0.35, -1.05, 0.36]}
    - {name: window, extents: [0.12, 1.3, 1.9], position: [1.33, 0.0, 0.95]}   # pane and frame
