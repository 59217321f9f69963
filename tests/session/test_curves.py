"""Curve teaching in the editor starts from the planner's joints (issue 15): the window's plan,
when it is of the program as it is, goes to olp.teach.teach_curve through olp.session.curves, and
the taught path starts from the joints the plan took at the move before the insertion point."""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

import numpy as np

from olp.cell import Cell, RobotPlacement
from olp.geometry import Pose
from olp.program import JointTarget, Program
from olp.robot.library import load_robot
from olp.session import curves, services
from olp.session.document import Snapshot
from olp.teach import TeachSettings
from olp.teach.polyline import Curve

CELL = Cell("c", robots=(RobotPlacement("r1", "kuka_kr6_r900_sixx", Pose()),))
ROBOT = load_robot("kuka_kr6_r900_sixx")
DOWN = np.radians([0, -60, 100, 0, 50, 0])  # the flange pointing down in front of the robot


def flipped_program() -> Program:
    """PTP to the wrist turned over at DOWN's pose, LIN 50 mm up: the plan keeps the flipped
    wrist, a solution of P1 afresh (from home) does not."""
    tcp = ROBOT.fk_matrix(DOWN)
    flipped = next(q for q in ROBOT.ik(tcp).solutions if ROBOT.branch(q).wrist == "flip")
    program = Program("p", robot="r1")
    above = Pose.from_matrix(tcp).offset(z=0.05)  # in world: 50 mm up
    program.ptp(JointTarget(tuple(flipped))).lin(program.point("P1", above), speed=0.5)
    return program


@lru_cache(maxsize=1)
def planned():
    """The snapshot (version 7) and the window's plan of it (services.plan, as the editor plans)."""
    program = flipped_program()
    snap = Snapshot(CELL, program, CELL.robot("r1"), ROBOT, 7)
    return snap, services.plan(snap)


def seam_below(program) -> Curve:
    """60 mm along x under P1, on a face whose normal is up (the tool points down)."""
    p = np.asarray(program.points["P1"].pose.position)
    return Curve(np.array([p + [0.0, 0.05, -0.08], p + [0.06, 0.05, -0.08]]), np.array([[[0, 0, 1], [0, 0, 1]]]))


def test_the_taught_curve_starts_from_the_planners_joints():
    snap, result = planned()
    trajectory = curves.plan_for(snap, result)
    assert trajectory is result.timeline.trajectory
    taught = curves.teach(snap, seam_below(snap.program), "world", TeachSettings(), 2, trajectory)
    assert taught.ok, [i.message for i in taught.issues]
    assert np.array_equal(taught.start, trajectory.solution(1).joints)
    assert taught.start_from == "the planned joints of line 2" and "the planned joints of line 2" in taught.choices()
    assert taught.branch == trajectory.solution(1).branch and taught.branch.wrist == "flip"  # the arm stays as planned
    alone = curves.teach(snap, seam_below(snap.program), "world", TeachSettings(), 2)  # no plan: P1 solved afresh
    assert alone.start_from == "the point of line 2 solved" and alone.branch.wrist == "noflip"


def test_a_plan_of_another_version_or_of_other_lines_is_not_taken():
    snap, result = planned()
    program = snap.program
    assert curves.plan_for(snap, None) is None
    assert curves.plan_for(replace(snap, version=8), result) is None  # the program changed since
    shorter = replace(program, instructions=list(program.instructions[:1]))
    assert curves.plan_for(replace(snap, program=shorter), result) is None  # its solutions name line 2
    failed = services.PlanResult(7, error="no plan")
    assert curves.plan_for(snap, failed) is None
