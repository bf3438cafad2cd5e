"""A small chunked MCAP writer, lean on the per-message path. ROS-free.

The recorder writes ~7000 messages/s. The mcap package's Writer spends ~8 us on each (a
dataclass, a dozen small buffer writes, min/max updates); here a message is one pre-compiled
``struct`` pack and a few list appends (~1 us), and everything else (joining the chunk, times,
compression, CRC, message index records, counts) is done once per chunk. Schemas and channels go
to the file outside chunks as soon as they are added, so every chunk on disk only refers to
channels that are on disk before it. The file ends with the complete summary (schemas, channels,
statistics, chunk indexes, summary offsets) that indexed readers use. Reading is left to the mcap
package and other MCAP readers.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

MAGIC = b"\x89MCAP0\r\n"
OP_HEADER, OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK = 0x01, 0x02, 0x03, 0x04, 0x05, 0x06
OP_MESSAGE_INDEX, OP_CHUNK_INDEX, OP_STATISTICS, OP_SUMMARY_OFFSET, OP_DATA_END = 0x07, 0x08, 0x0B, 0x0E, 0x0F

# opcode, record length, then the Message fields: channel id, sequence, log time, publish time
_MESSAGE_HEAD = struct.Struct("<BQHIQQ")
_MESSAGE_FIELDS = 2 + 4 + 8 + 8

COMPRESSIONS = ("none", "lz4", "zstd")


def _compressor(compression: str):
    """(chunk compression name, function) as the mcap package writes them."""
    if compression == "none":
        return "", None
    if compression == "lz4":
        import lz4.frame

        return "lz4", lz4.frame.compress
    if compression == "zstd":
        import zstandard

        return "zstd", zstandard.compress
    raise ValueError(f"compression {compression!r}; valid choices: {list(COMPRESSIONS)}")


def _record(opcode: int, *fields: bytes) -> bytes:
    body = b"".join(fields)
    return struct.pack("<BQ", opcode, len(body)) + body


def _prefixed(data: bytes) -> bytes:
    """MCAP String, Bytes and Map fields: a uint32 byte length, then the content."""
    return struct.pack("<I", len(data)) + data


def _string(text: str) -> bytes:
    return _prefixed(text.encode())


class McapWriter:
    """Write one MCAP file: ``add_schema``, ``add_channel``, then ``add_message`` (any order of
    channels and times; readers sort by the message indexes), ``finish`` at the end.

    Every completed chunk is handed to the OS at once, so a killed process leaves all of them.
    """

    def __init__(self, path: Path, *, chunk_size: int, compression: str, profile: str, library: str) -> None:
        self._compression, self._compress = _compressor(compression)
        self._chunk_size = chunk_size
        self._file = open(path, "wb")  # noqa: SIM115 - closed in finish()
        self._schemas: list[bytes] = []  # records, repeated in the summary
        self._channels: list[bytes] = []
        # the open chunk's records as parts, joined once per chunk: appending to a bytearray
        # instead costs half as much again per message (reallocations as it grows)
        self._parts: list[bytes] = []
        self._size = 0  # bytes in _parts
        self._index: dict[int, list[int]] = {}  # channel id -> [log time, offset in chunk, ...] of the open chunk
        self._counts: dict[int, int] = {}  # channel id -> messages in written chunks
        self._chunk_indexes: list[bytes] = []
        self._start: int | None = None  # log time range of the written chunks
        self._end: int | None = None
        self._write(MAGIC + _record(OP_HEADER, _string(profile), _string(library)))

    def _write(self, data: bytes) -> None:
        self._file.write(data)
        self._file.flush()

    def add_schema(self, name: str, encoding: str, data: bytes) -> int:
        schema_id = len(self._schemas) + 1  # 0 means "no schema"
        record = _record(OP_SCHEMA, struct.pack("<H", schema_id), _string(name), _string(encoding), _prefixed(data))
        self._schemas.append(record)
        self._write(record)
        return schema_id

    def add_channel(self, topic: str, message_encoding: str, schema_id: int, metadata: dict[str, str]) -> int:
        channel_id = len(self._channels) + 1
        pairs = b"".join(_string(k) + _string(v) for k, v in metadata.items())
        record = _record(
            OP_CHANNEL, struct.pack("<HH", channel_id, schema_id), _string(topic), _string(message_encoding), _prefixed(pairs)
        )
        self._channels.append(record)
        self._index[channel_id] = []
        self._counts[channel_id] = 0
        self._write(record)
        return channel_id

    def add_message(self, channel_id: int, sequence: int, log_time: int, publish_time: int, data: bytes) -> None:
        size = self._size
        self._index[channel_id] += (log_time, size)
        self._parts += (_MESSAGE_HEAD.pack(OP_MESSAGE, _MESSAGE_FIELDS + len(data), channel_id, sequence, log_time, publish_time), data)
        self._size = size = size + _MESSAGE_HEAD.size + len(data)
        if size >= self._chunk_size:
            self.flush_chunk()

    def time_range(self) -> tuple[int | None, int | None]:
        """First and last log time of all messages so far [ns], (None, None) before the first."""
        times = [t for index in self._index.values() for t in index[0::2]]
        times += [t for t in (self._start, self._end) if t is not None]
        return (min(times), max(times)) if times else (None, None)

    def flush_chunk(self) -> None:
        """Write the open chunk with its message indexes (one write, handed to the OS)."""
        if not self._parts:
            return
        data = b"".join(self._parts)
        times = [t for index in self._index.values() for t in index[0::2]]
        start, end = min(times), max(times)
        packed = self._compress(data) if self._compress else data
        chunk = _record(
            OP_CHUNK,
            struct.pack("<QQQI", start, end, len(data), zlib.crc32(data)),
            _string(self._compression),
            struct.pack("<Q", len(packed)),
            packed,
        )
        offset = self._file.tell()
        indexes = bytearray()
        offsets = bytearray()  # Map<channel id, offset of its message index record>
        for channel_id, index in self._index.items():
            if not index:
                continue
            offsets += struct.pack("<HQ", channel_id, offset + len(chunk) + len(indexes))
            indexes += _record(OP_MESSAGE_INDEX, struct.pack("<H", channel_id), _prefixed(struct.pack(f"<{len(index)}Q", *index)))
            self._counts[channel_id] += len(index) // 2
            index.clear()
        self._chunk_indexes.append(
            _record(
                OP_CHUNK_INDEX,
                struct.pack("<QQQQ", start, end, offset, len(chunk)),
                _prefixed(bytes(offsets)),
                struct.pack("<Q", len(indexes)),
                _string(self._compression),
                struct.pack("<QQ", len(packed), len(data)),
            )
        )
        self._write(chunk + indexes)
        self._parts.clear()
        self._size = 0
        self._start = start if self._start is None else min(start, self._start)
        self._end = end if self._end is None else max(end, self._end)

    def finish(self) -> None:
        """Write the last chunk, the summary and the footer, and close the file."""
        self.flush_chunk()
        self._write(_record(OP_DATA_END, struct.pack("<I", 0)))  # 0: no data section CRC
        summary_start = self._file.tell()
        statistics = _record(
            OP_STATISTICS,
            struct.pack(
                "<QHIIIIQQ",
                sum(self._counts.values()),
                len(self._schemas),
                len(self._channels),
                0,  # attachments
                0,  # metadata records
                len(self._chunk_indexes),
                self._start or 0,
                self._end or 0,
            ),
            _prefixed(b"".join(struct.pack("<HQ", c, n) for c, n in self._counts.items() if n)),
        )
        summary = bytearray()
        offsets = bytearray()
        for opcode, group in (
            (OP_SCHEMA, self._schemas),
            (OP_CHANNEL, self._channels),
            (OP_STATISTICS, [statistics]),
            (OP_CHUNK_INDEX, self._chunk_indexes),
        ):
            if group:
                records = b"".join(group)
                offsets += _record(OP_SUMMARY_OFFSET, struct.pack("<BQQ", opcode, summary_start + len(summary), len(records)))
                summary += records
        offsets_start = summary_start + len(summary)
        summary += offsets
        footer = struct.pack("<BQQQ", OP_FOOTER, 8 + 8 + 4, summary_start, offsets_start)
        crc = zlib.crc32(footer, zlib.crc32(summary))  # the summary and the footer up to this field
        self._write(bytes(summary) + footer + struct.pack("<I", crc) + MAGIC)
        self._file.close()
