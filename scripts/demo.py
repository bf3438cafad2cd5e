#!/usr/bin/env python3
"""The demo: simulator, controller, planner and recorder as separate processes execute a Chapter 7
task (default: wipe the window), then the recorded bag is analysed.

    ./run.sh                      # wipe the window
    ./run.sh --task mug           # or: broom
    ./run.sh --render             # also render the robot offscreen: PNG frames + animated GIF
    ./run.sh --report             # only the workspace report

The simulator runs in lockstep with the controller (deterministic; slower than real time on a
2-core machine). Progress is printed while the task runs; Ctrl-C cancels the goal and stops every
process cleanly. The bag goes to bags/<date>_demo_<task>/, its plots to bags/<...>/plots/, and with
--render the simulator's frames (MuJoCo offscreen, EGL; no display needed) to bags/<...>/frames/.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from ros_graph import NodeProcess, TestGraph, entry_script, local_dds  # noqa: E402

TOOLS = {"window": ["right:wiper"], "mug": ["right:sponge"], "broom": ["right:broom", "left:broom"]}  # held from the start
# the contact force the analysis checks, on an axis of the frame /tool_wrenches/right reports in (the held
# tool's tool frame), with the issue's 10 %: Table 7.1's +10 N along the wiper's x, and the sponge's +-20 N
# along its x, the axis it presses along (the sponge's task frame is the sim's sponge_tcp). The broom's limit
# is on an axis of its task frame, which the reported tool frames are not: its peaks have no verdict.
FORCE_CHECKS = {"window": ("x", 11.0), "mug": ("x", 22.0)}
# the simulator's start, loaded after config/sim.yaml (the broom task starts in a sweeping pose, not at home)
SIM_START = {"broom": ROOT / "config" / "sim_broom.yaml"}


def start(name: str, script: Path, args: list[str], logs: Path, graph: TestGraph, node: str) -> NodeProcess:
    print(f"  starting {name:<11} (log: {logs / (name + '.log')})", flush=True)
    proc = NodeProcess(script, args, log_path=logs / f"{name}.log")
    graph.wait_for_node(node, timeout=60.0, process=proc)
    return proc


def run_task(task: str, graph: TestGraph) -> tuple[bool, str]:
    from rclpy.action import ActionClient
    from wbc_msgs.action import ExecuteTask

    client = ActionClient(graph.node, ExecuteTask, "/execute_task")
    graph.spin_until(client.server_is_ready, 30.0, "the planner's /execute_task")
    state = {"phase": "", "progress": 0.0}
    # on a terminal one line, rewritten; into a file or a pipe a line per phase and per 10 % of it
    tty = sys.stdout.isatty()

    def on_feedback(msg) -> None:
        fb = msg.feedback
        step = int(fb.progress * 10.0)
        if not tty and fb.phase == state["phase"] and step == int(state["progress"] * 10.0):
            return
        state["phase"], state["progress"] = fb.phase, fb.progress
        levels = " ".join(f"{lv.name}={lv.storage:.3g}J" for lv in fb.storage_functions.levels[:3])
        line = f"  {fb.phase:<10} {fb.progress * 100:5.1f} %  storages: {levels}"
        if tty:
            print(f"\r{line:<110}", end="", flush=True)
        else:
            print(line, flush=True)

    send = client.send_goal_async(ExecuteTask.Goal(task_name=task), feedback_callback=on_feedback)
    graph.spin_until(send.done, 30.0, "the goal to be accepted")
    handle = send.result()
    if not handle.accepted:
        return False, "the planner rejected the goal"
    result = handle.get_result_async()
    try:
        graph.spin_until(result.done, 3600.0, "the task result")
    except KeyboardInterrupt:
        print("\n  Ctrl-C: canceling the task ...", flush=True)
        cancel = handle.cancel_goal_async()
        graph.spin_until(cancel.done, 10.0, "the cancel answer")
        graph.spin_until(result.done, 30.0, "the canceled result")
    if tty:
        print()
    r = result.result().result
    return bool(r.success), f"{r.reason} (task time {r.duration:.1f} s)"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", choices=sorted(TOOLS), default="window")
    parser.add_argument("--render", action="store_true",
                        help="render the simulation offscreen to PNG frames and an animated GIF")
    parser.add_argument("--render-fps", type=float, default=10.0, help="frames per second of sim time")
    args = parser.parse_args()
    if not {"ROS_AUTOMATIC_DISCOVERY_RANGE", "FASTRTPS_DEFAULT_PROFILES_FILE"} & os.environ.keys():
        local_dds(os.environ)  # this host only, without Fast DDS's shared memory
    stamp = time.strftime("%Y%m%d_%H%M%S")
    logs = ROOT / "bags" / f"logs_{stamp}"
    graph = TestGraph("demo", signal_handlers=False)
    procs: list[NodeProcess] = []
    recorder = None
    success, reason = False, "not started"
    frames = logs / "frames"
    render_args = ["-p", f"render.output_dir:={frames}", "-p", f"render.fps:={float(args.render_fps)}"] if args.render else []
    print(f"demo: {args.task} (ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')})", flush=True)
    try:
        recorder = start("recorder", entry_script("wbc_controller", "recorder"),
                         ["--ros-args", "-p", f"output_dir:={ROOT / 'bags'}", "-p", f"run:=demo_{args.task}"],
                         logs, graph, "/recorder")
        procs.append(start("controller", entry_script("wbc_controller", "controller_node"),
                           ["--ros-args", "--params-file", str(ROOT / "config" / "controller.yaml"),
                            "-p", "state_timeout:=0.5"], logs, graph, "/wbc_controller"))
        procs.append(start("planner", entry_script("task_planner", "planner_node"),
                           ["--ros-args", "--params-file", str(ROOT / "config" / "planner.yaml")],
                           logs, graph, "/task_planner"))
        procs.append(start("simulator", entry_script("justin_sim", "sim_node"),
                           ["--ros-args", "--params-file", str(ROOT / "config" / "sim.yaml"),
                            *(["--params-file", str(SIM_START[args.task])] if args.task in SIM_START else []),
                            "-p", "mode:=lockstep",
                            "-p", "lockstep_timeout:=2.0", "-p", "scene:=scene",
                            "-p", f"attach_tools:={TOOLS[args.task]}", *render_args], logs, graph, "/justin_sim"))
        print(f"executing '{args.task}' ...", flush=True)
        success, reason = run_task(args.task, graph)
    except KeyboardInterrupt:
        reason = "interrupted"
    except (TimeoutError, RuntimeError) as err:
        reason = str(err)
    finally:
        bag_line = ""
        if recorder is not None:  # first, so the bag ends with the task, not with the shutdown (whose
            recorder.stop()  # watchdog holds would read as errors); SIGINT: the recorder closes its bag
            bag_line = next((ln for ln in recorder.output().splitlines() if ln.startswith("bag: ")), "")
        for proc in reversed(procs):
            proc.stop(timeout=120.0 if args.render else 5.0)  # the simulator finishes its frames and GIF
        graph.close()
    print(f"\nresult: {'SUCCESS' if success else 'FAILED'}: {reason}")
    if bag_line:
        bag = Path(bag_line[len("bag: "):].strip())
        print(f"\nanalysis of {bag}:\n", flush=True)
        check = FORCE_CHECKS.get(args.task)
        limit_args = ["--force-axis", check[0], "--force-limit", str(check[1])] if check else []
        subprocess.run([sys.executable, str(entry_script("wbc_controller", "analyze_bag")), str(bag), *limit_args,
                        "--json", str(bag / "summary.json")], check=False)
        if frames.is_dir():
            frames = Path(shutil.move(frames, bag / "frames"))
    if args.render:
        gif = frames / "animation.gif"
        print(f"\nrendered frames: {frames}" + (f" (animation: {gif})" if gif.is_file() else " (no animation written; see simulator.log)"))
    print(f"\nlogs of the processes: {logs}")
    return 0 if success else 1


if __name__ == "__main__":
    sys.exit(main())
