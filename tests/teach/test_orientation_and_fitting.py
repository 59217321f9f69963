"""Tool orientation from the surface (angles, offset, corners, approach) and the move fitting
(LIN for straight runs, CIRC for circular ones, SPLINE for free curves)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.teach import FitSettings, PathSettings, ToolSettings, plan_seam
from olp.teach.arcs import fit_moves, spline_deviation
from olp.teach.orientation import reference_frames, tool_runs
from olp.teach.polyline import Curve, point_tangents
from tests.teach.conftest import polyline_distance, torch_angles

SQRT_HALF = math.sqrt(0.5)


def fillet(length=0.2, n=2) -> Curve:
    """A fillet seam along +x with the floor (+z) on the left and a wall (-y) on the right."""
    points = np.c_[np.linspace(0.0, length, n), np.zeros(n), np.zeros(n)]
    return Curve(points, np.tile([[0, 0, 1.0], [0, -1.0, 0]], (n - 1, 1, 1)))


def flat(points) -> Curve:
    points = np.asarray(points, dtype=float)
    return Curve(points, np.tile([[0, 0, 1.0], [0, 0, 1.0]], (len(points) - 1, 1, 1)),
                 closed=bool(np.allclose(points[0], points[-1])))


def test_tool_z_goes_into_the_corner_along_the_bisector_and_x_along_the_travel():
    frames = reference_frames(fillet())
    assert np.allclose(frames[:, :, 2], [0, SQRT_HALF, -SQRT_HALF])
    assert np.allclose(frames[:, :, 0], [1, 0, 0])
    assert np.allclose(np.linalg.det(frames), 1.0)
    floor = reference_frames(fillet(), "left")
    assert np.allclose(floor[:, :, 2], [0, 0, -1])


@settings(max_examples=40, deadline=None)
@given(lead=st.floats(-60, 60), tilt=st.floats(-60, 60), spin=st.floats(-180, 180))
def test_lead_and_tilt_are_the_angles_asked_for_and_spin_keeps_them(lead, tilt, spin):
    curve = fillet()
    tool = ToolSettings(lead=math.radians(lead), tilt=math.radians(tilt), spin=math.radians(spin))
    run = tool_runs(curve, tool)[0]
    z0 = -curve.bisectors[0]
    for rotation in run.rotations:
        got_lead, got_tilt = torch_angles(rotation[:, 2], [1, 0, 0], z0)
        assert got_lead == pytest.approx(math.radians(lead), abs=1e-9)
        assert got_tilt == pytest.approx(math.radians(tilt), abs=1e-9)


def test_positive_lead_pushes_and_positive_tilt_leans_towards_the_left_face():
    run = tool_runs(fillet(), ToolSettings(lead=math.radians(10)))[0]
    assert run.rotations[0][0, 2] > 0  # tool Z points forward along +x
    run = tool_runs(fillet(), ToolSettings(tilt=math.radians(10)))[0]
    z = run.rotations[0][:, 2]
    assert math.degrees(math.asin(-z[2])) == pytest.approx(35.0)  # 45 - 10 deg to the floor


def test_offset_moves_the_tcp_off_the_surface_along_the_reference_normal():
    run = tool_runs(fillet(), ToolSettings(offset=0.002))[0]
    assert np.allclose(run.points[:, 1:], [[-0.002 * SQRT_HALF, 0.002 * SQRT_HALF]])


def test_approach_and_retract_lie_back_along_tool_z():
    plan = plan_seam(fillet(), PathSettings(tool=ToolSettings(approach=0.03, retract=0.04, lead=0.2)))
    assert plan.roles[0] == "approach" and plan.roles[-1] == "retract"
    first, last = plan.poses[1], plan.poses[-2]
    assert np.allclose(plan.poses[0][:3, 3], first[:3, 3] - 0.03 * first[:3, 2])
    assert np.allclose(plan.poses[-1][:3, 3], last[:3, 3] - 0.04 * last[:3, 2])
    assert [m.kind for m in plan.moves] == ["PTP", "LIN", "LIN", "LIN"]


def square(side=0.1):
    return flat([[0, 0, 0], [side, 0, 0], [side, side, 0], [0, side, 0], [0, 0, 0]])


def test_corners_split_the_path_and_blend_the_orientation_over_the_blend_distance():
    tool = ToolSettings(lead=math.radians(20), corner_blend=0.01, heading="path")
    plan = plan_seam(square(), PathSettings(tool=tool))
    runs = [r for r in plan.runs if not r.turn]
    turns = [r for r in plan.runs if r.turn]
    assert len(runs) == 4 and len(turns) == 3  # the start/end corner of the loop is not blended
    for turn in turns:
        corner = turn.points[1]
        assert np.linalg.norm(turn.points[0] - corner) == pytest.approx(0.01)
        assert np.linalg.norm(turn.points[2] - corner) == pytest.approx(0.01)
        before, middle, after = turn.rotations
        half = math.acos((np.trace(before.T @ after) - 1) / 2) / 2
        assert math.acos(np.clip((np.trace(before.T @ middle) - 1) / 2, -1, 1)) == pytest.approx(half)
    kinds = [m.kind for m in plan.moves]
    assert kinds.count("LIN") == len(kinds) - 1


def test_reorient_turns_the_tool_in_place_at_a_corner():
    tool = ToolSettings(lead=math.radians(20), corner_mode="reorient", heading="path")
    plan = plan_seam(square(), PathSettings(tool=tool))
    in_place = [m for k, m in enumerate(plan.moves[1:], 1)
                if np.allclose(plan.poses[m.targets[-1]][:3, 3], plan.poses[plan.moves[k - 1].targets[-1]][:3, 3])]
    assert len(in_place) == 3


def test_a_fixed_heading_keeps_tool_x_instead_of_turning_it_with_the_travel():
    angles = np.linspace(0, 2 * math.pi, 73)
    circle = flat(np.c_[0.05 * np.cos(angles), 0.05 * np.sin(angles), np.zeros(73)])
    x_path = tool_runs(circle, ToolSettings(heading="path"))[0].rotations[:, :, 0]
    x_fixed = tool_runs(circle, ToolSettings(heading="fixed"))[0].rotations[:, :, 0]
    assert np.allclose(np.einsum("ij,ij->i", x_path, point_tangents(circle)), 1.0)
    assert np.allclose(x_fixed, x_fixed[0])


# -- fitting -----------------------------------------------------------------------------------


def fit(points, closed=False, **options):
    curve = flat(points)
    run = tool_runs(curve, ToolSettings(corner_angle=math.radians(60)))[0]
    return fit_moves(run.points, run.rotations, closed, FitSettings(**options)), run


def test_a_straight_run_is_one_lin():
    moves, _ = fit(np.c_[np.linspace(0, 0.3, 31), np.zeros(31), np.zeros(31)])
    assert [(m.kind, m.targets) for m in moves] == [("LIN", (30,))]


def test_an_arc_is_one_circ_and_a_full_circle_three():
    angles = np.radians(np.arange(0, 91, 3))
    quarter = np.c_[0.05 * np.cos(angles), 0.05 * np.sin(angles), np.zeros(len(angles))]
    moves, _ = fit(quarter)
    assert [m.kind for m in moves] == ["CIRC"] and moves[0].targets[-1] == len(angles) - 1
    angles = np.linspace(0, 2 * math.pi, 33)
    loop = np.c_[0.035 * np.cos(angles), 0.035 * np.sin(angles), np.zeros(33)]
    loop[-1] = loop[0]
    moves, _ = fit(loop, closed=True)
    assert [m.kind for m in moves] == ["CIRC"] * 3


def test_a_slot_is_line_arc_line():
    line1 = np.c_[np.linspace(-0.1, 0, 11), np.zeros(11), np.zeros(11)]
    angles = np.radians(np.arange(-90, 91, 5))[1:-1]
    arc = np.c_[0.02 * np.cos(angles), 0.02 + 0.02 * np.sin(angles), np.zeros(len(angles))]
    line2 = np.c_[np.linspace(0, -0.1, 11), np.full(11, 0.04), np.zeros(11)]
    moves, _ = fit(np.vstack([line1, arc, line2]))
    assert [m.kind for m in moves] == ["LIN", "CIRC", "CIRC", "LIN"]  # 180 deg: two CIRCs of 90


def test_a_free_curve_is_a_spline_within_the_tolerance():
    x = np.linspace(0, 0.2, 81)
    points = np.c_[x, 0.01 * np.sin(x * 40) + 0.004 * np.sin(x * 97), np.zeros(81)]
    moves, run = fit(points, tolerance=1e-4)
    kinds = {m.kind for m in moves}
    assert "SPLINE" in kinds
    spline = next(m for m in moves if m.kind == "SPLINE")
    start = 0 if moves[0] is spline else moves[moves.index(spline) - 1].targets[-1]
    nodes = run.points[[start] + list(spline.targets)]
    assert spline_deviation(nodes, run.points[start:spline.targets[-1] + 1]) <= 1e-4
    assert len(spline.targets) < 80  # fewer points than the polyline


def test_lin_only_keeps_the_chords_within_the_tolerance():
    angles = np.radians(np.arange(0, 181, 1))
    arc = np.c_[0.05 * np.cos(angles), 0.05 * np.sin(angles), np.zeros(len(angles))]
    moves, run = fit(arc, motion="lin", tolerance=5e-5)
    assert {m.kind for m in moves} == {"LIN"}
    kept = run.points[[0] + [m.targets[0] for m in moves]]
    assert polyline_distance(arc, kept).max() <= 5e-5
