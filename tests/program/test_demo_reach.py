"""Every target of every demo program is reachable within the joint limits, and each taught
point's joints hint really reaches it (the cells are meant to be run, not just loaded)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import olp
from olp.cell import load_cell
from olp.program import CartesianTarget, JointTarget, load_program, targets_of

CELLS = Path(__file__).resolve().parents[2] / "cells"
DEMOS = [
    ("kuka_arc_welding", "weld_seams"),
    ("abb_pick_and_place", "pick_and_place"),
    ("collision_demo", "deburr_naive"),
]


@pytest.mark.parametrize("cell_name, program_name", DEMOS)
def test_demo_targets_are_reachable(cell_name, program_name):
    cell = load_cell(CELLS / cell_name)
    program = load_program(CELLS / cell_name / "programs" / f"{program_name}.xml", cell)
    placement = cell.robot(program.robot)
    robot = olp.load_robot(placement.model)
    checked = 0
    for ins in program.instructions:
        tool = cell.tool(getattr(ins, "tool", "tool0"))
        for target in targets_of(ins):
            target = program.resolve(target)
            if isinstance(target, JointTarget):
                assert robot.within_limits(np.array(target.joints))
                continue
            assert isinstance(target, CartesianTarget)
            flange = placement.base.inv() @ cell.frame_pose(target.frame) @ target.pose @ tool.tcp.inv()
            result = robot.ik(flange, near=np.array(target.joints_hint))
            assert result.solutions, (program_name, target, result.reason)
            hint = np.array(target.joints_hint)
            assert robot.within_limits(hint)
            assert robot.fk(hint).isclose(flange, tol_pos=1e-4, tol_ang=1e-4)  # hints hold 0.001 deg
            assert robot.branch(hint) == target.branch
            checked += 1
    assert checked >= 8
