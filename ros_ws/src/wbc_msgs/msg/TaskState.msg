# State of one task inside the running hierarchy.
string name                     # task name from the hierarchy specification
string type                     # task type, e.g. "cartesian_impedance", "self_collision"
uint32 level                    # priority level, 0 = highest
float64 activation              # activation in [0, 1] (Sec. 4.4; 1 for bilateral tasks)
float64 error_norm              # norm of the task error [m or rad, mixed for 6-D tasks]
float64 potential               # task potential V [J]
float64 projected_torque_ratio  # ||tau_projected|| / ||tau_unprojected|| in [0, 1]
