# State of the running task hierarchy. Published by wbc_controller.
std_msgs/Header header
string name                 # hierarchy name
string projector_type       # e.g. "successive_dynamic", "augmented_static", "multi_level_compliance"
float64 cycle_time          # duration of the last control cycle, state to command [s] (its report comes after)
float64 transition_progress # progress of a running hierarchy switch in [0, 1]; 1 = none running
TaskState[] tasks
