"""The recorder node writes standard rosbag2 (MCAP) bags that rosbags reads back, custom
wbc_msgs types included: a lockstep run of the sim and the controller node with every message
they published, and a bag cut off by SIGKILL that is readable up to its last chunk after reindex."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest
import yaml
from ros_graph import REPO_ROOT, entry_script
from sim_helpers import start_sim

pytestmark = [pytest.mark.node, pytest.mark.timeout(150)]

SIM_STATE_TOPICS = ["/clock", "/joint_states", "/odom", "/tool_poses/left", "/tool_wrenches/right"]
CONTROLLER_TOPICS = ["/joint_effort_command", "/cmd_vel", "/storage_functions", "/hierarchy_state"]
TOPICS = [*SIM_STATE_TOPICS, *CONTROLLER_TOPICS, "/diagnostics"]  # /diagnostics: sim and controller
DECIMATION = 5  # the controller's publish_decimation


def read_bag(path: Path) -> dict[str, list]:
    """Every message of the bag, deserialized, by topic."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    out: dict[str, list] = {}
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for conn, _t, raw in reader.messages():
            out.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
        types = {c.topic: c.msgtype for c in reader.connections}
    out["__types__"] = types  # type: ignore[assignment]
    return out


def start_recorder(launch, graph, tmp_path, topics, *extra):
    topic_list = "[" + ", ".join(f"'{t}'" for t in topics) + "]"
    proc = launch(
        entry_script("wbc_controller", "recorder"),
        "--ros-args", "-p", f"output_dir:={tmp_path}", "-p", "run:=test", "-p", f"topics:={topic_list}", *extra,
    )
    graph.wait_for_node("/recorder", timeout=20.0, process=proc)
    return proc


def recorder_listens(graph, topic: str) -> bool:
    return any(i.node_name == "recorder" for i in graph.node.get_subscriptions_info_by_topic(topic))


def recorded_so_far(tmp_path: Path, topic: str) -> int:
    """Messages of ``topic`` in the recorder's metadata.yaml (rewritten every second)."""
    info = yaml.safe_load((the_bag(tmp_path) / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return sum(t["message_count"] for t in info["topics_with_message_count"] if t["topic_metadata"]["name"] == topic)


def the_bag(tmp_path: Path) -> Path:
    bags = [p for p in tmp_path.iterdir() if p.is_dir() and p.name.endswith("_test")]
    assert len(bags) == 1, bags
    return bags[0]


def _stamp_ns(msg) -> int:
    stamp = msg.clock if hasattr(msg, "clock") else msg.header.stamp
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def test_recorded_sim_and_controller_run_has_every_published_message(launch, graph, tmp_path):
    """Lockstep sim + controller node: the bag holds every message the controller published, by
    its own counters (/diagnostics), and every sim message from the first one the recorder got
    on, compared with what this test received: DDS discovery of the newly started sim takes from
    0.5 s to seconds, and the loop runs from the sim's first state on."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped, WrenchStamped
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState

    types = {"/clock": Clock, "/joint_states": JointState, "/odom": Odometry, "/tool_poses/left": PoseStamped,
             "/tool_wrenches/right": WrenchStamped, "/diagnostics": DiagnosticArray}
    seen: dict[str, list] = {t: [] for t in types}
    for topic, msgtype in types.items():
        graph.node.create_subscription(msgtype, topic, seen[topic].append, 10000)

    def controller_status(since: int = 0) -> dict[str, str] | None:  # its last /diagnostics
        for msg in reversed(seen["/diagnostics"][since:]):
            if msg.status[0].name == "wbc_controller":
                return {"message": msg.status[0].message, **{kv.key: kv.value for kv in msg.status[0].values}}
        return None

    rec = start_recorder(launch, graph, tmp_path, TOPICS)
    # The controller first: once the recorder has subscribed to its topics, it has nothing to
    # publish but /diagnostics until the sim's first state arrives.
    ctl = launch(entry_script("wbc_controller", "controller_node"), "--ros-args", "--params-file",
                 str(REPO_ROOT / "config" / "controller.yaml"), "-p", "state_timeout:=1.0",
                 "-p", f"publish_decimation:={DECIMATION}")
    graph.spin_until(lambda: all(recorder_listens(graph, t) for t in CONTROLLER_TOPICS) and recorded_so_far(
        tmp_path, "/diagnostics"), 60.0, "the recorder to subscribe to the controller's topics and get its /diagnostics")
    sim = start_sim(launch, graph, "--ros-args", "-p", "mode:=lockstep", "-p", "lockstep_timeout:=2.0",
                    "-p", "aux_decimation:=1", "-p", "diagnostics_period:=0.2")
    graph.spin_until(lambda: seen["/joint_states"] and _stamp_ns(seen["/joint_states"][-1]) >= 1_000_000_000, 90.0,
                     "1 s of closed-loop lockstep")
    deadline = time.monotonic() + 60.0  # DDS discovery of the new sim can take seconds: run on for it
    while recorded_so_far(tmp_path, "/joint_states") < 500:
        assert time.monotonic() < deadline, "the recorder did not get 500 of the sim's states"
        graph.spin_for(0.25)
    since = len(seen["/diagnostics"])
    assert sim.stop() == 0, sim.output()
    # no more states: the watchdog sends one hold command, then the counters stay
    graph.spin_until(lambda: "watchdog" in (controller_status(since) or {}).get("message", ""), 10.0,
                     "the controller's watchdog")
    graph.spin_for(0.6)
    counters = controller_status()
    assert ctl.stop() == 0, ctl.output()
    graph.spin_for(1.0)
    assert rec.stop() == 0, rec.output()
    assert "dropped" in rec.output()

    bag = the_bag(tmp_path)
    msgs = read_bag(bag)
    recorded_types = msgs.pop("__types__")
    assert recorded_types["/storage_functions"] == "wbc_msgs/msg/StorageFunctions"
    assert recorded_types["/hierarchy_state"] == "wbc_msgs/msg/HierarchyState"
    assert set(msgs) == set(TOPICS)
    print(f"controller {counters}; recorded {({t: len(v) for t, v in msgs.items()})}")
    # controller topics: every message it published, by its own counts
    cycles, holds = int(counters["cycles"]), int(counters["holds"])
    assert cycles >= 990  # ~1 s of closed loop
    assert len(msgs["/joint_effort_command"]) == len(msgs["/cmd_vel"]) == cycles + holds
    assert len(msgs["/storage_functions"]) == len(msgs["/hierarchy_state"]) == cycles // DECIMATION
    assert msgs["/storage_functions"][0].hierarchy == counters["hierarchy"]
    assert msgs["/storage_functions"][0].levels
    # sim topics: one message per state, none missing after the first recorded one, the same as
    # this test received (the sim's last message may reach only one of the two as it is stopped);
    # only the state that waits for the first answer is re-sent (every 0.1 s)
    for topic in SIM_STATE_TOPICS:
        recorded = [_stamp_ns(m) for m in msgs[topic]]
        received = [_stamp_ns(m) for m in seen[topic]]
        resent = [t for t, n in Counter(recorded).items() if n > 1]
        assert max(resent, default=0) <= 10_000_000, topic  # the first state, or one after a lost first answer
        first = max(resent, default=recorded[0])
        later = [t for t in recorded if t > first]
        assert later == [first + k * 1_000_000 for k in range(1, len(later) + 1)], topic  # 1 kHz
        start, end = max(first, received[0]), min(recorded[-1], received[-1])
        assert [t for t in recorded if start < t <= end] == [t for t in received if start < t <= end], topic
        assert end >= 990_000_000, topic
    # /diagnostics of each node, between the first and the last message that both got
    for name in ("justin_sim", "wbc_controller"):
        recorded = [_stamp_ns(m) for m in msgs["/diagnostics"] if m.status[0].name == name]
        received = [_stamp_ns(m) for m in seen["/diagnostics"] if m.status[0].name == name]
        start, end = max(recorded[0], received[0]), min(recorded[-1], received[-1])
        assert [t for t in recorded if start <= t <= end] == [t for t in received if start <= t <= end], name
    # metadata.yaml agrees with the MCAP content and reports no drops
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
    assert counts == {t: len(v) for t, v in msgs.items()}
    assert all(v == "0" for k, v in info["custom_data"].items() if k.startswith("dropped:")), info["custom_data"]


def test_sigkilled_recorder_leaves_a_bag_readable_to_its_last_chunk(launch, graph, tmp_path):
    import interface_samples as samples
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message
    from wbc_msgs.msg import StorageFunctions

    chunk = 16 * 1024
    rec = start_recorder(launch, graph, tmp_path, ["/storage_functions"], "-p", f"chunk_size:={chunk}")
    n_sent = 3000
    qos = QoSProfile(depth=n_sent, reliability=ReliabilityPolicy.RELIABLE)  # the publisher drops nothing
    pub = graph.node.create_publisher(StorageFunctions, "/storage_functions", qos)
    graph.spin_until(lambda: pub.get_subscription_count() > 0, 20.0, "the recorder's subscription")
    for i in range(n_sent):
        msg = samples.storage_functions()
        msg.total = float(i)
        pub.publish(msg)
        if i % 50 == 0:
            graph.spin_for(0.01)
    graph.spin_for(1.5)  # everything received; the last chunk is still being filled
    rec.proc.send_signal(signal.SIGKILL)
    rec.proc.wait(5)
    bag = the_bag(tmp_path)
    assert (bag / "metadata.yaml").is_file()

    out = subprocess.run(
        [sys.executable, str(entry_script("wbc_controller", "recorder")), "--reindex", str(bag)],
        capture_output=True, text=True, timeout=60,
    )
    assert out.returncode == 0, out.stderr
    msgs = read_bag(bag)
    totals = [m.total for m in msgs["/storage_functions"]]
    assert msgs["/storage_functions"][0].levels[1].name == "level_2_ä"  # a wbc_msgs type, a non-ASCII string
    per_chunk = chunk // len(serialize_message(samples.storage_functions())) + 1
    print(f"kept {len(totals)} of {n_sent} messages after SIGKILL (chunk holds ~{per_chunk})")
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["custom_data"]["reindexed"] == "true"
    assert info["custom_data"]["dropped:/storage_functions"] == "0"  # stored before the kill
    assert totals == [float(i) for i in range(len(totals))]  # a gap-free prefix, in order
    assert n_sent - per_chunk * 2 <= len(totals) < n_sent


def test_a_sequence_jump_in_the_last_drain_after_shutdown_does_not_crash_the_summary():
    """The final drain runs after rclpy's shutdown; a sequence number below the expected one (another
    publisher) used to ask the graph then and crash with RCLError before the bag's summary (seen in a
    demo run: no 'bag:' line, no analysis). Now: counted as several publishers, the gaps stop counting."""
    from rclpy._rclpy_pybind11 import RCLError
    from wbc_controller.recorder_node import RecorderNode, _TopicStats

    class ShutDown:
        def count_publishers(self, topic):
            raise RCLError("rcl node's context is invalid")

    class Running:
        def count_publishers(self, topic):
            return 1

    st = _TopicStats()
    assert RecorderNode._sequence_jump(Running(), "/joint_states", st, 10, 12) == 13
    assert st.gaps == 2  # one publisher: a gap is a drop
    assert RecorderNode._sequence_jump(Running(), "/joint_states", st, 13, 3) == 4
    assert st.single_publisher  # a restarted publisher, still one
    assert RecorderNode._sequence_jump(ShutDown(), "/joint_states", st, 4, 1) == 2
    assert not st.single_publisher
    assert RecorderNode._sequence_jump(ShutDown(), "/joint_states", st, 2, 9) == 10
    assert st.gaps == 2  # no more gaps counted once several publishers are assumed
