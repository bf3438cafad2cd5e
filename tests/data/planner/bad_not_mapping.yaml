# BAD on purpose (tests/test_planner_spec.py): the top level is a list
- name: window
- actuators: [right_arm]
