"""Robots, poses and checks shared by the motion tests."""

from __future__ import annotations

import numpy as np
import pytest

from olp.geometry import Pose
from olp.program import CartesianTarget
from olp.robot.library import load_robot

# A comfortable working configuration of each robot (deg): away from singularities and limits.
NOMINAL = {
    "kuka_kr6_r900_sixx": (0, -90, 90, 0, 45, 0),
    "kuka_kr16_2": (0, -90, 90, 0, 45, 0),
    "abb_irb120": (0, 20, 10, 0, 50, 0),
    "abb_irb2600": (0, 20, 10, 0, 50, 0),
    "ur5e": (0, -100, 100, -90, -90, 0),
}
ROBOTS = tuple(NOMINAL)
TOL = 0.01  # the limits may be exceeded by 1 %


def nominal(name: str) -> np.ndarray:
    return np.radians(NOMINAL[name])


@pytest.fixture(scope="session")
def kr6():
    return load_robot("kuka_kr6_r900_sixx")


def offset_target(robot, q, dx=0.0, dy=0.0, dz=0.0, rotvec=(0.0, 0.0, 0.0), tool=None) -> CartesianTarget:
    """The TCP pose at q, moved by (dx, dy, dz) in base and turned by rotvec about the TCP."""
    T = robot.fk_matrix(q) @ (np.eye(4) if tool is None else tool)
    moved = Pose.from_matrix(T) @ Pose.from_rotvec((0, 0, 0), rotvec)
    return CartesianTarget(Pose(np.asarray(moved.position) + [dx, dy, dz], moved.quaternion))


def assert_within_limits(traj, robot, tol: float = TOL) -> None:
    v = np.abs(traj.qd) / robot.velocity_limits
    a = np.abs(traj.qdd) / robot.acceleration_limits
    assert v.max() <= 1 + tol, f"joint velocity at {v.max():.4f} of its limit (axis {np.argmax(v.max(0)) + 1})"
    assert a.max() <= 1 + tol, f"joint acceleration at {a.max():.4f} of its limit (axis {np.argmax(a.max(0)) + 1})"
    assert np.all(traj.q >= robot.lower - 1e-9) and np.all(traj.q <= robot.upper + 1e-9)


def assert_tcp_speed_kept(traj, instructions, tol: float = TOL) -> None:
    """On every Cartesian move (its blend in included) the TCP is no faster than programmed."""
    speed = traj.tcp_speed
    for seg in traj.segments:
        ins = instructions[seg.instruction]
        if seg.kind in ("LIN", "CIRC", "SPLINE"):
            inside = (traj.t > seg.start + 1e-9) & (traj.t < seg.end - 1e-9)
            if inside.any():
                assert speed[inside].max() <= ins.speed * (1 + tol), \
                    f"{seg.kind} #{seg.instruction + 1}: TCP at {speed[inside].max():.4f} m/s > {ins.speed} m/s"
