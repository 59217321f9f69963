"""Shared set-up for the curve-teaching tests: the welding demo cell, and the same cell with a
block and a drum on the table instead of the weldment (the torch may touch both, as a
deburring tool would)."""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

from olp.cell.io import load_cell
from olp.cell.model import AllowedCollision, Part
from olp.cell.shapes import Box, Cylinder
from olp.geometry import Pose
from olp.program import JointTarget, Program
from tests.conftest import REPO

BLOCK = (0.12, 0.08, 0.04)  # m
BLOCK_AT = (0.0, 0.05, 0.02)  # centre in the workpiece frame: standing on the table
DRUM_RADIUS, DRUM_LENGTH = 0.04, 0.06
DRUM_AT = (0.0, -0.08, 0.03)
HOME_DEG = (0, -90, 90, 0, 30, 0)


@lru_cache(maxsize=1)
def welding_cell():
    return load_cell(REPO / "cells" / "kuka_arc_welding")


@lru_cache(maxsize=1)
def primitives_cell():
    cell = welding_cell()
    keep = [p for p in cell.parts if p.name in ("pedestal", "welding_table")]
    block = Part("block", Box(BLOCK), Pose(BLOCK_AT), frame="workpiece", colour="#c04030")
    drum = Part("drum", Cylinder(DRUM_RADIUS, DRUM_LENGTH), Pose(DRUM_AT), frame="workpiece", colour="#3070c0")
    allowed = [AllowedCollision("r1", "pedestal"), AllowedCollision("torch", "block"),
               AllowedCollision("torch", "drum"), AllowedCollision("block", "welding_table"),
               AllowedCollision("drum", "welding_table")]
    return replace(cell, name="curve_teach_test", parts=tuple(keep) + (block, drum),
                   allowed_collisions=tuple(allowed))


def home_program(name: str = "taught") -> Program:
    """PTP home with the torch: where the curve statements go after."""
    program = Program(name, robot="r1")
    home = program.point("home", JointTarget.from_degrees(*HOME_DEG))
    program.ptp(home, tool="torch")
    return program


def polyline_distance(points, polyline) -> "np.ndarray":
    """Distance of each point (N, 3) from a polyline (M, 3)."""
    import numpy as np

    from olp.teach.edges import segment_distances

    polyline = np.asarray(polyline, dtype=float)
    return np.array([segment_distances(np.asarray(p, float), polyline[:-1], polyline[1:]).min() for p in points])


def torch_angles(z, tangent, reference_z):
    """(lead, tilt) in rad of a tool axis z against the travel direction and the axis the tool
    would have without them (tool Z into the surface): lead = angle of z towards the travel,
    tilt = signed turn of z's part across the travel, about the travel direction."""
    import math

    import numpy as np

    z, t, z0 = (np.asarray(v, float) / np.linalg.norm(v) for v in (z, tangent, reference_z))
    z0 = z0 - (z0 @ t) * t
    z0 /= np.linalg.norm(z0)
    lead = math.asin(max(-1.0, min(1.0, float(z @ t))))
    across = z - (z @ t) * t
    across /= np.linalg.norm(across)
    tilt = math.atan2(float(np.cross(z0, across) @ t), float(z0 @ across))
    return lead, tilt
