#!/usr/bin/env python3
"""Run every benchmark and print one table of the numbers that matter, with their targets.

    source scripts/env.sh && python benchmarks/run_all.py        # a few minutes on 2 cores

Each benchmark script runs as its own process (its full table goes to benchmarks/output/);
this script collects the headline numbers from their output.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE / "output"

RUNS = [
    ("bench_sim.py", []),
    ("bench_sim_node.py", ["--seconds", "4"]),
    ("bench_tasks.py", ["--cycles", "1000"]),
    ("bench_hierarchy.py", []),
    ("bench_compliance.py", ["--cycles", "500"]),
    ("bench_controller.py", ["--cycles", "500", "--seconds", "5"]),
    ("bench_recorder.py", ["--seconds", "6"]),
]

# (script, regex over its output, label, unit, target) -- the first group is the value
ROWS = [
    ("bench_sim.py", r"physics alone \(mj_step\)\s+\S+\s+(\S+)x",
     "simulator: physics alone, full scene, 1 kHz", "x RT", ">= 5x"),
    ("bench_sim.py", r"Simulator.step \(commands.*?\)\s+\S+\s+(\S+)x", "simulator: Simulator.step", "x RT", ""),
    ("bench_sim_node.py", r"realtime, unpaced, state every step\s+(\S+)x",
     "sim node: publishing state at 1 kHz", "x RT", ">= 1x"),
    ("bench_sim_node.py", r"lockstep with a responder process\s+(\S+)x", "sim node: lockstep with a responder", "x RT", ""),
    ("bench_tasks.py", r"neutral pose.*?whole_set\s+\S+\s+(\S+)",
     "Ch. 3 task set, Justin, 292 pairs, neutral (median)", "us", "< 300"),
    ("bench_tasks.py", r"neutral pose.*?self_collision\s+\d+\s+\S+\s+(\S+)",
     "self-collision, 0 pairs inside d0 (median)", "us", ""),
    ("bench_tasks.py", r"hands close together.*?self_collision\s+\d+\s+\S+\s+(\S+)",
     "self-collision, ~12 pairs inside d0 (median)", "us", ""),
    ("bench_tasks.py", r"hands close together.*?whole_set\s+\S+\s+(\S+)", "Ch. 3 task set, hands close (median)", "us", ""),
    ("bench_hierarchy.py", r"^\s+1\s+\d+\s+(\S+)", "hierarchy, 1 level, augmented dynamic", "us", ""),
    ("bench_hierarchy.py", r"^\s+3\s+\d+\s+(\S+)", "hierarchy, 3 levels, augmented dynamic", "us", ""),
    ("bench_hierarchy.py", r"6-level augmented_dynamic: (\S+) us", "hierarchy, 6 levels, augmented dynamic", "us", "< 300"),
    ("bench_hierarchy.py", r"^\s+10\s+\d+\s+(\S+)", "hierarchy, 10 levels, augmented dynamic", "us", ""),
    ("bench_compliance.py", r"controller multi_level \(tau_mu on\)\s+(\S+)",
     "multi-level controller, 4 levels (median)", "us", "< 400"),
    ("bench_controller.py", r"Fig. 6.3 hierarchy, projector_stack: whole cycle\s+(\S+)",
     "whole-body controller, Fig. 6.3 (median)", "us", "< 500"),
    ("bench_controller.py", r"Fig. 6.3 hierarchy, projector_stack: whole cycle\s+\S+\s+(\S+)",
     "whole-body controller, Fig. 6.3 (p99)", "us", "< 1000"),
    ("bench_controller.py", r"steps/s\s+(\S+)", "closed loop sim + controller, lockstep", "steps/s", "1000"),
    ("bench_controller.py", r"latency \[ms\] \(median, p99\)\s+(\S+)", "state-to-command latency (median)", "ms", ""),
    ("bench_controller.py", r"latency \[ms\] \(median, p99\)\s+\S+\s+(\S+)", "state-to-command latency (p99)", "ms", ""),
    ("bench_controller.py", r"cycle in the node, lockstep.*?\s+(\S+)\s+\S+$", "Fig. 6.3 cycle in the node, lockstep (median)", "us", ""),
    ("bench_controller.py", r"cycle in the node, lockstep.*?\s+\S+\s+(\S+)$", "Fig. 6.3 cycle in the node, lockstep (p99)", "us", ""),
    ("bench_controller.py", r"latency of the lean cycles \[ms\] \(median, p99\)\s+(\S+)",
     "real-time sim 0.25x: latency, lean cycles (median)", "ms", ""),
    ("bench_controller.py", r"latency of the reporting cycles \[ms\] \(median, p99\)\s+(\S+)",
     "real-time sim 0.25x: latency, reporting cycles (median)", "ms", ""),
    ("bench_recorder.py", r"recorder CPU \[% of one core\]\s+(\S+)",
     "recorder CPU, stack topic set at 1 kHz", "% core", "< 10"),
    ("bench_recorder.py", r"messages dropped.*?\s+(\d+)$", "recorder drops", "messages", "0"),
    # the CPU share holds for the rate reached: a slowed sim node publishes fewer (7300/s at a full 1 kHz)
    ("bench_recorder.py", r"messages/s recorded in the window\s+(\S+)", "recorder: messages recorded", "per s", "7300"),
    ("bench_recorder.py", r"recorder CPU per message \[us\]\s+(\S+)", "recorder CPU per message", "us", "< 13.7"),
    # the same load on a process that records nothing: what Fast DDS alone costs (the floor under the < 10 %)
    ("bench_recorder.py", r"never taken: CPU \[% of one core\]\s+(\S+)", "same topics, never taken (Fast DDS alone)", "% core", ""),
    ("bench_recorder.py", r"taken and dropped: CPU \[% of one core\]\s+(\S+)", "same topics, taken and dropped", "% core", ""),
]


def main() -> int:
    OUT.mkdir(exist_ok=True)
    outputs: dict[str, str] = {}
    start = time.monotonic()
    for script, args in RUNS:
        print(f"running {script} ...", file=sys.stderr, flush=True)
        res = subprocess.run([sys.executable, str(HERE / script), *args], capture_output=True, text=True,
                             timeout=900)
        outputs[script] = res.stdout
        (OUT / f"{Path(script).stem}.txt").write_text(res.stdout + res.stderr)
    print(f"\nbenchmarks, {time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores, "
          f"{(time.monotonic() - start) / 60:.1f} min (full tables: benchmarks/output/)")
    print(f"{'what':<56} {'value':>10} {'unit':<9} {'target':>8}")
    for script, pattern, label, unit, target in ROWS:
        m = re.search(pattern, outputs.get(script, ""), flags=re.S | re.M)
        value = m.group(1) if m else "n/a"
        print(f"{label:<56} {value:>10} {unit:<9} {target:>8}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
