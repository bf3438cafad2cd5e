"""Recorder node: subscribes to a configured topic set as raw serialized messages and writes a
standard rosbag2 directory (metadata.yaml + MCAP with ros2msg schemas) under
``<output_dir>/<date>_<run>/``. SIGINT/SIGTERM close the bag; after a SIGKILL, ``reindex`` it.

    recorder --ros-args -p run:=window_demo -p topics:="['/joint_states', '/odom']"
    recorder --reindex bags/20261213_101500_window_demo

Drops are counted per topic from gaps in the publisher's sequence numbers (topics with one
publisher) and from DDS message-lost events, stored in metadata.yaml (custom_data) and printed
when the recorder stops.
"""

from __future__ import annotations

import os
import sys
import time
from datetime import datetime
from pathlib import Path

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy._rclpy_pybind11 import RCLError
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.subscription import Subscription

from .recording.bag_writer import BagError, BagWriter, reindex
from .recording.msg_definitions import MessageDefinitionError
from .stop_signals import init_with_stop_event

DEFAULT_TOPICS = [
    "/clock",
    "/joint_states",
    "/odom",
    "/joint_effort_command",
    "/cmd_vel",
    "/tool_wrenches/left",
    "/tool_wrenches/right",
    "/tool_poses/left",
    "/tool_poses/right",
    "/storage_functions",
    "/hierarchy_state",
    "/diagnostics",
]

PARAMETERS: dict[str, tuple[object, str]] = {
    "topics": (DEFAULT_TOPICS, "topics to record; each is subscribed once a publisher shows its type"),
    "output_dir": ("", "parent directory of the bag; empty = $WBC_ROOT/bags or ./bags"),
    "run": ("run", "run name; the bag directory is <output_dir>/<YYYYmmdd_HHMMSS>_<run>"),
    "chunk_size": (256 * 1024, "MCAP chunk size [bytes]; at most one chunk is lost on SIGKILL"),
    "compression": ("lz4", "chunk compression: none, lz4 or zstd"),
    "queue_depth": (1000, "subscription history depth [messages]"),
    "take_period": (0.02, "how often the queues are emptied [s]; must stay well below queue_depth / rate"),
    "discovery_period": (0.2, "how often the graph is checked for new topics [s]"),
}
# How often the executor runs one callback (timers, QoS events, parameter services): a round
# costs ~0.6 ms with this node's ~50 wait-set entries, 0.3 % of a core at this rate.
SERVICE_PERIOD = 0.2


def _duration(d) -> dict[str, int]:
    sec, nsec = divmod(d.nanoseconds, 1_000_000_000)
    return {"sec": int(sec), "nsec": int(nsec)}


def _qos_profiles(profiles) -> list[dict]:
    """rosbag2 (metadata v9) offered_qos_profiles of the topic's publishers."""
    return [
        {
            "history": qos.history.name.lower(),
            "depth": int(qos.depth),
            "reliability": qos.reliability.name.lower(),
            "durability": qos.durability.name.lower(),
            "deadline": _duration(qos.deadline),
            "lifespan": _duration(qos.lifespan),
            "liveliness": qos.liveliness.name.lower(),
            "liveliness_lease_duration": _duration(qos.liveliness_lease_duration),
            "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions),
        }
        for qos in profiles
    ]


class _TopicStats:
    def __init__(self) -> None:
        self.next_seq = 0  # publication sequence number expected next; 0: unknown (DDS counts from 1)
        self.gaps = 0
        self.lost_events = 0
        self.single_publisher = True


class _TakenByDrain(ReentrantCallbackGroup):
    """Keeps the subscriptions out of the executor's wait set, which would otherwise return (and
    cost a wait-set round) for every message; ``RecorderNode.drain`` takes them in batches. Their
    QoS event handlers (message lost, incompatible QoS or type) stay with the executor."""

    def can_execute(self, entity) -> bool:
        return not isinstance(entity, Subscription)


class RecorderNode(Node):
    def __init__(self) -> None:
        super().__init__("recorder")
        for name, (default, text) in PARAMETERS.items():
            self.declare_parameter(name, default, ParameterDescriptor(description=text, read_only=True))
        p = {name: self.get_parameter(name).value for name in PARAMETERS}
        topics = [t for t in p["topics"] if t]
        if not topics:
            raise BagError("parameter topics is empty: nothing to record")
        bad = [t for t in topics if not t.startswith("/")]
        if bad:
            raise BagError(f"topics must be absolute names starting with '/': {bad}")
        if int(p["queue_depth"]) < 1 or float(p["take_period"]) <= 0.0 or float(p["discovery_period"]) <= 0.0:
            raise BagError("queue_depth must be >= 1, take_period and discovery_period > 0")
        root = p["output_dir"] or os.path.join(os.environ.get("WBC_ROOT", "."), "bags")
        stamp = datetime.now().strftime("%Y%m%d_%H%M%S")
        self.bag_path = Path(root) / f"{stamp}_{p['run']}"
        self.writer = BagWriter(self.bag_path, chunk_size=int(p["chunk_size"]), compression=p["compression"])
        self.wanted = topics
        self.depth = int(p["queue_depth"])
        self.take_period = float(p["take_period"])
        self._group = _TakenByDrain()
        self.stats: dict[str, _TopicStats] = {}
        self.errors: dict[str, str] = {}
        self._subs = []
        self.create_timer(float(p["discovery_period"]), self._discover)
        self.create_timer(1.0, self._store_drops)  # in metadata.yaml too, should the recorder be killed
        self._discover()
        self.get_logger().info(f"recording {len(topics)} topics into {self.bag_path}")

    def _discover(self) -> None:
        if len(self.writer.topics) + len(self.errors) == len(self.wanted):
            return  # every topic is subscribed or failed: no graph query
        types = dict(self.get_topic_names_and_types())
        for topic in self.wanted:
            if topic in self.writer.topics or topic in self.errors or topic not in types:
                continue
            if len(types[topic]) != 1:
                self._fail(topic, f"several types on one topic: {types[topic]}")
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            msgtype = types[topic][0]
            try:
                rec = self.writer.add_topic(
                    topic,
                    msgtype,
                    type_hash=str(infos[0].topic_type_hash),
                    qos_profiles=_qos_profiles(i.qos_profile for i in infos),
                )
            except MessageDefinitionError as err:
                self._fail(topic, str(err))
                continue
            best_effort = any(i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for i in infos)
            qos = QoSProfile(
                history=HistoryPolicy.KEEP_LAST,
                depth=self.depth,
                reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
            )
            st = _TopicStats()
            self.stats[topic] = st
            events = SubscriptionEventCallbacks(message_lost=lambda e, st=st: self._on_lost(st, e))
            sub = self.create_subscription(
                _type_class(msgtype), topic, _never_called, qos, raw=True, event_callbacks=events,
                callback_group=self._group,
            )
            self._subs.append((sub, rec, st))

    def drain(self) -> None:
        """Write every message waiting in the subscriptions' queues.

        The hot path of the recorder (~7000 messages/s): take, check the sequence number, write.
        """
        write = self.writer.write
        for sub, rec, st in self._subs:
            take, msg_type, expected = sub.handle.take_message, sub.msg_type, st.next_seq
            with sub.handle:
                while (taken := take(msg_type, True)) is not None:
                    data, info = taken
                    seq = info["publication_sequence_number"]
                    expected = expected + 1 if seq == expected else self._sequence_jump(rec.name, st, expected, seq)
                    write(rec, data, info["received_timestamp"], info["source_timestamp"])
            st.next_seq = expected

    def _sequence_jump(self, topic: str, st: _TopicStats, expected: int, seq: int | None) -> int:
        """A message that is not the next in sequence: the first one, one after lost messages, or
        one of another publisher. Returns the sequence number expected next."""
        if seq is None:
            return 0  # the middleware gives no sequence numbers
        if expected and seq > expected and st.single_publisher:
            st.gaps += seq - expected
        elif expected and seq < expected:
            # sequence numbers are per publisher: with several, gaps say nothing
            try:
                st.single_publisher = self.count_publishers(topic) <= 1
            except RCLError:  # the last drain after an external shutdown: the graph cannot be asked,
                st.single_publisher = False  # so count no gaps rather than crash before the summary
        return seq + 1

    def _fail(self, topic: str, reason: str) -> None:
        self.errors[topic] = reason
        self.get_logger().error(f"cannot record {topic}: {reason}")

    @staticmethod
    def _on_lost(st: _TopicStats, event) -> None:
        st.lost_events += int(getattr(event, "total_count_change", 1))

    def drops(self) -> dict[str, int]:
        """Per topic: a lost sample shows both as a sequence gap and (when DDS notices) as a
        message-lost event, so the larger of the two counts, not their sum."""
        return {t: max(st.gaps, st.lost_events) for t, st in self.stats.items()}

    def _store_drops(self, write: bool = True) -> None:
        """Put the drop counts and unrecordable topics into the bag's custom_data (metadata.yaml)."""
        self.writer.custom_data.update({f"dropped:{t}": str(n) for t, n in self.drops().items()})
        self.writer.custom_data.update({f"not_recorded:{t}": r for t, r in self.errors.items()})
        if write:
            self.writer.write_metadata()

    def close(self) -> str:
        """Write what is still queued, close the bag and return a summary table."""
        try:
            self.drain()
        finally:
            self._store_drops(write=False)
            self.writer.close()
        drops = self.drops()
        lines = [f"bag: {self.bag_path}", f"{'topic':<28} {'type':<36} {'messages':>9} {'dropped':>8}"]
        for topic in self.wanted:
            rec = self.writer.topics.get(topic)
            if rec is not None:
                st = self.stats[topic]
                lines.append(f"{topic:<28} {rec.msgtype:<36} {rec.count:>9} {drops.get(topic, 0):>8}"
                             f"  (gaps {st.gaps}, lost events {st.lost_events})")
            else:
                lines.append(f"{topic:<28} {'(' + self.errors.get(topic, 'no publisher seen') + ')':<36}")
        return "\n".join(lines)


def _never_called(_msg) -> None:
    raise AssertionError("the recorder's subscriptions are taken by RecorderNode.drain, not the executor")


def _type_class(msgtype: str):
    package, kind, name = msgtype.split("/")
    module = __import__(f"{package}.{kind}", fromlist=[name])
    return getattr(module, name)


def main(args: list[str] | None = None) -> None:
    argv = sys.argv[1:] if args is None else list(args)
    if argv[:1] == ["--reindex"]:
        if len(argv) != 2:
            raise SystemExit("usage: recorder --reindex <bag directory>")
        n = reindex(Path(argv[1]))
        print(f"reindexed {argv[1]}: {n} messages")
        return
    stop = init_with_stop_event(args)
    node = None
    try:
        node = RecorderNode()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        # Sleep, then empty all queues: one wake-up per take_period (20 ms) instead of one per
        # message. The queues (queue_depth, 1000) hold a second at 1 kHz.
        next_service = time.monotonic()
        while not stop.is_set():
            time.sleep(node.take_period)
            node.drain()
            if time.monotonic() >= next_service:
                next_service += SERVICE_PERIOD
                executor.spin_once(timeout_sec=0)
    except ExternalShutdownException:
        pass
    except BagError as err:
        print(f"recorder: {err}", flush=True)
        raise SystemExit(2) from None
    finally:
        if node is not None:
            print(node.close(), flush=True)
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
