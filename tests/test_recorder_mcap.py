"""The recorder's MCAP writer (wbc_controller.recording.mcap_writer) checked against the mcap
package's reader: messages, summary, chunk and message indexes, CRCs; and a file cut off in a
chunk, as a killed recorder leaves it, is repaired by reindex up to its last complete chunk."""

from __future__ import annotations

import random
import shutil
import struct
import zlib
from collections import Counter

import pytest

T0_NS = 1_800_000_000_000_000_000


def write_file(path, compression: str) -> list[tuple]:
    """3000 messages of random size and log time on two channels, the second added midway."""
    from wbc_controller.recording.mcap_writer import McapWriter

    rnd = random.Random(7)
    writer = McapWriter(path, chunk_size=4096, compression=compression, profile="ros2", library="test")
    schema = writer.add_schema("pkg/msg/A", "ros2msg", b"int32 a\n")
    channels = [writer.add_channel("/a", "cdr", schema, {"offered_qos_profiles": "", "topic_type_hash": "h"})]
    sent = []
    for i in range(3000):
        if i == 1000:  # a topic discovered while recording
            channels.append(writer.add_channel("/b", "cdr", writer.add_schema("pkg/msg/B", "ros2msg", b"int8 b\n"), {}))
        channel, t = rnd.choice(channels), T0_NS + rnd.randrange(10**9)
        data = rnd.randbytes(rnd.randrange(200))
        writer.add_message(channel, i, t, t + 7, data)
        sent.append((channel, i, t, t + 7, data))
    writer.finish()
    return sent


@pytest.mark.parametrize("compression", ["lz4", "zstd", "none"])
def test_mcap_file_has_every_message_and_consistent_indexes(tmp_path, compression):
    import lz4.frame
    import zstandard
    from mcap.reader import make_reader
    from mcap.records import Chunk, Footer, MessageIndex, SummaryOffset
    from mcap.stream_reader import StreamReader

    path = tmp_path / "x.mcap"
    sent = write_file(path, compression)
    with open(path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        summary = reader.get_summary()
        got = [(c.id, m.sequence, m.log_time, m.publish_time, m.data) for _, c, m in reader.iter_messages()]
    assert sorted(got) == sorted(sent)
    stats = summary.statistics
    assert (stats.message_count, stats.schema_count, stats.channel_count) == (3000, 2, 2)
    assert stats.channel_message_counts == Counter(s[0] for s in sent)
    assert (stats.message_start_time, stats.message_end_time) == (min(s[2] for s in sent), max(s[2] for s in sent))
    assert stats.chunk_count == len(summary.chunk_indexes) > 10
    assert summary.channels[1].metadata == {"offered_qos_profiles": "", "topic_type_hash": "h"}

    raw = path.read_bytes()
    decompress = {"lz4": lz4.frame.decompress, "zstd": zstandard.decompress, "none": bytes}[compression]
    indexed = 0
    with open(path, "rb") as fh:
        for record in StreamReader(fh, emit_chunks=True).records:
            if isinstance(record, Chunk):
                data = decompress(record.data)
                assert len(data) == record.uncompressed_size and zlib.crc32(data) == record.uncompressed_crc
            elif isinstance(record, MessageIndex):  # each entry points at its message in the chunk before
                for log_time, offset in record.records:
                    assert struct.unpack_from("<BQHIQ", data, offset)[::2] == (0x05, record.channel_id, log_time)
                    indexed += 1
            elif isinstance(record, SummaryOffset):
                assert raw[record.group_start] == record.group_opcode
            elif isinstance(record, Footer):
                assert record.summary_crc == zlib.crc32(raw[record.summary_start:-12])
    assert indexed == 3000


def test_reindex_keeps_every_complete_chunk_of_a_cut_off_bag(tmp_path):
    from mcap.reader import make_reader
    from wbc_controller.recording import BagWriter, reindex

    writer = BagWriter(tmp_path / "live", chunk_size=4096)
    topic = writer.add_topic("/storage_functions", "wbc_msgs/msg/StorageFunctions")
    for i in range(1000):
        writer.write(topic, i.to_bytes(4, "little") * 25, T0_NS + i * 1_000_000)
    writer.write_metadata()
    # what a SIGKILL leaves: the completed chunks, and a last chunk cut off as it was written
    killed = tmp_path / "killed"
    shutil.copytree(tmp_path / "live", killed)
    mcap = killed / "live_0.mcap"
    mcap.write_bytes(mcap.read_bytes()[:-100])
    writer.close()

    n = reindex(killed)
    with open(mcap, "rb") as fh:
        kept = [int.from_bytes(m.data[:4], "little") for _, _, m in make_reader(fh, validate_crcs=True).iter_messages()]
    assert kept == list(range(n))
    assert 1000 - 2 * (4096 // (100 + 31)) < n < 1000
