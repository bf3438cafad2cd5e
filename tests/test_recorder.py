"""The recorder node writes standard rosbag2 (MCAP) bags that rosbags reads back, custom
wbc_msgs types included; a bag cut off by SIGKILL is readable up to its last chunk after reindex."""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from ros_graph import entry_script
from sim_helpers import GravityController, stamp_s, start_sim

pytestmark = [pytest.mark.node, pytest.mark.timeout(150)]

SIM_TOPICS = ["/clock", "/joint_states", "/odom", "/tool_poses/left", "/tool_wrenches/right", "/diagnostics"]
OWN_TOPICS = ["/joint_effort_command", "/storage_functions", "/hierarchy_state"]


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


def the_bag(tmp_path: Path) -> Path:
    bags = [p for p in tmp_path.iterdir() if p.is_dir() and p.name.endswith("_test")]
    assert len(bags) == 1, bags
    return bags[0]


def test_recorded_sim_run_reads_back_with_every_topic_and_count(launch, graph, tmp_path):
    import interface_samples as samples
    from wbc_msgs.msg import HierarchyState, StorageFunctions

    rec = start_recorder(launch, graph, tmp_path, SIM_TOPICS + OWN_TOPICS)
    pub_sf = graph.node.create_publisher(StorageFunctions, "/storage_functions", 10)
    pub_hs = graph.node.create_publisher(HierarchyState, "/hierarchy_state", 10)
    sent = {"/storage_functions": 0, "/hierarchy_state": 0}

    def publish_wbc_msgs(state) -> None:  # what the controller adds for each step
        sf = samples.storage_functions()
        sf.header.stamp = state.header.stamp
        pub_sf.publish(sf)
        pub_hs.publish(samples.hierarchy_state())
        sent["/storage_functions"] += 1
        sent["/hierarchy_state"] += 1

    # hold the lockstep sim at its first state until the recorder listens to every topic, and
    # freeze it after 1500 steps so that nothing is published while the recorder stops
    ctrl = GravityController(graph, answering=False, max_answers=1500, on_answer=publish_wbc_msgs)
    start_sim(launch, graph, "--ros-args", "-p", "mode:=lockstep", "-p", "lockstep_timeout:=60.0",
              "-p", "aux_decimation:=10", "-p", "diagnostics_period:=0.2")
    graph.spin_until(
        lambda: all(recorder_listens(graph, t) for t in SIM_TOPICS + OWN_TOPICS) and ctrl._pending is not None,
        30.0, "the recorder to subscribe to every topic",
    )
    graph.spin_for(0.5)
    ctrl.start()
    graph.spin_until(lambda: len(ctrl.states) >= 1500, 90.0, "1.5 s of lockstep sim time")
    graph.spin_for(1.0)  # the sim waits for an answer that never comes: let the recorder drain
    assert rec.stop() == 0, rec.output()
    assert "dropped" in rec.output()

    bag = the_bag(tmp_path)
    msgs = read_bag(bag)
    types = msgs.pop("__types__")
    assert types["/storage_functions"] == "wbc_msgs/msg/StorageFunctions"
    assert types["/hierarchy_state"] == "wbc_msgs/msg/HierarchyState"
    assert set(types) == set(SIM_TOPICS + OWN_TOPICS)
    # what this process published: every message, with its content
    assert len(msgs["/joint_effort_command"]) == len(ctrl.states)
    for topic, n in sent.items():
        assert len(msgs[topic]) == n, topic
    assert msgs["/storage_functions"][0].levels[1].name == "level_2_ä"
    assert msgs["/storage_functions"][0].mobile_base.kinetic == pytest.approx(0.7)
    # what the sim published while the recorder listened: every state the controller answered,
    # the unanswered last one, and repeats only of the first (re-sent until the controller answered)
    recorded = [stamp_s(m.header.stamp) for m in msgs["/joint_states"]]
    seen = [stamp_s(m.header.stamp) for m in ctrl.states]
    assert recorded == sorted(recorded)
    assert set(recorded) == set(seen) | {round(seen[-1] + 0.001, 9)}
    assert len(recorded) - len(set(recorded)) == recorded.count(seen[0]) - 1
    assert {stamp_s(m.header.stamp) for m in msgs["/odom"]} == set(recorded)
    assert {stamp_s(m.clock) for m in msgs["/clock"]} == set(recorded)
    poses = {stamp_s(m.header.stamp) for m in msgs["/tool_poses/left"]}
    assert poses <= set(recorded) and abs(len(poses) - len(set(recorded)) / 10) <= 1.5  # every 10th state
    # metadata.yaml agrees with the MCAP content and reports no drops
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
    assert counts == {t: len(v) for t, v in msgs.items()}
    assert all(v == "0" for k, v in info["custom_data"].items() if k.startswith("dropped:"))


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
    per_chunk = chunk // len(serialize_message(samples.storage_functions())) + 1
    print(f"kept {len(totals)} of {n_sent} messages after SIGKILL (chunk holds ~{per_chunk})")
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["custom_data"]["reindexed"] == "true"
    assert info["custom_data"]["dropped:/storage_functions"] == "0"  # stored before the kill
    assert totals == [float(i) for i in range(len(totals))]  # a gap-free prefix, in order
    assert n_sent - per_chunk * 2 <= len(totals) < n_sent
