"""Short versions of the Chapter 3 experiments (Sec. 3.1.5, 3.2.6, 3.3.5) with the thesis' findings asserted.

The full runs are ``examples/ch3_*.py``; these use the same code on shorter windows (deterministic:
the simulator and the controller have no randomness).
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
import ch3_platform_singularity as psa
import ch3_self_collision_damping as sca
import ch3_torso_workspace as tws
from ch3_common import count_minima

pytestmark = pytest.mark.slow


def test_count_minima_ignores_ripples_below_the_hysteresis():
    t = np.linspace(0.0, 3.0, 3001)
    x = np.cos(2 * np.pi * t) + 1e-4 * np.sin(200 * t)
    assert count_minima(x, 0.01) == 3  # minima at t = 0.5, 1.5, 2.5
    assert count_minima(np.exp(-t), 0.01) == 0


# ------------------------------------------------------------------ self-collision damping (Fig. 3.5)


@pytest.fixture(scope="module")
def throws():
    return {xi: sca.run(xi, T=2.2) for xi in sca.XIS}


@pytest.mark.timeout(120)
def test_same_kinetic_energy_is_injected_in_every_run(throws):
    e0 = [r.e_throw for r in throws.values()]
    assert np.allclose(e0, sca.E_THROW, rtol=1e-9)
    entry = [r.metrics(sca.MAIN)["ke_entry"] for r in throws.values()]
    assert max(entry) / min(entry) - 1.0 < 0.06  # measured 4.4 % (thesis: < 12 %)


@pytest.mark.timeout(120)
def test_penetration_depth_and_return_velocity_decrease_with_damping(throws):
    m = [throws[xi].metrics(sca.MAIN) for xi in sca.XIS]
    pen = [w["penetration"] for w in m]
    ret = [w["return_velocity"] for w in m]
    assert all(a > b for a, b in itertools.pairwise(pen)), pen  # measured 0.073 > 0.041 > 0.036 > 0.033 m
    assert pen[0] > 1.5 * pen[1]
    assert all(a > b for a, b in itertools.pairwise(ret)), ret  # 0.35 > 0.035 > 0.027 > 0.023 m/s
    assert ret[0] > 5 * ret[1]
    # the fields keep every pair apart
    assert min(float(r.d_all.min()) for r in throws.values()) > 0.05


@pytest.mark.timeout(120)
def test_only_the_undamped_run_oscillates(throws):
    minima = {xi: throws[xi].metrics(sca.MAIN)["minima"] for xi in sca.XIS}
    assert minima[0.0] >= 2, minima
    assert all(minima[xi] <= 1 for xi in (0.7, 1.0, 1.3)), minima


# ------------------------------------------------------------------ platform singularity avoidance (Fig. 3.11-3.13)


@pytest.fixture(scope="module")
def crossing():
    """The first critical crossing (wheel 3 at t ~ 9 s), from t = 7 s, with repulsion off / on / with legs."""
    return {m: psa.run(m, T=3.5, t0=7.0) for m in psa.MODES}


@pytest.mark.timeout(120)
def test_icr_repulsion_keeps_the_steering_rates_low(crossing):
    off, on = crossing["off"].metrics(), crossing["on"].metrics()
    assert off["min_d_sap"] < 0.015  # the nominal ICR passes 1 cm beside the steering axis
    assert on["min_d_sap"] > 0.05  # measured 0.073 m
    assert off["peak_rate_desired"] > 4.0 * on["peak_rate_desired"], (off, on)  # measured 36.9 vs 3.6 rad/s
    # with repulsion the servos never saturate and the wheels stay aligned; without, they saturate and lag
    assert on["peak_rate_desired"] < psa.STEERING_LIMIT and on["peak_rate"] < 0.9 * psa.STEERING_LIMIT, on
    assert on["max_misalignment_deg"] < 15.0  # measured 8.9 deg
    assert off["peak_rate"] > 0.95 * 0.97 * psa.STEERING_LIMIT and off["max_misalignment_deg"] > 45.0, off


@pytest.mark.timeout(120)
def test_deviation_is_bounded_and_shrinks_with_leg_motion(crossing):
    off, on, legs = (crossing[m].metrics() for m in psa.MODES)
    assert off["max_dev_trans"] < 0.005 and off["max_dev_rot_deg"] < 0.5  # plain tracking
    assert 0.0 < on["max_dev_trans"] < 0.10 and on["max_dev_rot_deg"] < 30.0  # measured 3.7 cm, 24.9 deg
    assert legs["max_dev_trans"] < 0.8 * on["max_dev_trans"]  # measured -32 %
    assert legs["max_dev_rot_deg"] < on["max_dev_rot_deg"]  # measured -8 %
    assert legs["max_leg_deflection"] > 0.01  # the wheel moves away from the ICR (A -> B)


def test_bezier_reference_is_consistent():
    traj = psa.BezierTrajectory()
    t = np.arange(0.0, traj.duration, 0.01)
    R = np.array([traj(x)[0] for x in t])
    V = np.array([traj(x)[1] for x in t])
    assert np.abs(np.gradient(R, 0.01, axis=0) - V)[5:-5].max() < 1e-3  # velocity = d/dt position
    assert 2.0 < np.abs(V[:, 2]).max() < 2.3  # "rotational speed of 2.1 rad/s"


# ------------------------------------------------------------------ torso workspace (Fig. 3.17)


@pytest.mark.timeout(120)
def test_torso_center_point_never_leaves_the_admissible_workspace():
    # the push forward beyond the torque-2 line and up beyond the reach (legs 0 -> 2 of the path)
    r = tws.run(T=8.0)
    m = r.metrics()
    assert m["min_boundary_distance"] > 0.0, m
    touched = {n for n, d in zip(r.nearest, r.d_min) if d < tws.D0}
    assert {"tau2_min", "kin_5_q3_min"} <= touched  # forward: tau_2 = -F x >= -140 Nm; up: q_t3 >= 0
    # the human pulls its hand out of the workspace: the hand would be inadmissible
    task = tws.make_task(tws.robot_model())
    assert max(abs(p[0]) for p in tws.HUMAN_PATH) > task.lines[0].offset
    assert m["max_f_human"] == pytest.approx(tws.F_H_MAX)
    assert m["max_f_rep"] > 0.5 * tws.F_H_MAX  # the field carries the push
    assert m["max_abs_tau2"] < tws.TAU_LIM + 10.0
