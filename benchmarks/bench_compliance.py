"""One cycle of the 4-level multi-level compliance controller (Sec. 5.2) on the Justin model.

Hierarchy: right TCP 6-D, left TCP 6-D, torso_center position 3-D, joint compliance 20-D (n = 20).
Rows (median / p90 over random configurations, microseconds):
- model state: ``RobotModel.state`` (M, Christoffel C, g, M^-1, kinematics; shared by all tasks);
- level inputs: frame Jacobians, their time derivatives and the potentials of the four levels;
- controller: ``MultiLevelComplianceController.compute`` -- Z_i, J_bar, Lambda, mu, tau_mu (5.60),
  tau (5.58), storages S_i and rates (5.64), (5.65);  target < 400 us;
- controller without tau_mu, the projector-stack formulation (Ch. 4), the reference decomposition;
- full cycle = state + levels + controller.

Usage: ``python benchmarks/bench_compliance.py [--cycles 2000]``
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from wbc_controller.compliance import MultiLevelComplianceController, ProjectorStackController
from wbc_controller.compliance.multi_level import decompose_reference
from wbc_controller.compliance.robot_levels import justin_four_levels, targets_at
from wbc_controller.model import RobotModel

CONFIG = Path(__file__).resolve().parents[1] / "config" / "robots" / "justin.yaml"
TARGET_US = 400.0


def _time(fn, cases) -> np.ndarray:
    out = np.empty(len(cases))
    for k, c in enumerate(cases):
        t0 = time.perf_counter()
        fn(*c)
        out[k] = time.perf_counter() - t0
    return out * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=2000, help="number of timed cycles per row")
    args = parser.parse_args()
    robot = RobotModel.from_yaml(CONFIG)
    rng = np.random.default_rng(0)
    cases = []
    for _ in range(args.cycles):
        y = robot.random_configuration(rng, margin=0.1)
        cases.append((y, rng.normal(size=robot.nv)))
    st0 = robot.state(*cases[0])
    tg = targets_at(st0, 0.05)
    y_des = robot.neutral()
    ml = MultiLevelComplianceController()
    ml_nomu = MultiLevelComplianceController(coriolis_compensation=False)
    ps = ProjectorStackController()

    def full(y, yd):
        st = robot.state(y, yd)
        lv = justin_four_levels(st, tg, y_des)
        return ml.compute(st.M, st.C, st.g, yd, lv, M_inv=st.M_inv)

    # pre-computed states/levels for the controller-only rows
    pre = []
    for y, yd in cases[: min(300, len(cases))]:
        st = robot.state(y, yd, data=robot.model.createData())
        pre.append((st, yd, justin_four_levels(st, tg, y_des)))
    pre = (pre * (len(cases) // len(pre) + 1))[: len(cases)]
    for _ in range(50):  # warm-up
        full(*cases[0])
    rows = [
        ("model state (RobotModel.state)", _time(lambda y, yd: robot.state(y, yd), cases)),
        ("level inputs (4 levels, J, J_dot)", _time(lambda st, yd, lv: justin_four_levels(st, tg, y_des), pre)),
        ("controller multi_level (tau_mu on)", _time(lambda st, yd, lv: ml.compute(st.M, st.C, st.g, yd, lv, M_inv=st.M_inv), pre)),
        ("controller multi_level (tau_mu off)", _time(lambda st, yd, lv: ml_nomu.compute(st.M, st.C, st.g, yd, lv, M_inv=st.M_inv), pre)),
        ("controller projector_stack (Ch. 4)", _time(lambda st, yd, lv: ps.compute(st.M, st.C, st.g, yd, lv, M_inv=st.M_inv), pre)),
        (
            "decompose_reference (literal 5.45/5.51)",
            _time(lambda st, yd, lv: decompose_reference(st.M, [x.J for x in lv], [x.J_dot for x in lv], C=st.C, M_inv=st.M_inv), pre),
        ),
        ("full cycle (state + levels + multi_level)", _time(full, cases)),
    ]
    print(f"{'row':44s} {'median [us]':>12s} {'p90 [us]':>10s}")
    for name, t in rows:
        print(f"{name:44s} {np.median(t):12.1f} {np.percentile(t, 90):10.1f}")
    med = float(np.median(rows[2][1]))
    verdict = "meets" if med < TARGET_US else "misses"
    print(f"\ncontroller cycle median {med:.1f} us {verdict} the target of {TARGET_US:.0f} us ({args.cycles} cycles, n = {robot.nv})")


if __name__ == "__main__":
    main()
