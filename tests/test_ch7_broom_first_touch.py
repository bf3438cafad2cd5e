"""Sec. 7.3 broom in process (no ROS): the first touch of the floor, at 1 kHz.

The planner's contact phase brings the tool frame to rest at the floor before it goes on to depth
(task_planner, ``StrokePlanner.contact``). That keeps the touch soft only if the frame is where the
head meets the floor: broom.yaml puts it on the head's lower edge, on which the inclined head rests.
With the frame 2.46 cm higher (the sim's broom_tcp, the head's end face) the edge meets the floor
halfway down the first leg, near its peak speed. Approach and contact phases, both hands on the broom
from config/sim_broom.yaml, the start poses from the controller's own frames (as the planner node
reads them from /wbc/tcp_pose).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from sim_helpers import REPO_ROOT as ROOT

sys.path.insert(0, str(ROOT / "examples"))
import ch7_window_in_process as exp  # the in-process Ch. 7 runner: controller config, plan sending

pytestmark = [pytest.mark.slow, pytest.mark.timeout(400)]

# broom.yaml's frames with the origin moved back from the lower edge to the sim's broom_tcp
AT_BROOM_TCP = {"broom": [0.0, 0.0, 1.0], "broom_left": [-0.67575, -0.00014, -0.00009]}


def first_touch(task_file: Path) -> tuple[np.ndarray, np.ndarray, float]:
    """(t [s] from the contact phase's start, upward floor force [N], the phase's planned duration [s])."""
    from justin_sim import SimConfig, Simulator
    from sim_helpers import sim_broom_start
    from task_planner import RobotInfo, load_task, plan_phase
    from wbc_controller.hierarchy_spec import load_hierarchy
    from wbc_controller.whole_body import WholeBodyController

    task = load_task(task_file, RobotInfo.from_yaml(exp.ROBOT))
    sim = Simulator(SimConfig(scene="scene"))
    positions, attachments = sim_broom_start()
    sim.set_configuration(positions)
    for side, tool in attachments:
        sim.attach_tool(tool, side)
    ctl = WholeBodyController(exp.controller_config(), load_hierarchy(ROOT / "config/hierarchies/justin_default.yaml"))
    head = sim.tools["broom"].tcp_site
    frames: dict[str, np.ndarray] = {}
    t, up = [], []

    def step(n: int, record: bool = False) -> None:
        for k in range(n):
            s = sim.state(include_tools=False)
            y, y_dot = ctl.generalized(dict(zip(s.joint_names, s.position)), dict(zip(s.joint_names, s.velocity)),
                                       tuple(s.base_pose), tuple(s.base_twist))
            out = ctl.compute(y, y_dot, s.time, 1e-3, report=k == n - 1)
            if k == n - 1:
                frames.update({name: pose.homogeneous for name, pose in out.tool_poses.items()})
            sim.set_joint_torques(out.torques)
            sim.set_base_twist(out.base_twist)
            sim.step()
            if record:
                t.append(s.time)
                R = sim.data.site_xmat[head].reshape(3, 3)
                up.append((R @ np.asarray(sim.tool_wrench("right").force))[2])

    step(1000)
    ctl.set_hierarchy(task.hierarchy, sim.state(include_tools=False).time, 0.5)
    step(1000)
    for phase, settle in (("approach", 1.5), ("contact", 0.5)):
        plan = plan_phase(task, phase, {name: frames[name] for name in ("broom", "broom_left")})
        exp.send_plan(ctl, plan, sim.state(include_tools=False).time)
        step(round((plan.duration + settle) * 1000), record=phase == "contact")
    return np.array(t) - t[0], np.array(up), plan.duration


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    spec = yaml.safe_load((ROOT / "config/tasks/broom.yaml").read_text())
    for name, position in AT_BROOM_TCP.items():
        spec["tools"][name]["grasp_tcp"]["position"] = position
    old = tmp_path_factory.mktemp("broom") / "broom_at_broom_tcp.yaml"
    old.write_text(yaml.safe_dump(spec))
    return {"on the edge": first_touch(ROOT / "config/tasks/broom.yaml"), "at broom_tcp": first_touch(old)}


def test_the_head_touches_the_floor_softly_when_the_frame_is_on_its_edge(runs):
    """Measured 2026-12-21: first contact 1.09 s into the 2.0 s phase (its reference rests at the floor at
    1.0 s), peak 11.8 N (-10 N limit), 10.3 N at its end. With the frame at broom_tcp: first contact at
    0.51 s, peak 20.2 N."""
    t, up, duration = runs["on the edge"]
    rest = duration / 2  # standoff 5 cm, depth 5 cm: both legs of the phase take the same time
    touch = t[np.argmax(up > 1.0)]
    print(f"on the edge: first contact at {touch:.2f} s of {duration:.2f} s, peak {up.max():.2f} N, "
          f"end {up[t > duration].mean():.2f} N")
    assert up.max() < 13.0
    assert 9.0 < up[t > duration].mean() < 11.0  # pressing at the limit when the phase ends
    assert touch > rest - 0.1  # the edge meets the floor where the reference comes to rest
    t_old, up_old, _ = runs["at broom_tcp"]
    touch_old = t_old[np.argmax(up_old > 1.0)]
    print(f"at broom_tcp: first contact at {touch_old:.2f} s, peak {up_old.max():.2f} N")
    assert up_old.max() > 16.0 and up_old.max() > up.max() + 5.0  # the test tells the two frames apart
    assert touch_old < rest - 0.3  # at broom_tcp the edge meets the floor halfway down the first leg
