"""task_planner package."""
