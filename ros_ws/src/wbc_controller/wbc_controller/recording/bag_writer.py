"""A rosbag2 bag directory (``metadata.yaml`` + one ``.mcap`` file) written from serialized CDR
messages, readable by ``ros2 bag``, Foxglove and rosbags' AnyReader. ROS-free.

Crash behaviour: chunks go to the file as they fill (:class:`McapWriter`) and ``metadata.yaml``
is rewritten by each :meth:`BagWriter.write_metadata` (the recorder: every second), so a process
killed with SIGKILL leaves every completed chunk on disk; :func:`reindex` then rebuilds the MCAP
summary and the metadata (what ``ros2 bag reindex`` does) so that any reader opens the bag up to
its last complete chunk.
"""

from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader

from .mcap_writer import COMPRESSIONS, McapWriter
from .msg_definitions import ros2msg_definition

STORAGE = "mcap"
ROSBAG2_VERSION = 9
# libyaml's emitter when PyYAML has it: the pure-Python one takes ~5 ms for the recorder's metadata
_YAML_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class BagError(RuntimeError):
    """A bag cannot be written or repaired (exists already, unreadable, ...)."""


@dataclass
class TopicRecord:
    """One recorded topic: name, type, schema and counters."""

    name: str
    msgtype: str
    type_hash: str
    qos_profiles: list  # rosbag2 v9 offered_qos_profiles: one dict per publisher
    channel_id: int
    count: int = 0


class BagWriter:
    """Write serialized messages into ``<path>/metadata.yaml`` + ``<path>/<name>_0.mcap``.

    Args:
        path: bag directory to create; must not exist yet.
        chunk_size: MCAP chunk size [bytes]; smaller chunks lose less on a crash.
        compression: "none", "lz4" or "zstd" (per chunk; rosbag2 reads all three).
    """

    def __init__(self, path: Path, *, chunk_size: int = 256 * 1024, compression: str = "lz4") -> None:
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f"bag directory {self.path} exists already; choose another run name")
        if compression not in COMPRESSIONS:
            raise BagError(f"compression {compression!r}; valid choices: {sorted(COMPRESSIONS)}")
        self.path.mkdir(parents=True)
        self.file_name = f"{self.path.name}_0.mcap"
        self._mcap = McapWriter(
            self.path / self.file_name,
            chunk_size=chunk_size,
            compression=compression,
            profile="ros2",
            library="wbc_controller.recording",
        )
        self.topics: dict[str, TopicRecord] = {}
        self._schemas: dict[str, int] = {}
        self.custom_data: dict[str, str] = {}
        self.closed = False
        self.write_metadata()

    def add_topic(
        self, name: str, msgtype: str, *, type_hash: str = "", qos_profiles: list | None = None
    ) -> TopicRecord:
        """Register a topic of message type ``msgtype`` ('pkg/msg/Type'); returns its record."""
        if name in self.topics:
            return self.topics[name]
        if msgtype not in self._schemas:
            definition = ros2msg_definition(msgtype)
            self._schemas[msgtype] = self._mcap.add_schema(msgtype, "ros2msg", definition.encode())
        qos = list(qos_profiles or [])
        channel = self._mcap.add_channel(
            name,
            "cdr",
            self._schemas[msgtype],
            {"offered_qos_profiles": yaml.safe_dump(qos) if qos else "", "topic_type_hash": type_hash},
        )
        rec = TopicRecord(name, msgtype, type_hash, qos, channel)
        self.topics[name] = rec
        return rec

    def write(self, topic: TopicRecord, data: bytes, log_time_ns: int, publish_time_ns: int | None = None) -> None:
        """Append one serialized (CDR) message received at ``log_time_ns`` [ns since epoch]."""
        self._mcap.add_message(  # the MCAP sequence field is 32 bits wide: it wraps
            topic.channel_id, topic.count & 0xFFFFFFFF, log_time_ns, publish_time_ns or log_time_ns, data
        )
        topic.count += 1

    def write_metadata(self) -> None:
        """(Re)write metadata.yaml atomically with the counts so far."""
        start, end = self._mcap.time_range()
        write_metadata(self.path, self.file_name, self.topics.values(), start, end, self.custom_data)

    def close(self) -> None:
        """Finish the MCAP file (summary, footer) and write the final metadata.yaml."""
        if self.closed:
            return
        self._mcap.finish()
        self.write_metadata()
        self.closed = True


def write_metadata(path, file_name, topics, start_ns, end_ns, custom_data) -> None:
    topics = list(topics)
    start = start_ns or 0
    duration = (end_ns - start_ns) if (start_ns is not None and end_ns is not None) else 0
    total = sum(t.count for t in topics)
    info = {
        "version": ROSBAG2_VERSION,
        "storage_identifier": STORAGE,
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": total,
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": t.name,
                    "type": t.msgtype,
                    "serialization_format": "cdr",
                    "offered_qos_profiles": t.qos_profiles,
                    "type_description_hash": t.type_hash,
                },
                "message_count": t.count,
            }
            for t in topics
        ],
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [file_name],
        "files": [
            {
                "path": file_name,
                "starting_time": {"nanoseconds_since_epoch": start},
                "duration": {"nanoseconds": duration},
                "message_count": total,
            }
        ],
        "custom_data": dict(custom_data) or None,
        "ros_distro": "jazzy",
    }
    tmp = Path(path) / "metadata.yaml.tmp"
    tmp.write_text(yaml.dump({"rosbag2_bagfile_information": info}, Dumper=_YAML_DUMPER, sort_keys=False))
    os.replace(tmp, Path(path) / "metadata.yaml")


def reindex(path: Path) -> int:
    """Repair a bag whose recorder died: keep every complete record of its MCAP file, rewrite the
    file with a proper summary and footer, and rewrite metadata.yaml. Returns the message count.

    A bag that is already complete is rewritten unchanged in content.
    """
    path = Path(path)
    files = sorted(path.glob("*.mcap"))
    if len(files) != 1:
        raise BagError(f"{path}: expected one .mcap file, found {[f.name for f in files]}")
    src = files[0]
    tmp = src.with_suffix(".mcap.reindex")
    schema_ids: dict[int, int] = {}
    schema_names: dict[int, str] = {}
    topics: dict[int, TopicRecord] = {}
    writer = McapWriter(
        tmp, chunk_size=256 * 1024, compression="lz4", profile="ros2", library="wbc_controller.recording.reindex"
    )
    with open(src, "rb") as fh:
        try:  # records stream in file order: schemas and channels precede their messages
            for record in StreamReader(fh).records:
                if isinstance(record, Schema) and record.id not in schema_ids:
                    schema_ids[record.id] = writer.add_schema(record.name, record.encoding, record.data)
                    schema_names[record.id] = record.name
                elif isinstance(record, Channel) and record.id not in topics:
                    new_id = writer.add_channel(
                        record.topic, record.message_encoding, schema_ids[record.schema_id], record.metadata
                    )
                    topics[record.id] = TopicRecord(
                        record.topic,
                        schema_names[record.schema_id],
                        record.metadata.get("topic_type_hash", ""),
                        yaml.safe_load(record.metadata.get("offered_qos_profiles") or "[]") or [],
                        new_id,
                    )
                elif isinstance(record, Message):
                    rec = topics[record.channel_id]
                    writer.add_message(rec.channel_id, record.sequence, record.log_time, record.publish_time, record.data)
                    rec.count += 1
        except (McapError, EOFError, ValueError, OSError, struct.error):
            pass  # a truncated tail: keep every record before it
    start, end = writer.time_range()
    writer.finish()
    os.replace(tmp, src)
    old = {}
    meta = path / "metadata.yaml"
    if meta.is_file():
        old = (yaml.safe_load(meta.read_text()) or {}).get("rosbag2_bagfile_information", {}) or {}
    custom = dict(old.get("custom_data") or {})
    custom["reindexed"] = "true"
    write_metadata(path, src.name, topics.values(), start, end, custom)
    return sum(t.count for t in topics.values())
