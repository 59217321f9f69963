"""Shared set-up for the simulation tests: the demo cells, their programs planned once, and small
hand-made cells (a robot and a thin plate) whose answers are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from olp.cell.io import load_cell
from olp.cell.model import Cell, Part, RobotPlacement
from olp.cell.shapes import Box
from olp.geometry import Pose
from olp.program.io import load_program
from olp.sim.path import JointPath
from tests.conftest import REPO

DEMOS = {
    "kuka_arc_welding": "weld_seams",
    "abb_pick_and_place": "pick_and_place",
    "collision_demo": "deburr_naive",
}


def demo(name: str):
    cell = load_cell(REPO / "cells" / name)
    return cell, load_program(REPO / "cells" / name / "programs" / f"{DEMOS[name]}.xml", cell)


_planned: dict = {}


def planned(name: str):
    """(cell, program, JointPath) of a demo, planned once per test session."""
    from olp.sim.checks import plan_path

    if name not in _planned:
        cell, program = demo(name)
        _planned[name] = (cell, program, plan_path(program, cell)[0])
    return _planned[name]


def plate_cell(thickness: float = 0.005) -> Cell:
    """A KUKA KR 6 and an upright plate across the arc its wrist sweeps when A1 turns."""
    angle = math.radians(45.0)
    plate = Part("plate", Box((0.6, thickness, 0.6)),
                 Pose.from_xyz_rpy(0.45 * math.cos(angle), 0.45 * math.sin(angle), 0.6, 0.0, 0.0, angle),
                 kind="fixture")
    return Cell("plate_test", robots=(RobotPlacement("r1", "kuka_kr6_r900_sixx"),), parts=(plate,))


# A1 from -10 to -80 deg swings the arm through the plate at 45 deg; both ends are clear of it.
SWING = (np.radians([-10, -90, 90, 0, 0, 0]), np.radians([-80, -90, 90, 0, 0, 0]))


def two_sample_path(q0, q1, duration: float = 1.0) -> JointPath:
    return JointPath(np.array([0.0, duration]), np.array([q0, q1]), np.array([0, 0]))


@pytest.fixture
def plate():
    return plate_cell()
