"""The reach check reads the plan: the planner's joints at a target (`JointPath.solutions`) show it
reached as programmed; only the targets the plan has no fitting joints for are solved again, and
the issues are the ones solving every target gives."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from olp.motion.trajectory import JointSolution
from olp.robot.configuration import Branch
from olp.robot.robot import Robot
from olp.sim.checks import _robot
from olp.sim.reach import reach_issues
from tests.sim.conftest import planned


def _where(index):
    return {"instruction": index, "time": None, "source": None}


@pytest.fixture
def solves(monkeypatch):
    """The number of Robot.ik calls made so far."""
    calls = []
    original = Robot.ik

    def counted(self, *args, **kwargs):
        calls.append(1)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Robot, "ik", counted)
    return calls


def _reach(cell, program, solutions=None):
    placement = cell.robot(program.robot)
    return reach_issues(program, cell, placement, _robot(placement), _where, solutions)


def _same(a, b) -> bool:
    return [(i.message, i.instruction, i.details) for i in a] == [(i.message, i.instruction, i.details) for i in b]


def test_the_planned_joints_are_read_instead_of_solving_the_targets(solves):
    cell, program, path = planned("abb_pick_and_place")
    assert path.solutions  # the planner's, carried by JointPath.from_trajectory
    assert _reach(cell, program) == [] and len(solves) > 0
    solves.clear()
    assert _reach(cell, program, path.solutions) == []
    assert len(solves) == 0  # every target of the plan: its planned joints reach it


def test_a_target_the_plan_lacks_is_solved(solves):
    cell, program, path = planned("abb_pick_and_place")
    lacking = dict(path.solutions)
    key = next(k for k, s in sorted(lacking.items()) if program.instructions[k[0]].__class__.__name__ == "Lin")
    del lacking[key]
    assert _reach(cell, program, lacking) == []
    assert len(solves) == 1  # that one


def test_planned_joints_in_another_configuration_do_not_hide_a_reach_issue():
    """pick1 asked as back/up/noflip, which the pose has no solution for: the planner's joints
    (front) do not reach it as asked, so it is solved, and the issue is the one without a plan."""
    cell, program, path = planned("abb_pick_and_place")
    program = dataclasses.replace(program, points=dict(program.points))
    program.points["pick1"] = dataclasses.replace(program.points["pick1"], branch=Branch("back", "up", "noflip"))
    alone = _reach(cell, program)
    assert alone and all("pick1" in i.message for i in alone)
    assert _same(_reach(cell, program, path.solutions), alone)


@pytest.mark.parametrize("change", ["turned", "beyond"])
def test_planned_joints_that_miss_the_target_do_not_count(solves, change):
    """Joints that put the flange elsewhere (as the path's orientation at a CIRC's auxiliary
    point, not the point's own) or lie outside the joint limits are not taken as reaching it."""
    cell, program, path = planned("abb_pick_and_place")
    robot = _robot(cell.robot(program.robot))
    _reach(cell, program)
    alone, off = len(solves), {}
    for key, solution in path.solutions.items():
        q = solution.joints.copy()
        if change == "turned":
            q[4] += 0.05  # the wrist turned by 3 deg
        else:
            q[0] = robot.upper[0] + 0.1
        off[key] = JointSolution(q, solution.code)
    solves.clear()
    assert _reach(cell, program, off) == []
    assert len(solves) == alone  # every target solved again
