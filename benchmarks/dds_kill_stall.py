#!/usr/bin/env python3
"""How long publish() can block in the publishing thread when one subscriber of the topic is SIGKILLed
(rmw_fastrtps_cpp, Fast DDS 2.14, synchronous publication: Jazzy's default).

    dds_kill_stall.py [--kills N] [--settings LOCALHOST/default SUBNET/UDPv4 SUBNET/config/dds/loopback_udp.xml ...]

For each setting RANGE/TRANSPORTS (``ROS_AUTOMATIC_DISCOVERY_RANGE`` / ``FASTDDS_BUILTIN_TRANSPORTS``,
or a Fast DDS XML profile file relative to the repository, ``FASTRTPS_DEFAULT_PROFILES_FILE``;
``default``: Fast DDS's shared memory + UDPv4; under LOCALHOST rmw_fastrtps configures shared memory
+ UDPv4 itself and ignores both), a child process of its own publishes a
JointState of the Justin-like robot's size (27 joints) at 1 kHz with the QoS the simulator uses for
/joint_states (reliable, keep last 10) and times every publish(). One subscriber process lives
throughout; a second one is started, matched and SIGKILLed ``N`` times, 1-2 s after its start.
Printed per setting: kills, kills after which a publish() took more than 50 ms, the longest
publish() within 2 s after a kill, and the median over the kills of that longest publish().

A node's loop that blocks in publish() stops for that long: the simulator's physics, or the
controller's cycle (its watchdog then holds, see the wbc_controller README). A publisher that does not
report within ``HUNG`` seconds is counted as hung and ended (the setting's remaining kills are not
run). Takes ~4 s per kill (~14 min for the default settings).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import random
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ros_graph import LOOPBACK_PROFILE, REPO_ROOT

SUBSCRIBER = """
import sys, rclpy
from sensor_msgs.msg import JointState
rclpy.init()
node = rclpy.create_node(sys.argv[1])
node.create_subscription(JointState, "/joint_states", lambda m: None, 10)
rclpy.spin(node)
"""
BLOCKED = 0.05  # [s] a publish() longer than this counts as blocked
HUNG = 30.0  # [s] no report from the publisher for this long: hung


def _subscriber(name: str) -> subprocess.Popen:
    """A subscriber in the publisher's process group (the parent ends the group)."""
    return subprocess.Popen([sys.executable, "-c", SUBSCRIBER, name], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)


def _kill(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.kill()
    proc.wait()


def child(kills: int) -> None:
    """Publish at 1 kHz, kill the second subscriber ``kills`` times; print a KILL line after each."""
    import rclpy
    from sensor_msgs.msg import JointState

    rclpy.init()
    node = rclpy.create_node("dds_kill_stall")
    pub = node.create_publisher(JointState, "/joint_states", 10)
    msg = JointState(name=[f"joint_{i}" for i in range(27)], position=[0.0] * 27, velocity=[0.0] * 27,
                     effort=[0.0] * 27)
    live, victim = _subscriber("live_subscriber"), None
    worst: list[float] = []
    try:
        now = time.monotonic()
        t_start, t_kill, t_end, t_matched_by = now + 3.0, None, None, None  # 3 s for the live one to match
        longest = 0.0
        next_pub = now
        while len(worst) < kills:
            t0 = time.monotonic()
            pub.publish(msg)
            t1 = time.monotonic()
            if t_end is not None:  # after the kill
                longest = max(longest, t1 - t0)
            if victim is None and t1 >= t_start:
                victim = _subscriber("victim_subscriber")
                t_kill, t_end, t_matched_by = t1 + 1.0 + random.random(), None, t1 + 20.0
            elif victim is not None and t_end is None and t1 >= t_kill:
                if pub.get_subscription_count() < 2:  # not matched yet: a kill would show nothing
                    if t1 > t_matched_by:
                        raise SystemExit("the second subscriber was not matched within 20 s")
                    t_kill = t1 + 0.1
                else:
                    _kill(victim)
                    t_end, longest = time.monotonic() + 2.0, 0.0
            elif t_end is not None and t1 >= t_end:
                worst.append(longest)
                print(f"KILL {longest}", flush=True)
                victim, t_start, t_kill, t_end = None, t1, None, None
            next_pub += 0.001
            time.sleep(max(0.0, next_pub - time.monotonic()))
    finally:
        for proc in (victim, live):
            if proc is not None:
                _kill(proc)
        node.destroy_node()
        rclpy.try_shutdown()


def run_setting(setting: str, kills: int, env: dict[str, str]) -> tuple[list[float], bool]:
    """(longest publish() after each kill [s], hung) for one setting RANGE/TRANSPORTS."""
    discovery_range, transports = setting.split("/", 1)
    env = dict(env)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = discovery_range
    env.pop("FASTDDS_BUILTIN_TRANSPORTS", None)
    env.pop("FASTRTPS_DEFAULT_PROFILES_FILE", None)
    if transports.endswith(".xml"):
        env["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(REPO_ROOT / transports)
    elif transports != "default":
        env["FASTDDS_BUILTIN_TRANSPORTS"] = transports
    proc = subprocess.Popen([sys.executable, __file__, "--child", "--kills", str(kills)], env=env,
                            stdout=subprocess.PIPE, text=True, start_new_session=True)
    worst: list[float] = []
    hung = False
    try:
        while len(worst) < kills:
            ready, _, _ = select.select([proc.stdout], [], [], HUNG)
            if not ready:
                hung = True
                break
            line = proc.stdout.readline()
            if not line:
                raise SystemExit(f"{setting}: the publisher ended early (rc {proc.wait()})")
            if line.startswith("KILL "):
                worst.append(float(line.split()[1]))
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)  # the publisher and its subscribers
        proc.wait()
    return worst, hung


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kills", type=int, default=40)
    ap.add_argument("--settings", nargs="+",
                    default=["LOCALHOST/default", "SUBNET/default", "SUBNET/UDPv4", f"SUBNET/{LOOPBACK_PROFILE.relative_to(REPO_ROOT)}"])
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.kills)
        return
    env = dict(os.environ)
    env.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))
    rows = [(setting, *run_setting(setting, args.kills, env)) for setting in args.settings]
    print(f"publish() of /joint_states at 1 kHz while a subscriber is SIGKILLed ({time.strftime('%Y-%m-%d %H:%M')})")
    print(f"{'range/transports':<36}{'kills':>7}{'blocked > 50 ms':>17}{'longest [ms]':>14}{'median [ms]':>13}  hung")
    for setting, worst, hung in rows:
        w = sorted(worst) or [float("nan")]
        longest = f"> {HUNG * 1e3:.0f}" if hung else f"{1e3 * w[-1]:.1f}"
        print(f"{setting:<36}{len(worst) + hung:>7}{sum(x > BLOCKED for x in worst) + hung:>17}{longest:>14}"
              f"{1e3 * w[len(w) // 2]:>13.2f}  {'yes, after kill ' + str(len(worst) + 1) if hung else 'no'}")


if __name__ == "__main__":
    main()
