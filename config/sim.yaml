# Parameters of the justin_sim node: `--ros-args --params-file config/sim.yaml`.
# The simulator parameters mirror justin_sim.SimConfig (declared once there, validated at start-up);
# units in brackets. The node-only parameters (mode .. grasp_distance) are the node's own.
justin_sim:
  ros__parameters:
    # --- simulator (justin_sim.SimConfig) ---
    scene: scene                 # scene | empty | robot, or a path to an MJCF file
    timestep: 0.001              # physics step [s] (1 kHz)
    steering_rate_limit: 2.0     # max steering rate of every wheel [rad/s]
    steering_gain: 20.0          # steering loop gain [1/s] (rate = gain * angle error, then limited)
    steering_margin: 0.97        # share of the limit given to the steering servo [-]
    steering_min_speed: 0.001    # below this wheel ground speed the steering angle is held [m/s]
    max_linear_speed: 1.0        # commanded base speed is clipped to this [m/s]
    max_angular_speed: 1.0       # commanded base yaw rate is clipped to this [rad/s]
    max_linear_accel: 1.0        # twist reference slew limit [m/s^2]
    max_angular_accel: 2.0       # twist reference slew limit [rad/s^2]
    base_kv_linear: 200000.0     # base velocity loop gain x, y [N s/m] (Sec. 5.1.1)
    base_kv_angular: 50000.0     # base velocity loop gain yaw [N m s/rad]
    base_ki: 20.0                # integral gain of the base velocity loop [1/s]
    base_integral_limit: 0.1     # anti-windup bound [m/s] / [rad/s]
    leg_speed_limit: 0.05        # leg length references move at most this fast [m/s]
    command_timeout: 0.1         # no valid command for this long [s sim time] -> safe policy, zero twist
    safe_policy: gravity_damping # gravity_damping | damping
    safe_damping: 20.0           # joint damping of the safe policy [N m s/rad]
    # --- node ---
    mode: realtime               # realtime | lockstep
    publish_rate: 1000.0         # state publish rate in realtime mode [Hz of sim time]
    real_time_factor: 1.0        # realtime: target sim time / wall time; <= 0 as fast as possible
    aux_decimation: 10           # publish tool poses and wrenches every N-th state
    lockstep_timeout: 0.5        # lockstep: wall time to wait for a step's command [s]
    diagnostics_period: 0.25     # /diagnostics period [s wall]
    odom_frame: odom
    base_frame: base_link
    initial_positions: [""]      # e.g. ["right_arm_6:0.4"]: set before the first step, then the tools attach
    attach_tools: [""]           # e.g. ["right:wiper"]
    grasp_distance: 0.05         # /{side}_hand/grasp reaches objects this close [m]
