"""Forward kinematics at hand-checked poses, and the Jacobian against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from olp.robot.library import load_robot
from tests.robot.conftest import ALL_ROBOTS

D = np.radians

# (robot, axis values in deg, expected tool0 position in m, expected tool0 z axis in the base)
# worked out by hand from the joint origins in shared/reference/controllers.md.
CASES = [
    ("kuka_kr6_r900_sixx", [0, 0, 0, 0, 0, 0], [0.980, 0, 0.435], [1, 0, 0]),
    ("kuka_kr6_r900_sixx", [0, -90, 90, 0, 0, 0], [0.525, 0, 0.890], [1, 0, 0]),
    # A1 turns about -z: +90 deg swings the arm to -y.
    ("kuka_kr6_r900_sixx", [90, -90, 90, 0, 0, 0], [0, -0.525, 0.890], [0, -1, 0]),
    # A5 +90 about +y tilts the flange down.
    ("kuka_kr6_r900_sixx", [0, -90, 90, 0, 90, 0], [0.025 + 0.455 - 0.455 + 0.420, 0, 0.890 - 0.080],
     [0, 0, -1]),
    ("kuka_kr16_2", [0, 0, 0, 0, 0, 0], [0.26 + 0.68 + 0.67 + 0.158, 0, 0.675 - 0.035], [1, 0, 0]),
    ("kuka_kr16_2", [0, -90, 90, 0, 0, 0], [0.26 + 0.67 + 0.158, 0, 0.675 + 0.68 - 0.035], [1, 0, 0]),
    ("abb_irb120", [0, 0, 0, 0, 0, 0], [0.374, 0, 0.630], [1, 0, 0]),
    ("abb_irb120", [90, 0, 0, 0, 0, 0], [0, 0.374, 0.630], [0, 1, 0]),
    # J2 +90 about +y lays the upper arm forward; the forearm then points down.
    ("abb_irb120", [0, 90, 0, 0, 0, 0], [0.29 - 0.29 + 0.27 + 0.07, 0, 0.29 - 0.374], [0, 0, -1]),
    ("abb_irb2600", [0, 0, 0, 0, 0, 0], [0.150 + 0.795 + 0.085, 0, 0.445 + 0.700 + 0.115], [1, 0, 0]),
    ("abb_irb2600", [0, 0, 0, 0, 90, 0], [0.150 + 0.795, 0, 0.445 + 0.700 + 0.115 - 0.085], [0, 0, -1]),
    ("ur5e", [0, 0, 0, 0, 0, 0], [-0.8172, -0.2329, 0.0628], None),
    ("ur5e", [90, 0, 0, 0, 0, 0], [0.2329, -0.8172, 0.0628], None),
]


@pytest.mark.parametrize("name, axes, position, z_axis", CASES)
def test_fk_hand_checked(name, axes, position, z_axis):
    robot = load_robot(name)
    pose = robot.fk(robot.from_controller_deg(axes))
    np.testing.assert_allclose(pose.p, position, atol=1e-12)
    if z_axis is not None:
        np.testing.assert_allclose(pose.rotation[:, 2], z_axis, atol=1e-12)


def test_kuka_home_displays_like_the_pendant():
    robot = load_robot("kuka_kr6_r900_sixx")
    x, y, z, a, b, c = robot.fk(robot.home).to_kuka_abc()
    assert (round(x, 6), round(y, 6), round(z, 6)) == (525.0, 0.0, 890.0)
    assert (round(a, 6), round(b, 6), round(c, 6)) == (0.0, 90.0, 0.0)


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_batch_fk_matches_single(name):
    robot = load_robot(name)
    q = np.random.default_rng(3).uniform(robot.lower, robot.upper, (50, robot.dof))
    batch = robot.fk_batch(q)
    for qi, mi in zip(q, batch):
        np.testing.assert_allclose(mi, robot.fk_matrix(qi), atol=1e-13)


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_jacobian_matches_finite_differences(name):
    robot = load_robot(name)
    rng = np.random.default_rng(4)
    for _ in range(5):
        q = rng.uniform(robot.lower, robot.upper)
        jac = robot.jacobian(q)
        h = 1e-7
        for i in range(robot.dof):
            dq = np.zeros(robot.dof)
            dq[i] = h
            plus, minus = robot.fk_matrix(q + dq), robot.fk_matrix(q - dq)
            np.testing.assert_allclose((plus[:3, 3] - minus[:3, 3]) / (2 * h), jac[:3, i], atol=1e-6)
            drot = (plus[:3, :3] - minus[:3, :3]) / (2 * h) @ robot.fk_matrix(q)[:3, :3].T
            omega = np.array([drot[2, 1], drot[0, 2], drot[1, 0]])
            np.testing.assert_allclose(omega, jac[3:, i], atol=1e-6)
