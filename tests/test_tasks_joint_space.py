"""Joint impedance, end stops (3.58, 3.59) and manipulability (3.55-3.57): FD Jacobians and gradients."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.model import ConfigError, RobotModel
from wbc_controller.tasks import EndStops, JointImpedance, Manipulability
from wbc_testing import MINI_YAML, fd_gradient, fd_jacobian

ARM_TORSO = ["torso_1", "torso_2", "torso_3", "left_arm_1", "left_arm_2", "left_arm_3"]


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.from_yaml(MINI_YAML)


def _check_task(robot, task, rng, n=8, tol_J=1e-6, tol_g=1e-6):
    worst_J = worst_g = 0.0
    for _ in range(n):
        y = robot.random_configuration(rng)
        ev = task.evaluate(robot.state(y))
        J_fd = fd_jacobian(lambda z: task.evaluate(robot.state(z)).x, y)
        g_fd = fd_gradient(lambda z: task.evaluate(robot.state(z)).potential, y)
        worst_J = max(worst_J, np.max(np.abs(J_fd - ev.J)))
        worst_g = max(worst_g, np.max(np.abs(g_fd + ev.tau)) / max(1.0, np.max(np.abs(ev.tau))))
    assert worst_J < tol_J, worst_J
    assert worst_g < tol_g, worst_g
    return worst_J, worst_g


def test_joint_impedance(robot):
    rng = np.random.default_rng(30)
    task = JointImpedance(robot, "upper_body", stiffness=np.linspace(10, 90, 9), damping_ratio=0.7)
    task.set_target(rng.normal(size=9) * 0.3)
    _check_task(robot, task, rng)
    st = robot.state(robot.neutral(), rng.normal(size=robot.nv))
    ev = task.evaluate(st)
    # damping: double diagonalization of (J M^-1 J^T)^-1 and K -> modal ratio 0.7
    Lam = np.linalg.inv(ev.J @ st.M_inv @ ev.J.T)
    lam = np.linalg.eigvals(np.block([[np.zeros((9, 9)), np.eye(9)], [-np.linalg.solve(Lam, ev.K), -np.linalg.solve(Lam, ev.D)]]))
    assert np.allclose(-lam.real / np.abs(lam), 0.7, atol=7e-3)


def test_end_stops_including_the_coupled_torso_joint(robot):
    rng = np.random.default_rng(31)
    task = EndStops(
        robot,
        ["torso_2", "torso_3", "torso_4", "left_arm_1", "left_arm_2"],
        stiffness=200.0,
        margin=0.6,
        lower=[-1.5708, 0.0, -2.356, -2.9, -2.0],
        upper=[1.5708, 2.356, 0.0, 2.9, 2.0],
    )
    _check_task(robot, task, rng, n=10)
    # the coupled joint q_t4 = -(q_t2 + q_t3) is repelled from its limits through its S row
    y = robot.neutral()
    y[robot.joint_index("torso_2")] = 0.9  # inside [-0.97, 0.97]
    y[robot.joint_index("torso_3")] = 1.4  # inside [0.6, 1.756]; q_t4 = -2.3 < -2.356 + 0.6
    ev = task.evaluate(robot.state(y))
    assert ev.activation[2] == 1.0 and ev.F[2] > 0.0
    assert ev.tau[robot.joint_index("torso_2")] < 0.0 and ev.tau[robot.joint_index("torso_3")] < 0.0
    assert ev.activation[0] == 0.0 and ev.F[0] == 0.0 and ev.activation[1] == 0.0
    with pytest.raises(ConfigError):
        EndStops(robot, ["torso_2"], margin=5.0)


def test_manipulability_gradient(robot):
    rng = np.random.default_rng(32)
    task = Manipulability(robot, "left_tcp", ARM_TORSO, threshold=10.0, gain=50.0)  # always active
    _check_task(robot, task, rng, n=8, tol_J=1e-5, tol_g=1e-5)
    st = robot.state(robot.random_configuration(rng))
    m = task.measure(st)
    Jc = st.frame_jacobian("left_tcp")[:, robot.joint_indices(ARM_TORSO)]
    assert np.isclose(m, np.sqrt(np.linalg.det(Jc @ Jc.T)))  # (3.55), tool frame: same value
    ev = task.evaluate(st)
    assert np.isclose(ev.potential, 50.0 * (m - 10.0) ** 2) and ev.activation[0] == 1.0
    inactive = Manipulability(robot, "left_tcp", ARM_TORSO, threshold=1e-9, gain=50.0).evaluate(st)
    assert inactive.potential == 0.0 and np.all(inactive.tau == 0.0) and inactive.activation[0] == 0.0


def test_end_stops_inactive_inside_the_free_range(robot):
    task = EndStops(robot, None, stiffness=100.0, margin=0.05)
    ev = task.evaluate(robot.state(robot.neutral() * 0.0 + np.clip(0.1, robot.lower, robot.upper), np.ones(robot.nv)))
    assert ev.potential == 0.0 and np.all(ev.F == 0.0) and np.all(ev.tau == 0.0)
    assert np.all(ev.activation == 0.0) and np.allclose(ev.x_dot, ev.J @ np.ones(robot.nv))
