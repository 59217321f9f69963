"""The motion bound never underestimates how far a point of a link or the tool travels."""

from __future__ import annotations

import numpy as np
import pytest

from olp.robot.kinematics import axis_rotation
from olp.robot.library import load_robot
from olp.sim.bounds import ArmBounds
from olp.sim.world import link_segments


def _link_frames(robot, q) -> dict[str, np.ndarray]:
    values = {j.name: v for j, v in zip(robot.chain.joints, q)}
    frames = {robot.urdf.root: np.eye(4)}
    pending = list(robot.urdf.joints.values())
    while pending:
        later = []
        for joint in pending:
            if joint.parent not in frames:
                later.append(joint)
                continue
            motion = np.eye(4)
            if joint.name in values:
                motion[:3, :3] = axis_rotation(joint.axis / np.linalg.norm(joint.axis), values[joint.name])
            frames[joint.child] = frames[joint.parent] @ joint.origin @ motion
        pending = later
    return frames


@pytest.mark.parametrize("name", ["kuka_kr6_r900_sixx", "abb_irb2600", "ur5e"])
def test_bound_holds_for_every_link_point(name):
    robot = load_robot(name)
    bounds = ArmBounds(robot)
    points, segments = bounds.link_points(), link_segments(robot)
    zero = _link_frames(robot, np.zeros(robot.dof))
    rng = np.random.default_rng(7)
    for _ in range(40):
        qa = rng.uniform(robot.lower, robot.upper)
        qb = qa + rng.normal(0.0, 0.3, robot.dof)
        steps = [_link_frames(robot, qa + s * (qb - qa)) for s in np.linspace(0.0, 1.0, 25)]
        for link, cloud in points.items():
            if len(cloud) == 0 or segments[link] == 0:
                continue
            local = (cloud - zero[link][:3, 3]) @ zero[link][:3, :3]
            track = np.array([local @ f[link][:3, :3].T + f[link][:3, 3] for f in steps])
            travelled = np.linalg.norm(np.diff(track, axis=0), axis=2).sum(axis=0).max()
            bound = np.abs(qb - qa) @ bounds.coefficients(cloud, segments[link])
            assert travelled <= bound * (1 + 1e-9)


def test_relative_motion_leaves_out_the_joints_both_share():
    robot = load_robot("kuka_kr6_r900_sixx")
    bounds = ArmBounds(robot)
    points = bounds.link_points()["link_6"]
    r = bounds.coefficients(points, 6)
    assert np.all(r > 0) and r[0] > r[4] > r[5]  # joints further in swing the wrist further
