# One priority level of a hierarchy.
string name
TaskSpec[] tasks
