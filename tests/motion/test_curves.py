"""Splines of lecture 10.3.5-10.3.7: the piecewise cubic example, C2 cubic splines, Bezier with tau."""

from __future__ import annotations

import numpy as np
import pytest

from olp.motion.curves import BezierCurve, CubicCurve, bernstein, bezier_controls, hermite_segments

POINTS = np.array([[0.0, 0], [1, 2], [2, 1], [4, 4]])


def test_lecture_piecewise_cubic_example():
    """10.3.5: P_I..P_IV, all velocities (1, 0), t_e = 1."""
    segments = hermite_segments(POINTS, np.tile([1.0, 0.0], (4, 1)), t_e=1.0)
    expected = [  # (a3, a2, a1, a0) as printed in the script
        ([0, -4], [0, 6], [1, 0], [0, 0]),
        ([0, 2], [0, -3], [1, 0], [1, 2]),
        ([-2, -6], [3, 9], [1, 0], [2, 1]),
    ]
    for (a0, a1, a2, a3), (e3, e2, e1, e0) in zip(segments, expected):
        assert a3 == pytest.approx(e3) and a2 == pytest.approx(e2)
        assert a1 == pytest.approx(e1) and a0 == pytest.approx(e0)
    for k, (a0, a1, a2, a3) in enumerate(segments):  # interpolates, velocity (1, 0) at both ends
        assert a0 + a1 + a2 + a3 == pytest.approx(POINTS[k + 1])
        assert a1 + 2 * a2 + 3 * a3 == pytest.approx([1.0, 0.0])


@pytest.mark.parametrize("kind", ["natural", "clamped"])
def test_c2_cubic_spline_passes_the_points_with_continuous_second_derivative(kind):
    curve = CubicCurve(POINTS, kind)
    assert curve(curve.knots) == pytest.approx(POINTS)
    for knot in curve.knots[1:-1]:
        for order in (1, 2):
            left, right = curve(knot - 1e-9, order), curve(knot + 1e-9, order)
            assert left == pytest.approx(right, abs=1e-6)
    if kind == "natural":
        assert curve(curve.knots[[0, -1]], 2) == pytest.approx(np.zeros((2, 2)), abs=1e-9)
    else:  # unit chord directions at the ends
        d0 = (POINTS[1] - POINTS[0]) / np.linalg.norm(POINTS[1] - POINTS[0])
        assert curve(0.0, 1) == pytest.approx(d0)


def test_bernstein_polynomials_are_a_partition_of_unity_and_symmetric():
    t = np.linspace(0, 1, 11)
    b = bernstein(t)
    assert b.sum(axis=1) == pytest.approx(np.ones(11))  # (10.10)
    assert bernstein(1 - t)[:, ::-1] == pytest.approx(b)  # (10.11)
    assert np.all(b >= 0)  # (10.12)
    # (10.15) multiplied out as in 10.3.7
    p = np.array([0.0, 1.0, 3.0, 4.0])
    x = p[0] * (-t**3 + 3 * t**2 - 3 * t + 1) + p[1] * (3 * t**3 - 6 * t**2 + 3 * t) \
        + p[2] * (-3 * t**3 + 3 * t**2) + p[3] * t**3
    assert b @ p == pytest.approx(x)


def test_bezier_supporting_points_with_tau():
    ctrl = bezier_controls(POINTS, tau=1.0)
    # P1 extends the handle arriving at the node by tau: P1 = P0 + tau (P0 - S_v)
    for k in range(1, len(ctrl)):
        assert ctrl[k, 1] == pytest.approx(ctrl[k, 0] + (ctrl[k, 0] - ctrl[k - 1, 2]))
    curve = BezierCurve(POINTS, tau=1.0)
    assert curve(curve.node_params) == pytest.approx(POINTS)
    for knot in curve.node_params[1:-1]:  # tau = 1: C1 joins
        assert curve(knot - 1e-9, 1) == pytest.approx(curve(knot + 1e-9, 1), abs=1e-6)
    curve = BezierCurve(POINTS, tau=1.3)
    for knot in curve.node_params[1:-1]:  # tau = 1.3: same tangent direction, longer handle after
        before, after = curve(knot - 1e-9, 1)[0], curve(knot + 1e-9, 1)[0]
        assert after == pytest.approx(1.3 * before, rel=1e-6)
    ctrl13 = bezier_controls(POINTS, tau=1.3)
    assert ctrl13[0, 1] == pytest.approx(POINTS[0] + 1.3 * (POINTS[1] - POINTS[0]) / 3)


def test_bezier_of_two_points_is_the_straight_line():
    curve = BezierCurve(POINTS[:2])
    t = np.linspace(0, 1, 7)
    assert curve(t) == pytest.approx(POINTS[0] + t[:, None] * (POINTS[1] - POINTS[0]))
