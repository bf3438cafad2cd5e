"""The DDS setting of the tests, the benchmarks and the demo (`ros_graph.local_dds`): this host only,
over UDPv4 on the loopback, without Fast DDS's shared memory (in which a SIGKILLed process can block a
live publisher: benchmarks/dds_kill_stall.py). Checked on a real node process while it publishes:
its threads, its sockets, /dev/shm."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from sim_helpers import start_sim

pytestmark = [pytest.mark.node, pytest.mark.timeout(90)]


def _fastdds_shm_files() -> set[str]:
    shm = Path("/dev/shm")
    return {p.name for p in shm.iterdir() if "fastrtps" in p.name or "fast_datasharing" in p.name} if shm.is_dir() else set()


def _udp_local_addresses(pid: int) -> list[str]:
    """Local IPv4 addresses (dotted) of the UDP sockets process ``pid`` holds."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:  # closed meanwhile
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    addresses = []
    for line in Path(f"/proc/{pid}/net/udp").read_text().splitlines()[1:]:
        fields = line.split()
        if fields[9] in inodes:  # local_address is hex ADDR:PORT, the address little-endian
            addr = bytes.fromhex(fields[1].split(":")[0])[::-1]
            addresses.append(".".join(str(b) for b in addr))
    return addresses


def test_a_node_publishes_over_loopback_udp_without_shared_memory(launch, graph):
    from sensor_msgs.msg import JointState

    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"  # LOCALHOST would add shared memory
    assert Path(os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"]).is_file()
    shm_before = _fastdds_shm_files()
    states = []
    graph.node.create_subscription(JointState, "/joint_states", states.append, 10)
    proc = start_sim(launch, graph, "--ros-args", "-p", "mode:=realtime")
    graph.spin_until(lambda: len(states) >= 20, 30.0, "20 states of the sim node")

    pid = proc.proc.pid
    threads = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            threads.add((task / "comm").read_text().strip())
        except OSError:  # the thread ended meanwhile
            continue
    dds = sorted(t for t in threads if t.startswith("dds."))
    print("Fast DDS threads of the sim node:", dds)
    assert any(t.startswith("dds.udp.") for t in dds), dds
    assert not [t for t in dds if t.startswith("dds.shm")], f"shared-memory transport in use: {dds}"
    addresses = _udp_local_addresses(pid)
    print("UDP sockets bound to:", addresses)
    assert addresses and set(addresses) == {"127.0.0.1"}, addresses  # no multicast, no other interface
    assert _fastdds_shm_files() - shm_before == set()
    assert proc.running
