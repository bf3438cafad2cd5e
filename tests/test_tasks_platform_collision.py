"""Platform collision avoidance (Fig. 6.3): the base's volumes against static boxes of the world model;
and the world model's YAML validation."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.environment import Obstacle, load_environment, obstacles_from_mapping
from wbc_controller.model import ConfigError, RobotModel
from wbc_controller.tasks import PlatformCollisionAvoidance, repulsive_potential
from wbc_testing import JUSTIN_YAML, MINI_YAML, fd_gradient

pytestmark = pytest.mark.timeout(120)
REPO = Path(__file__).resolve().parents[1]
D0, F_MAX = 0.25, 100.0
TABLE = Obstacle("table", (0.8, 0.6, 0.72), (0.35, -1.05, 0.36))
WALL = Obstacle("wall", (0.1, 3.0, 2.0), (1.0, 0.0, 1.0), yaw=0.3)


@pytest.fixture(scope="module")
def justin() -> RobotModel:
    return RobotModel.from_yaml(JUSTIN_YAML)


def _near_table(robot: RobotModel, rng: np.random.Generator) -> np.ndarray:
    """A configuration with the base 0.02-0.2 m from the table's near edge (y = -0.75), random yaw and arms."""
    y = robot.random_configuration(rng)
    y[:3] = (rng.uniform(0.0, 0.7), -0.75 + 0.452 + rng.uniform(0.02, 0.2), rng.uniform(-np.pi, np.pi))
    return y


def _pair_distances(task: PlatformCollisionAvoidance, robot: RobotModel, y: np.ndarray, pairs) -> np.ndarray:
    res = task.distances(robot.state(y))
    return np.array([res[task.pairs.index(p)].min_distance for p in pairs])


def test_jacobian_and_gradient_match_finite_differences(justin):
    rng = np.random.default_rng(60)
    task = PlatformCollisionAvoidance(justin, (TABLE, WALL), d0=D0, f_max=F_MAX)
    rows = worst_J = worst_g = 0.0
    for _ in range(6):
        y = _near_table(justin, rng)
        ev = task.evaluate(justin.state(y))
        pairs = list(task.last_pairs)
        assert ev.dim == len(pairs) > 0
        rows += ev.dim
        h = 1e-6
        J_fd = np.zeros((ev.dim, justin.nv))
        for k in range(justin.nv):
            e = np.zeros(justin.nv)
            e[k] = h
            J_fd[:, k] = (_pair_distances(task, justin, y + e, pairs) - _pair_distances(task, justin, y - e, pairs)) / (2 * h)
        worst_J = max(worst_J, np.max(np.abs(J_fd - ev.J)))
        g_fd = fd_gradient(lambda z: task.evaluate(justin.state(z)).potential, y)
        worst_g = max(worst_g, np.max(np.abs(g_fd + ev.tau)) / max(1.0, np.max(np.abs(ev.tau))))
        # the obstacle is at rest and the volumes ride on the base: only the base coordinates act
        assert np.all(ev.J[:, 3:] == 0.0)
    assert rows >= 6
    assert worst_J < 1e-5, worst_J
    assert worst_g < 1e-5, worst_g


def test_field_values_damping_and_repulsion_on_justin(justin):
    rng = np.random.default_rng(61)
    task = PlatformCollisionAvoidance(justin, (TABLE,), d0=D0, f_max=F_MAX, damping_ratio=0.8)
    y = justin.neutral()
    y[:3] = (0.35, -0.75 + 0.452 + 0.05, 0.0)  # front-right and rear-right wheels 5 cm from the table
    yd = rng.normal(size=justin.nv) * 0.1
    st = justin.state(y, yd)
    ev = task.evaluate(st)
    assert np.sum(np.abs(ev.x - 0.05) < 0.005) == 2 and ev.dim == 3  # two wheels, and the body at 0.22 m
    assert np.allclose(ev.F, repulsive_potential(ev.x, D0, F_MAX)[1] - np.diag(ev.D) * ev.x_dot)
    assert np.allclose(ev.tau, ev.J.T @ ev.F) and np.allclose(ev.activation, 1.0)
    for r in range(ev.dim):  # c = 2 xi sqrt(k m), m = 1 / (J M^-1 J^T) (3.20), (3.23)
        m = 1.0 / (ev.J[r] @ st.M_inv @ ev.J[r])
        assert ev.D[r, r] == pytest.approx(2 * 0.8 * np.sqrt(ev.K[r, r] * m), rel=1e-9)
    # at rest the torque pushes the base away from the table (+y), and a small step along it
    # (and along the motion it causes, M^-1 tau) increases every reported distance
    tau = task.evaluate(justin.state(y)).tau
    assert tau[1] > 0.8 * np.linalg.norm(tau[:3])
    pairs = list(task.last_pairs)
    d0 = _pair_distances(task, justin, y, pairs)
    for step in (tau, st.M_inv @ tau):
        assert np.all(_pair_distances(task, justin, y + 1e-3 * step / np.linalg.norm(step), pairs) > d0)
    # F(0) = F_max at contact; nothing outside d0
    y_far = y.copy()
    y_far[1] = 0.5
    assert task.evaluate(justin.state(y_far)).dim == 0
    assert repulsive_potential(0.0, D0, F_MAX)[1] == pytest.approx(F_MAX)


def test_no_obstacles_no_rows_and_a_robot_without_platform_volumes_is_rejected(justin):
    assert PlatformCollisionAvoidance(justin, ()).evaluate(justin.state(justin.neutral())).dim == 0
    with pytest.raises(ConfigError, match=r"names no collision\.platform_volumes"):
        PlatformCollisionAvoidance(RobotModel.from_yaml(MINI_YAML), (TABLE,))
    with pytest.raises(ConfigError, match="d0"):
        PlatformCollisionAvoidance(justin, (TABLE,), d0=-0.1)


def test_the_repository_environment_loads():
    obstacles = load_environment(REPO / "config" / "environment.yaml")
    assert {o.name for o in obstacles} >= {"table"}
    table = next(o for o in obstacles if o.name == "table")
    assert table.extents == pytest.approx((0.8, 0.6, 0.72)) and table.position[:2] == pytest.approx((0.35, -1.05))


@pytest.mark.parametrize(("doc", "message"), [
    ({"world": {}}, "single key 'environment'"),
    ({"environment": {"obstacle": []}}, "key 'obstacles'"),
    ({"environment": {"obstacles": {"name": "t"}}}, "expected a list"),
    ({"environment": {"obstacles": [{"name": "t", "extents": [1, 1, 1], "position": [0, 0, 0], "colour": 1}]}},
     r"obstacles\[0\]\.colour: unknown key"),
    ({"environment": {"obstacles": [{"name": "t", "extents": [1, 1, 1]}]}}, r"obstacles\[0\]\.position: missing"),
    ({"environment": {"obstacles": [{"name": "t", "extents": [1, 0, 1], "position": [0, 0, 0]}]}},
     r"obstacles\[0\]\.extents: side lengths must be > 0"),
    ({"environment": {"obstacles": [{"name": "t", "extents": [1, 1], "position": [0, 0, 0]}]}},
     r"obstacles\[0\]\.extents: expected 3 finite numbers"),
    ({"environment": {"obstacles": [{"name": "t", "extents": [1, 1, 1], "position": [0, float("nan"), 0]}]}},
     r"obstacles\[0\]\.position: expected 3 finite numbers"),
    ({"environment": {"obstacles": [{"name": "t", "extents": [1, 1, 1], "position": [0, 0, 0]}] * 2}},
     r"obstacles\[1\]\.name: duplicate obstacle name 't'"),
])
def test_bad_environment_files_are_rejected_with_the_key_path(tmp_path, doc, message):
    path = tmp_path / "env.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match=message) as err:
        load_environment(path)
    assert str(path) in str(err.value)
    assert obstacles_from_mapping({"environment": {"obstacles": []}}) == ()
