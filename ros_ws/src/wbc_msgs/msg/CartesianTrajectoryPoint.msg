# One point of a time-parameterized tool-frame trajectory.
builtin_interfaces/Duration time_from_start  # time of this point relative to header.stamp
geometry_msgs/Pose pose                       # desired pose of the frame in reference_frame [m]
geometry_msgs/Twist twist                     # desired twist in reference_frame [m/s, rad/s]
