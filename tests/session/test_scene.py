"""Scene data for the 3D view: every link's world pose, target markers, the active tool."""

from __future__ import annotations

import numpy as np
import pytest

from olp.geometry import Pose
from olp.robot.library import load_robot, robot_names
from olp.session import RobotPoser, target_markers
from olp.session.scene import active_tool


@pytest.mark.parametrize("name", robot_names())
def test_flange_of_the_link_tree_matches_fk(name):
    robot = load_robot(name)
    base = Pose.from_kuka_abc(100, -200, 300, 10, 20, 30)
    poser = RobotPoser(robot, base)
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = rng.uniform(robot.lower, robot.upper)
        assert np.allclose(poser.flange_matrix(q), base.matrix @ robot.fk_matrix(q), atol=1e-12)
    assert len(poser.visual_matrices(robot.home)) == len(poser.visuals) > 0


def test_markers_sit_on_the_taught_points(weld_doc):
    doc = weld_doc
    markers = target_markers(doc.cell, doc.program, doc.placement, doc.robot)
    from olp.program.instructions import MOVES, targets_of

    moves = [ins for ins in doc.program.instructions if isinstance(ins, MOVES)]
    assert len(markers) == sum(len(targets_of(ins)) for ins in moves)  # a CIRC adds its auxiliary point
    start = next(m for m in markers if m.label == "L_start")
    point = doc.program.points["L_start"]
    assert start.instruction == 6 and start.zone is None
    assert np.allclose(start.position, (doc.cell.frame_pose("workpiece") @ point.pose).p)
    approach = next(m for m in markers if m.label == "L_approach")
    assert approach.zone == pytest.approx(0.02)
    assert sum(m.auxiliary for m in markers) == 2


def test_active_tool_carries_through_logic_lines(weld_doc):
    assert active_tool(weld_doc.program, 0) == "torch"
    assert active_tool(weld_doc.program, 8) == "torch"
