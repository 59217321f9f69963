"""Curve teaching where the program has its external axes (issue 15): on the positioner of
cells/positioner_welding turned by the move before the insertion point, the taught points lie on
the pipe where it is turned, the joints they are taught with put the torch there, and the planner
takes those joints when the program runs."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from olp.cell.io import load_cell
from olp.motion import plan
from olp.program import JointTarget, Program
from olp.program.targets import ExternalValues
from olp.robot.library import load_robot
from olp.teach import MeshEdges, TeachSettings, body_mesh, insert_into_program, teach_curve
from olp.teach.polyline import Curve
from olp.teach.statements import Standing
from tests.conftest import REPO

WELD_DEG = (-70, -90, 90, 0, 45, 0)  # the KR 16-2 beside the positioner (the demo's home)
TILTED = (math.pi / 2, 0.0)  # E1 90 deg: the pipe's axis horizontal


@lru_cache(maxsize=1)
def positioner_cell():
    return load_cell(REPO / "cells" / "positioner_welding")


def program_at(ext) -> Program:
    """PTP to the demo's home joints with the positioner at `ext` (SI)."""
    program = Program("taught", robot="r1")
    home = program.point("home", JointTarget(tuple(np.radians(WELD_DEG)),
                                             ext=ExternalValues(tuple(ext), ("deg", "deg"))))
    program.ptp(home, tool="torch")
    return program


def quarter_rim():
    """A quarter of the pipe's upper rim (in frame pipe), reachable with the pipe tilted only."""
    cell = positioner_cell()
    mesh, frame = body_mesh(cell, "pipe_body")
    edges = MeshEdges(mesh)
    k, _ = edges.nearest_edge([0.1, 0.0, 0.2])
    rim = edges.curve(edges.extend(k)).starting_at(0)
    return rim.between(0.0, rim.length / 4), frame


def test_a_curve_on_the_turned_positioner_is_taught_on_the_part_where_it_is():
    cell = positioner_cell()
    program = program_at(TILTED)
    arc, frame = quarter_rim()
    taught = teach_curve(arc, frame, program, cell, TeachSettings())
    assert taught.ok, [i.message for i in taught.issues]
    assert np.allclose(taught.ext, TILTED)
    tree = cell.kinematics()
    turned = tree.frame_matrix(frame, tree.axes_of("r1", TILTED))
    at_home = tree.frame_matrix(frame)
    robot = load_robot(cell.robot("r1").model)
    base, tcp = cell.robot("r1").base.matrix, cell.tool("torch").tcp.matrix
    for (name, point), world in zip(taught.points.items(), taught.world):
        assert point.frame == frame and point.ext is None  # the program's axes hold there
        assert np.allclose(turned @ point.pose.matrix, world, atol=1e-9)  # on the pipe where it is turned
        assert np.allclose(base @ robot.fk_matrix(np.array(point.joints_hint)) @ tcp, world, atol=1e-7), name
        assert np.linalg.norm(at_home[:3, 3] - world[:3, 3]) > 0.1  # not where the pipe stands at home
    # planned with the taught statements: the positioner stays tilted, the planner takes the taught joints
    first = insert_into_program(program, taught)
    trajectory = plan(program, cell)
    for i in range(first + 1, len(program.instructions)):
        hint = program.resolve(program.instructions[i].target).joints_hint
        assert np.allclose(trajectory.target_ext[i], TILTED)
        assert np.allclose(trajectory.solution(i).joints, hint, atol=1e-9)


def test_the_axes_at_the_insertion_point_come_from_the_plan_else_from_the_program():
    cell = positioner_cell()
    placement = cell.robot("r1")
    robot = load_robot(placement.model)
    program = program_at(TILTED)
    program.ptp(program.point("turned", JointTarget(tuple(np.radians(WELD_DEG)),
                                                    ext=ExternalValues((0.3, 1.2), ("deg", "deg")))), tool="torch")
    assert np.allclose(Standing.at(program, cell, placement, robot, 0).ext, [0.0, 0.0])  # home before the first move
    assert np.allclose(Standing.at(program, cell, placement, robot, 1).ext, TILTED)
    assert np.allclose(Standing.at(program, cell, placement, robot, 2).ext, [0.3, 1.2])
    trajectory = plan(program, cell)
    trajectory.target_ext[1] = np.array([0.5, -0.5])  # the plan's values win where it has them
    assert np.allclose(Standing.at(program, cell, placement, robot, 2, trajectory).ext, [0.5, -0.5])
    weld = load_cell(REPO / "cells" / "kuka_arc_welding")
    plain = weld.robot()
    assert Standing.at(program, weld, plain, load_robot(plain.model), 2).ext is None  # no external axes


def test_a_curve_is_taught_from_the_base_where_the_track_has_the_robot():
    cell = load_cell(REPO / "cells" / "track_handling")
    robot = load_robot(cell.robot("r1").model)
    tree = cell.kinematics()
    q = np.radians([0, 20, 10, 0, 60, 0])
    program = Program("taught", robot="r1")
    program.ptp(program.point("out", JointTarget(tuple(q), ext=ExternalValues((2.5,), ("mm",)))), tool="vacuum")
    base = tree.robot_base("r1", tree.axes_of("r1", [2.5]))  # 2.5 m along the track from its home
    tcp = cell.tool("vacuum").tcp.matrix
    below = (base @ robot.fk_matrix(q) @ tcp)[:3, 3] - [0.0, 0.0, 0.15]
    line = Curve(np.array([below, below + [0.1, 0.0, 0.0]]), np.array([[[0, 0, 1], [0, 0, 1]]]))
    taught = teach_curve(line, "world", program, cell, TeachSettings())
    assert taught.ok, [i.message for i in taught.issues]
    assert np.allclose(taught.ext, [2.5]) and taught.start_from == "the joints of line 1"
    for point, world in zip(taught.points.values(), taught.world):
        assert np.allclose(base @ robot.fk_matrix(np.array(point.joints_hint)) @ tcp, world, atol=1e-7)
