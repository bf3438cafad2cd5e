"""analyze_bag on a bag of a known scenario: the numbers it reports are the scenario's."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from ros_graph import entry_script

pytestmark = pytest.mark.timeout(120)

DT = 0.01  # sample period of the scenario [s]
T_END = 5.0
T0_NS = 1_800_000_000_000_000_000  # recording (log) time of the first sample [ns]


def S1(t):
    return 2.0 * math.exp(-4.0 * t)  # reaches 1 % at ln(100)/4 = 1.151 s


def S2(t):  # a bump at 0.5 s, before level 1 converged: allowed
    return math.exp(-t) + 0.3 * math.exp(-(((t - 0.5) / 0.05) ** 2))


def S3(t):  # a rise of ~0.01 J at 4.8 s, after levels 1 and 2 converged (4.61 s): a violation
    return math.exp(-0.5 * t) + 0.01 * math.exp(-(((t - 4.8) / 0.03) ** 2))


def write_scenario(bag: Path) -> None:
    from builtin_interfaces.msg import Time
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState
    from wbc_controller.recording import BagWriter
    from wbc_msgs.msg import HierarchyState, LevelStorage, StorageFunctions, TaskState

    w = BagWriter(bag)
    topics = {
        name: w.add_topic(name, msgtype)
        for name, msgtype in [
            ("/storage_functions", "wbc_msgs/msg/StorageFunctions"),
            ("/hierarchy_state", "wbc_msgs/msg/HierarchyState"),
            ("/odom", "nav_msgs/msg/Odometry"),
            ("/joint_states", "sensor_msgs/msg/JointState"),
            ("/joint_effort_command", "sensor_msgs/msg/JointState"),
            ("/tool_wrenches/right", "geometry_msgs/msg/WrenchStamped"),
            ("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray"),
        ]
    }

    def put(topic, msg, t, extra_ns=0):
        w.write(topics[topic], serialize_message(msg), T0_NS + round(t * 1e9) + extra_ns)

    for k in range(round(T_END / DT) + 1):
        t = k * DT
        stamp = Time(sec=int(t), nanosec=round((t - int(t)) * 1e9))
        sf = StorageFunctions(hierarchy="scenario", levels=[
            LevelStorage(name="level_1", storage=S1(t)),
            LevelStorage(name="level_2", storage=S2(t)),
            LevelStorage(name="level_3", storage=S3(t)),
        ], mobile_base=LevelStorage(name="mobile_base", storage=0.5 * math.exp(-t)))
        sf.header.stamp = stamp
        put("/storage_functions", sf, t)
        active = 1.0 <= t + 1e-9 < 1.5 or 3.0 <= t + 1e-9 < 3.2
        hs = HierarchyState(name="scenario", cycle_time=0.0004 if k % 2 else 0.0002, tasks=[
            TaskState(name="collision_l_r", type="self_collision", level=0, activation=1.0 if active else 0.0,
                      projected_torque_ratio=0.8 if active else 0.0),
            TaskState(name="right_tcp", type="cartesian_impedance", level=1, activation=1.0,
                      error_norm=0.2 * math.exp(-5.0 * t), projected_torque_ratio=0.5),
        ])
        hs.header.stamp = stamp
        put("/hierarchy_state", hs, t)
        odom = Odometry()
        odom.header.stamp = stamp
        odom.twist.twist.linear.x, odom.twist.twist.linear.y = 0.3 * math.sin(t), 0.4 * math.sin(t)
        odom.twist.twist.angular.z = -0.7 * math.sin(t)
        put("/odom", odom, t)
        js = JointState(name=["wheel_fl_steer", "wheel_fr_steer", "left_arm_1"],
                        velocity=[1.9 if k == 250 else 0.1, -0.2, 5.0], position=[0.0] * 3, effort=[0.0] * 3)
        js.header.stamp = stamp
        put("/joint_states", js, t)
        cmd = JointState(name=["left_arm_1"], effort=[0.0])
        cmd.header.stamp = stamp
        put("/joint_effort_command", cmd, t, extra_ns=400_000)  # answered 0.4 ms after the state
        ws = WrenchStamped()
        ws.header.stamp = stamp
        ws.wrench.force.x = 12.0 if k == 300 else 3.0
        ws.wrench.force.y = -9.0 if k == 400 else 0.0  # |F| = 9.49 N there
        put("/tool_wrenches/right", ws, t)
        if k % 50 == 0:
            level = DiagnosticStatus.ERROR if k in (100, 150) else (DiagnosticStatus.WARN if k == 200 else DiagnosticStatus.OK)
            diag = DiagnosticArray(status=[DiagnosticStatus(level=level, name="wbc_controller",
                                                            message="stale state: holding" if level == DiagnosticStatus.ERROR else "ok")])
            diag.header.stamp = stamp
            put("/diagnostics", diag, t)
    w.close()


def test_analysis_reports_the_scenario_numbers(tmp_path):
    bag = tmp_path / "scenario"
    write_scenario(bag)
    out = subprocess.run(
        [sys.executable, str(entry_script("wbc_controller", "analyze_bag")), str(bag),
         "--json", str(tmp_path / "summary.json"), "--force-limit", "10"],
        capture_output=True, text=True, timeout=90,
    )
    assert out.returncode == 0, out.stderr
    print(out.stdout)
    s = json.loads((tmp_path / "summary.json").read_text())
    st = {x["level"]: x for x in s["storage"]}
    assert st["level_1"]["converged_at"] == pytest.approx(1.16, abs=1e-9)  # first sample after 1.151 s
    assert st["level_2"]["converged_at"] == pytest.approx(4.61, abs=1e-9)  # ln(100) = 4.605 s
    assert st["level_3"]["converged_at"] is None
    assert st["level_1"]["monotonic"] and st["level_2"]["monotonic"]
    assert st["level_2"]["monotonic_after"] == pytest.approx(1.16)  # the bump at 0.5 s does not count
    assert st["level_3"]["monotonic_after"] == pytest.approx(4.61)
    assert st["level_3"]["monotonic"] is False
    s3 = np.array([S3(k * DT) for k in range(461, round(T_END / DT) + 1)])  # samples from 4.61 s on
    rise = max(s3[j] - s3[:j + 1].min() for j in range(len(s3)))
    assert 0.005 < rise < 0.01
    assert st["level_3"]["max_increase"] == pytest.approx(rise, rel=1e-9)
    assert st["mobile_base"]["initial"] == pytest.approx(0.5) and st["mobile_base"]["monotonic"]
    acts = {a["task"]: a for a in s["activations"]}
    assert list(acts) == ["collision_l_r"]  # the always-active Cartesian task is not a unilateral one
    assert acts["collision_l_r"]["count"] == 2
    np.testing.assert_allclose(acts["collision_l_r"]["lengths"], [0.5, 0.2], atol=1e-9)
    assert acts["collision_l_r"]["max_ratio"] == pytest.approx(0.8)
    e = s["task_errors"]["right_tcp"]
    assert e["max"] == pytest.approx(0.2) and e["final"] == pytest.approx(0.2 * math.exp(-25.0))
    assert s["contact_force_peak"]["/tool_wrenches/right"] == pytest.approx(12.0)
    assert s["contact_force_limit_ok"]["/tool_wrenches/right"] is False
    assert s["base_speed_peak"] == pytest.approx(0.5, abs=1e-4)  # |(0.3, 0.4)| sin(t) near t = pi/2
    assert s["base_yaw_rate_peak"] == pytest.approx(0.7, abs=1e-4)
    assert s["steering_rate_peak"] == pytest.approx(1.9)  # only the steering joints count
    assert s["latency_ms"]["p50"] == pytest.approx(0.4, abs=1e-3)
    assert s["loop_rate"] == pytest.approx(1 / DT, rel=1e-6)
    assert s["cycle_time_ms"]["p99"] == pytest.approx(0.4, abs=1e-6)
    assert s["diagnostics"]["errors"] == 2 and s["diagnostics"]["warnings"] == 1
    assert s["diagnostics"]["error_messages"] == ["wbc_controller: stale state: holding"]
    assert "contact force peak /tool_wrenches/right: 12.000 N (limit 10 N: EXCEEDED)" in out.stdout and "NO (+" in out.stdout
    assert "mobile_base: S_m (5.21), whole system" in out.stdout  # not read as the base's energy alone
    assert "so NO in such a run is no instability" in out.stdout  # level_3 rises: the verdict is explained
    for png in ("storage.png", "activations.png", "tcp_error_force.png", "base.png"):
        assert (bag / "plots" / png).stat().st_size > 10_000, png


def test_the_contact_force_peak_of_one_axis_is_checked_against_the_limit(tmp_path):
    """``--force-axis y``: the peak of |F_y| (9 N at one sample), not of |F| (12 N where F_x peaks)."""
    from wbc_controller.analysis import read_run, summarize

    bag = tmp_path / "scenario"
    write_scenario(bag)
    run = read_run(bag)
    s = summarize(run, force_limit=10.0, force_axis="y")
    assert s.contact_force_peak["/tool_wrenches/right"] == pytest.approx(9.0)
    assert s.contact_force_limit_ok["/tool_wrenches/right"] is True
    assert summarize(run, force_limit=10.0).contact_force_peak["/tool_wrenches/right"] == pytest.approx(12.0)
    with pytest.raises(ValueError, match="force_axis must be one of"):
        summarize(run, force_axis="pressing")
    out = subprocess.run([sys.executable, str(entry_script("wbc_controller", "analyze_bag")), str(bag), "--no-plots",
                          "--force-axis", "x", "--force-limit", "12.5"], capture_output=True, text=True, timeout=90)
    assert out.returncode == 0, out.stderr
    assert "contact force peak /tool_wrenches/right: 12.000 N along x (limit 12.5 N: ok)" in out.stdout


def test_the_start_up_wait_is_reported_apart_from_the_latency():
    """The simulator repeats its first state every 100 ms until a controller answers (lockstep):
    that wait (here 1.5 s) is the start-up, not a cycle's latency.  A state repeated later, because
    its answer was late, still counts from its first sending."""
    from wbc_controller.analysis import format_summary, summarize
    from wbc_controller.analysis.series import RunSeries

    dt = 1e-3
    state_stamps = [0.0] * 16 + [dt * k for k in range(1, 200)]
    state_logs = [0.1 * j for j in range(16)] + [1.5 + 0.002 * k for k in range(1, 200)]
    state_stamps += [dt * 199]  # step 199's answer is 150 ms late: the simulator sent it again
    state_logs += [state_logs[-1] + 0.1]
    command_stamps = [dt * k for k in range(200)]
    command_logs = [1.5] + [1.5 + 0.002 * k + 0.0005 for k in range(1, 199)] + [1.5 + 0.002 * 199 + 0.15]
    order = np.argsort(state_logs, kind="stable")
    run = RunSeries(state_stamps_log=(np.array(state_stamps)[order], np.array(state_logs)[order]),
                    command_stamps_log=(np.array(command_stamps), np.array(command_logs)))
    s = summarize(run)
    assert s.first_command_wait_ms == pytest.approx(1500.0)
    assert s.latency_ms["p50"] == pytest.approx(0.5, abs=1e-6)
    assert s.latency_ms["max"] == pytest.approx(150.0, abs=1e-6)  # from the first sending, not the repeat
    text = format_summary(s)
    assert "first command 1500.000 ms after its state (start-up, not in the latency)" in text
    assert "max 150.000 ms" in text


def test_analysis_reindexes_a_cut_off_bag_and_rejects_a_non_bag(tmp_path):
    bag = tmp_path / "cut"
    write_scenario(bag)
    mcap = next(bag.glob("*.mcap"))
    with open(mcap, "r+b") as fh:
        fh.truncate(mcap.stat().st_size // 2)
    script = str(entry_script("wbc_controller", "analyze_bag"))
    out = subprocess.run([sys.executable, script, str(bag), "--no-plots"], capture_output=True, text=True, timeout=90)
    assert out.returncode == 0, out.stderr
    assert "reindexing" in out.stdout and "run duration" in out.stdout
    bad = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 1 and "not a rosbag2 directory" in bad.stderr


def test_a_hierarchy_switch_keeps_the_hierarchies_storages_apart(tmp_path):
    from rclpy.serialization import serialize_message
    from wbc_controller.analysis import read_run, summarize
    from wbc_controller.recording import BagWriter
    from wbc_msgs.msg import LevelStorage, StorageFunctions

    w = BagWriter(tmp_path / "switch")
    topic = w.add_topic("/storage_functions", "wbc_msgs/msg/StorageFunctions")
    for k in range(20):
        name = "first" if k < 10 else "second"
        msg = StorageFunctions(hierarchy=name, levels=[LevelStorage(name="task", storage=1.0 / (k % 10 + 1))])
        msg.header.stamp.sec = k
        w.write(topic, serialize_message(msg), T0_NS + k * 1_000_000_000)
    w.close()
    run = read_run(tmp_path / "switch")
    assert sorted(run.storage) == ["first/task", "second/task"]
    assert [len(t) for t, _ in run.storage.values()] == [10, 10]
    summary = {s.level: s for s in summarize(run).storage}
    assert summary["second/task"].monotonic and summary["second/task"].monotonic_after == 0.0
