#!/usr/bin/env python3
"""Instructions per control cycle, counted by valgrind's callgrind: a measure of the code's cost
that does not follow the load of this shared machine (its wall times swing 2-5x by the hour).

    source scripts/env.sh && python benchmarks/bench_instructions.py [--cycles 100] [--cases fig63,ch3_neutral]

Each case runs this script twice as a child under callgrind, with the same set-up and warm-up and
then 0 and N measured cycles; (total of the second - total of the first) / N is the count per
cycle, split by the shared object that executed the instructions (their self cost). With
PYTHONHASHSEED=0 and OPENBLAS_NUM_THREADS=1 (both set here, also where the replayed states are
recorded) and the cyclic garbage collector emptied before the measured cycles, repeated runs of
the same code give the same counts; between commits, differences below ~0.5 % are memory layout.
Cases:
  ch3_neutral, ch3_close  the Chapter 3 set of bench_tasks.py (RobotState + every task + the
                          platform singularity avoidance), neutral pose / hands close together;
  fig63                   WholeBodyController.compute(report=False), the Fig. 6.3 hierarchy on the
                          states of a simulated step response (as 9 of 10 cycles in the node);
  fig63_report            the same with report=True (storages and task reports, every 10th cycle).
Takes ~1.5 min per case on 2 cores. Needs valgrind (on every machine of this project's kind).
"""

from __future__ import annotations

import argparse
import gc
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
CASES = ("ch3_neutral", "ch3_close", "fig63", "fig63_report")
WARMUP = 50
# the same hash order and OpenBLAS on one thread: the same floating-point sums, states and counts
_ENV = dict(os.environ, PYTHONHASHSEED="0", OPENBLAS_NUM_THREADS="1")
# shared objects grouped by what they are (the first matching pattern on the file name wins)
GROUPS = (
    ("python", r"^python3|^libpython"),
    ("numpy", r"^_multiarray|^_umath|^_pocketfft|^lapack_lite|^_linalg"),
    ("openblas", r"openblas"),
    ("eigenpy", r"eigenpy"),
    ("pinocchio", r"pinocchio"),
    ("coal", r"coal|hpp-fcl|hpp_fcl"),
    ("boost", r"boost"),
    ("libc, libm", r"^libc[.-]|^libm[.-]|^ld-linux"),
    ("libstdc++", r"^libstdc"),
)


def _ch3_cycle(close: bool, cycles: int):
    """bench_tasks.py's cycle on its slow motion about its pose (states computed beforehand)."""
    import numpy as np
    from bench_tasks import build, configuration, motion_phase, set_targets, slow_motion
    from wbc_controller.model import RobotModel
    from wbc_controller.tasks import PlatformSingularityAvoidance

    robot = RobotModel.from_yaml(ROOT / "config" / "robots" / "justin.yaml")
    y = configuration(robot, close)
    phase = motion_phase(robot)
    states = [slow_motion(y, phase, c) for c in range(cycles)]
    tasks = build(robot)
    set_targets(tasks, robot, y)
    tasks = list(tasks.values())
    sap = PlatformSingularityAvoidance.from_robot(robot, d0=0.2, f_max=2.0)

    def cycle(k: int) -> None:
        s = robot.state(*states[k])
        tau = np.zeros(robot.nv)
        for task in tasks:
            tau += task.evaluate(s).tau
        sap.compute(0.2, 0.1, 0.5)

    return cycle


def _fig63_cycle(states_file: str, report: bool):
    import numpy as np
    from bench_controller import _controller, _step_target

    d = np.load(states_file)
    ys, yds, ts = d["y"], d["y_dot"], d["t"]
    ctl = _controller("config/hierarchies/justin_default.yaml", "projector_stack")

    def cycle(k: int) -> None:
        if k == WARMUP:
            _step_target(ctl)
        ctl.compute(ys[k], yds[k], float(ts[k]), 0.001, report=report)

    return cycle


def child(case: str, cycles: int, measured: int, states_file: str) -> None:
    """Set-up and warm-up identical in every run, then ``measured`` cycles."""
    sys.path.insert(0, str(HERE))
    total = WARMUP + cycles
    ch3 = case.startswith("ch3")
    cycle = _ch3_cycle(case == "ch3_close", total) if ch3 else _fig63_cycle(states_file, case == "fig63_report")
    for k in range(WARMUP):
        cycle(k)
    gc.collect()  # the cyclic collector starts the measured cycles empty in every run and commit
    for k in range(WARMUP, WARMUP + measured):
        cycle(k)


def record_states(path: str, cycles: int) -> None:
    """States of the closed loop of the simulator and the Fig. 6.3 controller (a step of the right
    TCP after the warm-up), as bench_controller.py times them."""
    import numpy as np
    from bench_controller import _controller, _step_target
    from justin_sim import SimConfig, Simulator

    ctl = _controller("config/hierarchies/justin_default.yaml", "projector_stack")
    sim = Simulator(SimConfig(scene="empty"))
    ys, yds, ts = [], [], []
    for k in range(WARMUP + cycles):
        if k == WARMUP:
            _step_target(ctl)
        s = sim.state(include_tools=False)
        y, y_dot = ctl.generalized(dict(zip(s.joint_names, s.position)), dict(zip(s.joint_names, s.velocity)),
                                   tuple(s.base_pose), tuple(s.base_twist))
        ys.append(y)
        yds.append(y_dot)
        ts.append(s.time)
        out = ctl.compute(y, y_dot, s.time, 0.001, report=k % 10 == 0)
        sim.set_joint_torques(out.torques)
        sim.set_base_twist(out.base_twist)
        sim.step()
    np.savez(path, y=np.array(ys), y_dot=np.array(yds), t=np.array(ts))


def self_cost_by_object(path: Path) -> tuple[dict[str, int], int]:
    """Self cost (Ir) per shared object of one callgrind output file, and the file's total.

    Cost lines ("position Ir") count for the current ``ob=``; the line after ``calls=`` is the
    inclusive cost of a call and is skipped. ``ob=``/``cob=`` names are compressed as "(id) name"
    on first use and "(id)" afterwards (callgrind's format, shared id space)."""
    names: dict[str, str] = {}
    cost: dict[str, int] = defaultdict(int)
    ob, skip, total = "?", False, 0

    def name(spec: str) -> str:
        m = re.match(r"\((\d+)\)\s*(.*)", spec)
        if not m:
            return spec
        if m.group(2):
            names[m.group(1)] = m.group(2)
        return names.get(m.group(1), spec)

    with open(path) as f:
        for line in f:
            c = line[:1]
            if c.isdigit() or c in "+-*":
                if skip:
                    skip = False
                    continue
                parts = line.split()
                if len(parts) > 1:
                    cost[ob] += int(parts[1])
            elif line.startswith("ob="):
                ob = name(line[3:].strip())
            elif line.startswith("cob="):
                name(line[4:].strip())
            elif line.startswith("calls="):
                skip = True
            elif line.startswith(("summary:", "totals:")):
                total = max(total, int(line.split()[1]))
    return dict(cost), total


def _group(obj: str) -> str:
    base = os.path.basename(obj)
    for label, pattern in GROUPS:
        if re.search(pattern, base):
            return label
    return "other"


def count(case: str, cycles: int, measured: int, states_file: str, tmp: Path) -> tuple[dict[str, int], int]:
    """One child run under callgrind: its self cost per group and its total (largest process)."""
    out = tmp / f"cg.{case}.{measured}"
    out.mkdir()
    cmd = ["valgrind", "--tool=callgrind", "--trace-children=yes", f"--callgrind-out-file={out}/cg.%p",
           sys.executable, __file__, "--child", case, "--cycles", str(cycles), "--measured", str(measured),
           "--states", states_file]
    res = subprocess.run(cmd, cwd=ROOT, env=_ENV, capture_output=True, text=True, timeout=1800)
    if res.returncode != 0:
        raise SystemExit(f"callgrind run of {case} failed (rc {res.returncode}):\n{res.stderr[-2000:]}")
    best: tuple[dict[str, int], int] = ({}, -1)
    for f in out.iterdir():  # the interpreter may start helper processes: the measured one is the largest
        by_obj, total = self_cost_by_object(f)
        if total > best[1]:
            best = (by_obj, total)
    grouped: dict[str, int] = defaultdict(int)
    for obj, ir in best[0].items():
        grouped[_group(obj)] += ir
    if sum(grouped.values()) != best[1]:
        raise SystemExit(f"{case}: the per-object costs ({sum(grouped.values())}) do not add up to the total ({best[1]})")
    return dict(grouped), best[1]


LABELS = {"ch3_neutral": "Ch. 3 set, neutral pose", "ch3_close": "Ch. 3 set, hands close together",
          "fig63": "Fig. 6.3 cycle (report=False)", "fig63_report": "Fig. 6.3 cycle with reports"}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycles", type=int, default=100, help="measured cycles per case")
    ap.add_argument("--cases", default=",".join(CASES), help=f"comma-separated, of {', '.join(CASES)}")
    ap.add_argument("--child", choices=CASES, help=argparse.SUPPRESS)
    ap.add_argument("--measured", type=int, default=0, help=argparse.SUPPRESS)
    ap.add_argument("--states", default="", help=argparse.SUPPRESS)
    ap.add_argument("--record", default="", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.child, args.cycles, args.measured, args.states)
        return 0
    if args.record:
        sys.path.insert(0, str(HERE))
        record_states(args.record, args.cycles)
        return 0
    cases = [c for c in args.cases.split(",") if c]
    if not cases or set(cases) - set(CASES):
        ap.error(f"--cases takes a comma-separated list of {', '.join(CASES)}, got {args.cases!r}")
    if args.cycles < 1:
        ap.error(f"--cycles must be >= 1, got {args.cycles}")
    if shutil.which("valgrind") is None:
        print("bench_instructions: valgrind is not on PATH (Debian package valgrind)", file=sys.stderr)
        return 2
    sys.path.insert(0, str(HERE))
    start = time.monotonic()
    rows = []
    with tempfile.TemporaryDirectory(prefix="wbc_instr_") as tmp:
        states = os.path.join(tmp, "states.npz")
        if any(c.startswith("fig63") for c in cases):  # recorded in the environment of the counts
            subprocess.run([sys.executable, __file__, "--record", states, "--cycles", str(args.cycles)],
                           cwd=ROOT, env=_ENV, check=True, timeout=600)
        for case in cases:
            print(f"counting {case} ...", file=sys.stderr, flush=True)
            base, t0 = count(case, args.cycles, 0, states, Path(tmp))
            full, t1 = count(case, args.cycles, args.cycles, states, Path(tmp))
            per = {g: (full.get(g, 0) - base.get(g, 0)) / args.cycles for g in set(base) | set(full)}
            rows.append((case, (t1 - t0) / args.cycles, per))
    groups = [g for g, _ in GROUPS] + ["other"]
    print(f"\ninstructions per cycle (callgrind; {args.cycles} cycles after {WARMUP} warm-up; "
          f"{time.strftime('%Y-%m-%d')}; {sys.version.split()[0]} at {os.path.realpath(sys._base_executable)}; "
          f"{(time.monotonic() - start) / 60:.1f} min)")
    print(f"{'case':<34}{'total [k]':>10}" + "".join(f"{g[:10]:>11}" for g in groups))
    for case, total, per in rows:
        print(f"{LABELS[case]:<34}{total / 1e3:>10.1f}" + "".join(f"{per.get(g, 0.0) / 1e3:>11.1f}" for g in groups))
    return 0


if __name__ == "__main__":
    sys.exit(main())
