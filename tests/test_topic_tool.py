"""scripts/topic.py (the topic tool for the pip-installed ROS 2) against a real DDS graph."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest
import yaml
from ros_graph import REPO_ROOT

pytestmark = [pytest.mark.node, pytest.mark.timeout(90)]

TOOL = REPO_ROOT / "scripts" / "topic.py"


def run_tool(*args: str, timeout: float = 40.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(TOOL), *args], capture_output=True, text=True, timeout=timeout)


def test_pub_sends_a_custom_message_given_as_yaml(launch, graph):
    from wbc_msgs.msg import StorageFunctions

    got: list = []
    graph.node.create_subscription(StorageFunctions, "/tool_test/sf", got.append, 10)
    proc = launch(TOOL, "pub", "/tool_test/sf", "wbc_msgs/msg/StorageFunctions",
                  "{hierarchy: h1, levels: [{name: l1, storage: 2.5}], total: 3}", "--wait", "20")
    graph.spin_until(lambda: bool(got), 30.0, "the published message")
    graph.spin_until(lambda: not proc.running, 10.0, "the tool to exit")
    assert proc.proc.returncode == 0, proc.output()
    assert got[0].hierarchy == "h1" and got[0].levels[0].name == "l1"
    assert got[0].levels[0].storage == 2.5 and got[0].total == 3.0


def test_pub_rejects_unknown_fields_and_types_with_the_valid_choices():
    bad_field = run_tool("pub", "/x", "geometry_msgs/msg/Twist", "{linear: {w: 1}}", "--wait", "0")
    assert bad_field.returncode == 2 and "linear.w: no such field; valid: ['x', 'y', 'z']" in bad_field.stderr
    bad_type = run_tool("pub", "/x", "geometry_msgs/msg/Twizt", "", "--wait", "0")
    assert bad_type.returncode == 2 and "unknown message type" in bad_type.stderr


def test_echo_prints_yaml_and_list_shows_type_and_rate(launch, graph):
    from geometry_msgs.msg import TwistStamped

    pub = graph.node.create_publisher(TwistStamped, "/tool_test/twist", 10)
    msg = TwistStamped()
    msg.twist.linear.x, msg.header.frame_id = 0.25, "base_link"
    echo = launch(TOOL, "echo", "/tool_test/twist", "--count", "1", "--timeout", "30")
    lister = launch(TOOL, "list", "--window", "2")
    end = time.monotonic() + 45.0
    while (echo.running or lister.running) and time.monotonic() < end:
        pub.publish(msg)  # ~20 Hz
        graph.spin_for(0.05)
    assert not echo.running and echo.proc.returncode == 0, echo.output()
    doc = yaml.safe_load(echo.output().split("---")[0])
    assert doc["twist"]["linear"]["x"] == 0.25 and doc["header"]["frame_id"] == "base_link"
    lines = [ln for ln in lister.output().splitlines() if ln.startswith("/tool_test/twist")]
    assert len(lines) == 1, lister.output()
    line = lines[0]
    _topic, msgtype, pubs, rate = line.split()
    assert msgtype == "geometry_msgs/msg/TwistStamped" and int(pubs) >= 1
    assert 8.0 < float(rate) < 25.0  # published at ~20 Hz (spinning overhead slows it)
