"""Hierarchy evaluation time vs number of levels (1-10) on the Justin model.

Run: ``python benchmarks/bench_hierarchy.py`` (after ``source scripts/env.sh``).
Levels: 3-row position/orientation blocks of the TCP, torso and head frames, then single
joint rows, kept full rank (tests/ch4_helpers.full_rank_stack); level r is a 35-DoF
joint-space posture task. Times are medians over repeated evaluations of
``TaskHierarchy.evaluate`` (levels built beforehand, projectors not formed). The machine is
shared, so each cell is measured in several rounds interleaved over the table and the
smallest round median is reported ("best of medians"); the overall median is printed for
the 6-level case.
Target (issue 5): 6-level augmented dynamically consistent < 0.3 ms.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import ch4_helpers as h
from wbc_controller.hierarchy import HierarchyLevel, TaskHierarchy

TYPES = (
    "augmented_dynamic",
    "augmented_static",
    "augmented_stiffness",
    "augmented_acceleration",
    "successive_dynamic",
)


def median_time(fn, repeats: int = 300) -> float:
    for _ in range(20):
        fn()
    ts = np.empty(repeats)
    for k in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts[k] = time.perf_counter() - t0
    return float(np.median(ts))


def main(repeats: int = 100, rounds: int = 5) -> dict:
    model, frames, source = h.load_robot(allow_sample=True)
    rng = np.random.default_rng(0)
    _, M, Js = h.random_state(model, frames, rng)
    n = model.nv
    stack = h.full_rank_stack(Js, n, 9)
    K = np.diag(rng.uniform(50.0, 500.0, n))
    print(f"model: {source}, n = {n}; level sizes: {[J.shape[0] for J in stack]} + posture ({n})")
    header = f"{'levels':>6s} {'rows':>5s} " + " ".join(f"{t:>24s}" for t in TYPES)
    print(f"best of {rounds} round medians ({repeats} evaluations each) per evaluation [us]")
    print(header)
    cases = {}
    for r in range(1, 11):
        Jlv = [*stack[: r - 1], np.eye(n)]
        cases[r] = (
            sum(J.shape[0] for J in Jlv),
            [HierarchyLevel(J, rng.normal(size=n)) for J in Jlv],
        )
    samples: dict = {(r, t): [] for r in cases for t in TYPES}
    for _ in range(rounds):
        for r, (_, levels) in cases.items():
            for t in TYPES:
                hier = TaskHierarchy(t)
                samples[r, t].append(median_time(lambda h=hier, lv=levels: h.evaluate(lv, M=M, K=K), repeats) * 1e6)
    table = {r: {t: min(samples[r, t]) for t in TYPES} for r in cases}
    for r, (rows, _) in cases.items():
        print(f"{r:6d} {rows:5d} " + " ".join(f"{table[r][t]:24.1f}" for t in TYPES))
    print(f"6-level augmented_dynamic, median over all rounds: {np.median(samples[6, 'augmented_dynamic']):.1f} us")
    t6 = table[6]["augmented_dynamic"]
    print(f"6-level augmented_dynamic: {t6:.1f} us median ({'meets' if t6 < 300 else 'MISSES'} the 300 us target)")
    return table


if __name__ == "__main__":
    main()
