"""Print `name==version` for every distribution pip installed (reads `pip inspect` on stdin).

The ROS 2 wheels also carry egg-info metadata of their inner Python packages (rclpy,
action_msgs, ...): pip freeze lists those, but PyPI does not serve them, so a lock must skip them.
"""

import json
import sys

rows = sorted(
    "{name}=={version}".format(**d["metadata"])
    for d in json.load(sys.stdin)["installed"]
    if d.get("installer") == "pip" and d["metadata"]["name"].lower() != "pip"
)
print("\n".join(rows))
