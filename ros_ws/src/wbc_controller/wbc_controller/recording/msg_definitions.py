"""ROS 2 message definitions in the ``ros2msg`` form that rosbag2's MCAP storage writes as schema.

The schema of ``pkg/msg/Type`` is the text of its ``.msg`` file followed by the definition of every
message type it depends on, each introduced by a separator line and ``MSG: pkg/Type``. Definitions
are read from the ``share/<pkg>/msg/`` directories of the ament index, so custom interfaces
(wbc_msgs) work like the standard ones.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

SEPARATOR = "=" * 80
PRIMITIVES = frozenset(
    [
        "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
        "int32", "uint32", "int64", "uint64", "string", "wstring",
    ]
)


class MessageDefinitionError(LookupError):
    """A message type's definition cannot be found (unknown package or type, or not a message)."""


@cache
def _msg_file(package: str, name: str) -> Path:
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        share = Path(get_package_share_directory(package))
    except PackageNotFoundError:
        raise MessageDefinitionError(f"package {package!r} of message type {package}/msg/{name} is not installed") from None
    path = share / "msg" / f"{name}.msg"
    if not path.is_file():
        raise MessageDefinitionError(
            f"{package}/msg/{name}: no {path}; only message types (not service or action internals) can be recorded"
        )
    return path


def _split(msgtype: str) -> tuple[str, str]:
    parts = msgtype.split("/")
    if len(parts) == 3 and parts[1] == "msg":
        return parts[0], parts[2]
    if len(parts) == 2:
        return parts[0], parts[1]
    raise MessageDefinitionError(f"{msgtype!r} is not a message type name like 'std_msgs/msg/Header'")


def _dependencies(package: str, text: str) -> list[str]:
    """Non-primitive field types of a .msg text as 'pkg/Type' (constants are always primitive)."""
    deps = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        base = re.split(r"[\[<]", line.split()[0], maxsplit=1)[0]  # drop array and bound suffixes
        if base in PRIMITIVES:
            continue
        if "/" not in base:
            base = "std_msgs/Header" if base == "Header" else f"{package}/{base}"
        deps.append(base.replace("/msg/", "/"))
    return deps


@cache
def ros2msg_definition(msgtype: str) -> str:
    """Full ``ros2msg`` schema text of ``msgtype`` (e.g. ``wbc_msgs/msg/StorageFunctions``)."""
    package, name = _split(msgtype)
    text = _msg_file(package, name).read_text()
    parts = [text.rstrip("\n")]
    seen: set[str] = set()
    queue = _dependencies(package, text)
    while queue:
        dep = queue.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        dpkg, dname = dep.split("/")
        dtext = _msg_file(dpkg, dname).read_text()
        parts.append(f"{SEPARATOR}\nMSG: {dpkg}/{dname}\n{dtext.rstrip(chr(10))}")
        queue.extend(_dependencies(dpkg, dtext))
    return "\n".join(parts) + "\n"
