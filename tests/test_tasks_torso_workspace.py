"""Torso workspace (Sec. 3.3, App. A): boundaries vs Tables A.1/A.2, (3.45)-(3.52), FD gradient."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.model import RobotModel
from wbc_controller.tasks import TorsoWorkspace, kinematic_arcs, torque3_arcs
from wbc_testing import MINI_YAML, fd_gradient, fd_jacobian

DEG = math.pi / 180
L2, L3 = 0.3, 0.3  # mini_robot.yaml


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.from_yaml(MINI_YAML)


@pytest.mark.parametrize("l2,l3", [(0.3, 0.3), (0.35, 0.25)])
def test_kinematic_arcs_match_table_a1(l2, l3):
    arcs = {a.name: a for a in kinematic_arcs(l2, l3)}
    s2 = math.sqrt(2.0)
    table = {  # Table A.1: (center, radius)
        "kin_1_q2_min": ((-l2, 0.0), l3),
        "kin_2_q3_max": ((0.0, 0.0), math.sqrt(l2**2 + l3**2 - s2 * l2 * l3)),
        "kin_3_phi_max": ((l3 / s2, -l3 / s2), l2),
        "kin_4_q2_max": ((l2, 0.0), l3),
        "kin_5_q3_min": ((0.0, 0.0), l2 + l3),
        "kin_6_phi_min": ((0.0, l3), l2),
    }
    for name, (c, r) in table.items():
        assert np.allclose(arcs[name].center, c, atol=1e-12) and math.isclose(arcs[name].radius, r)


def _ws(robot, **kw):
    return TorsoWorkspace(robot, d0=0.1, f_max=50.0, damping_ratio=0.3, **kw)


def test_joint_limits_lie_on_the_arcs(robot):
    """Configurations on each Table 3.2 limit have signed distance 0 to their arc (3.42)."""
    ws = _ws(robot, tau2_limits=None, tau3_limits=None)
    cases = {
        "kin_1_q2_min": [(-90 * DEG, q3) for q3 in np.linspace(90, 135, 5) * DEG],
        "kin_2_q3_max": [(q2, 135 * DEG) for q2 in np.linspace(-90, 0, 5) * DEG],
        "kin_3_phi_max": [(q2, 135 * DEG - q2) for q2 in np.linspace(0, 90, 5) * DEG],
        "kin_4_q2_max": [(90 * DEG, q3) for q3 in np.linspace(0, 45, 5) * DEG],
        "kin_5_q3_min": [(q2, 0.0) for q2 in np.linspace(0, 90, 5) * DEG],
        "kin_6_phi_min": [(q2, -q2) for q2 in np.linspace(-90, 0, 5) * DEG],
    }
    for name, qs in cases.items():
        for q2, q3 in qs:
            d = {n: dist for n, dist, _ in ws.boundary_distances(q2, q3)}
            assert abs(d[name]) < 1e-12, (name, q2, q3, d[name])
            assert min(d.values()) > -1e-12  # admissible: no boundary violated
    # inside: all positive; outside (q_t3 = 140 deg): arc 2 negative
    d = {n: v for n, v, _ in ws.boundary_distances(0.2, 1.0)}
    assert min(d.values()) > 0.0
    d = {n: v for n, v, _ in ws.boundary_distances(-0.5, 140 * DEG)}
    assert d["kin_2_q3_max"] < 0.0


@pytest.mark.parametrize("f_load,alpha", [(550.0, 90 * DEG), (800.0, 60 * DEG), (1200.0, 120 * DEG)])
def test_torque_boundaries_match_table_a2_and_3_45(robot, f_load, alpha):
    tau_min, tau_max = -140.0, 140.0
    ws = _ws(robot, load_force=f_load, load_angle=alpha, tau2_limits=(tau_min, tau_max), tau3_limits=(tau_min, tau_max))
    arcs = {a.name: a for a in torque3_arcs(L2, L3, f_load, alpha, tau_min, tau_max)}
    kinds = {"tau3_min_+": "inside", "tau3_min_-": "outside", "tau3_max_+": "outside", "tau3_max_-": "inside"}
    for name, arc in arcs.items():
        tau = tau_min if "min" in name else tau_max
        sgn = 1.0 if name.endswith("+") else -1.0
        phi_b = alpha + sgn * math.acos(-tau / (f_load * L3))
        assert np.allclose(arc.center, (L3 * math.sin(phi_b), L3 * math.cos(phi_b)))  # (3.51), (3.52)
        assert arc.radius == L2 and arc.kind == kinds[name]
        # every configuration with q_t2 + q_t3 = phi_b has tau_3 at the limit (3.45) and lies on the circle
        for q2 in np.linspace(arc.angle_range[0], arc.angle_range[1], 4):
            q3 = phi_b - q2
            p, _ = ws.center_point(q2, q3)
            assert math.isclose(np.linalg.norm(p - np.array(arc.center)), L2, abs_tol=1e-12)
            assert math.isclose(ws.joint_torques(q2, q3)[1], tau, abs_tol=1e-9)
            d = {n: v for n, v, _ in ws.boundary_distances(q2, q3)}
            assert abs(d[name]) < 1e-12
    # tau_2 lines (3.48): configurations with tau_2 at a limit have zero distance to that line
    rng = np.random.default_rng(50)
    for _ in range(200):
        q2 = rng.uniform(-90, 90) * DEG  # kinematically admissible sample (Table 3.2)
        q3 = rng.uniform(max(0.0, -q2), min(135 * DEG, 135 * DEG - q2))
        tau2, tau3 = ws.joint_torques(q2, q3)
        d = {n: v for n, v, _ in ws.boundary_distances(q2, q3)}
        assert math.isclose(d["tau2_max"], (tau_max - tau2) / f_load, abs_tol=1e-12)
        assert math.isclose(d["tau2_min"], (tau2 - tau_min) / f_load, abs_tol=1e-12)
        ok3 = tau_min <= tau3 <= tau_max
        tau3_d = [v for n, v in d.items() if n.startswith("tau3")]
        if tau3_d:  # sign of the tau_3 boundaries = torque feasibility (Table A.2 inside/outside)
            assert (min(tau3_d) >= 0.0) == ok3


def test_task_gradient_and_jacobian(robot):
    rng = np.random.default_rng(51)
    ws = TorsoWorkspace(
        robot, d0=0.15, f_max=50.0, load_force=600.0, load_angle=80 * DEG, tau2_limits=(-140.0, 140.0), tau3_limits=(-140.0, 140.0)
    )
    i2, i3 = robot.joint_index("torso_2"), robot.joint_index("torso_3")
    worst_g = worst_J = 0.0
    rows = 0
    for _ in range(30):
        y = robot.random_configuration(rng)
        y[i2], y[i3] = rng.uniform(-80, 80) * DEG, rng.uniform(5, 120) * DEG
        if y[i2] + y[i3] > 130 * DEG:
            continue
        ev = ws.evaluate(robot.state(y))
        names = ws.active_boundaries
        rows += len(names)

        def dist(z, names=names):
            d = {n: v for n, v, _ in ws.boundary_distances(z[i2], z[i3])}
            return np.array([d[n] for n in names])

        if names:
            worst_J = max(worst_J, np.max(np.abs(fd_jacobian(dist, y) - ev.J)))
        g = fd_gradient(lambda z: ws.evaluate(robot.state(z)).potential, y)
        worst_g = max(worst_g, np.max(np.abs(g + ev.tau)))
    assert rows > 10
    assert worst_J < 1e-6 and worst_g < 1e-5
