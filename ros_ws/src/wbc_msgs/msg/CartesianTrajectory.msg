# A time-parameterized trajectory for one tool frame; the controller interpolates between points.
std_msgs/Header header      # stamp: start time; frame_id: reference frame (empty = world)
string task                 # name of the Cartesian task whose goal this trajectory drives
CartesianTrajectoryPoint[] points
