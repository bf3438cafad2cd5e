# Specification of one task as the planner sends it.
string name                 # unique within the hierarchy
string type                 # task type, e.g. "cartesian_impedance", "joint_impedance", "end_stops"
string frame                # controlled frame (tool frame, TCP), empty if not applicable
string reference_frame      # frame the goal and stiffness are expressed in, empty = world
float64[] stiffness         # per task axis; Cartesian: [x y z] [N/m] then [rx ry rz] [Nm/rad]
float64[] damping_ratio     # per task axis, dimensionless
float64[] force_min         # per-axis lower force/torque limit [N, Nm]; -inf = unlimited
float64[] force_max         # per-axis upper force/torque limit [N, Nm]; +inf = unlimited
string[] joints             # joints the task acts on (joint-space tasks), empty = all
diagnostic_msgs/KeyValue[] parameters  # type-specific parameters, values as YAML scalars
