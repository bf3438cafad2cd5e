#!/usr/bin/env python3
"""Echo node for the wbc_msgs round-trip test (a separate process on the DDS graph).

- every message type: /roundtrip/in/<Type>  ->  /roundtrip/out/<Type>, unchanged
- SetHierarchy service /roundtrip/set_hierarchy: republishes the request it received on
  /roundtrip/out/SetHierarchy_Request and answers with the sample response
- ExecuteTask action /roundtrip/execute_task: republishes the goal on
  /roundtrip/out/ExecuteTask_Goal, sends the sample feedback, succeeds with the sample result
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import interface_samples as samples
import rclpy
import wbc_msgs.msg
from rclpy.action import ActionServer
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from wbc_msgs.action import ExecuteTask
from wbc_msgs.srv import SetHierarchy

QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


class InterfaceEcho(Node):
    def __init__(self) -> None:
        super().__init__("interface_echo")
        self._keep = []
        for name in samples.MESSAGES:
            msg_type = getattr(wbc_msgs.msg, name)
            pub = self.create_publisher(msg_type, f"/roundtrip/out/{name}", QOS)
            self._keep.append(
                self.create_subscription(msg_type, f"/roundtrip/in/{name}", pub.publish, QOS)
            )
            self._keep.append(pub)
        self._req_pub = self.create_publisher(
            SetHierarchy.Request, "/roundtrip/out/SetHierarchy_Request", QOS
        )
        self._goal_pub = self.create_publisher(
            ExecuteTask.Goal, "/roundtrip/out/ExecuteTask_Goal", QOS
        )
        self.create_service(SetHierarchy, "/roundtrip/set_hierarchy", self._on_set_hierarchy)
        self._action = ActionServer(self, ExecuteTask, "/roundtrip/execute_task", self._on_goal)

    def _on_set_hierarchy(self, request, response):
        self._req_pub.publish(request)
        return samples.set_hierarchy_response()

    def _on_goal(self, goal_handle):
        self._goal_pub.publish(goal_handle.request)
        for _ in range(3):  # the client may subscribe to feedback a moment after acceptance
            goal_handle.publish_feedback(samples.execute_task_feedback())
            time.sleep(0.05)
        goal_handle.succeed()
        return samples.execute_task_result()


def main(args=None) -> None:
    rclpy.init(args=args)
    node = InterfaceEcho()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
