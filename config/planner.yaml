# Parameters of the task_planner node: `--ros-args --params-file config/planner.yaml`.
# Declared once in task_planner/planner_node.py (PARAMETERS), validated at start-up.
task_planner:
  ros__parameters:
    robot_yaml: config/robots/justin.yaml   # joint groups and frames a task may name
    task_directory: config/tasks            # task_name goals: <task_directory>/<name>.yaml
    feedback_rate: 5.0                      # ExecuteTask feedback [Hz, wall]
    service_timeout: 10.0                   # /set_hierarchy availability and answer [s, wall]
    ready_timeout: 20.0                     # hierarchy switch done + first TCP poses [s, wall]
    storage_timeout: 10.0                   # abort when /storage_functions stop [s, wall]
