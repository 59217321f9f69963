"""circle_through_points: the CIRC circle from start, auxiliary and target point."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings

from olp.geometry import CollinearPointsError, circle_through_points

from .strategies import points

SETTINGS = settings(max_examples=300, deadline=None)


def shape_ratio(p1, p2, p3):
    area = 0.5 * np.linalg.norm(np.cross(p2 - p1, p3 - p1))
    longest = max(np.linalg.norm(p2 - p1), np.linalg.norm(p3 - p1), np.linalg.norm(p3 - p2))
    return area / longest**2 if longest > 0 else 0.0


def test_unit_circle_half_turn():
    c = circle_through_points([1, 0, 0], [0, 1, 0], [-1, 0, 0])
    assert np.allclose(c.center, 0, atol=1e-15) and abs(c.radius - 1) <= 1e-15
    assert np.allclose(c.normal, (0, 0, 1)) and np.allclose(c.u, (1, 0, 0))
    assert np.allclose(c.v, (0, 1, 0))
    assert abs(c.sweep - np.pi) <= 1e-15 and abs(c.aux_angle - np.pi / 2) <= 1e-15
    assert np.allclose(c.tangent_at(0.0), (0, 1, 0))
    assert abs(c.arc_length(c.sweep) - np.pi) <= 1e-15


def test_clockwise_points_flip_the_normal():
    c = circle_through_points([1, 0, 0], [0, -1, 0], [-1, 0, 0])
    assert np.allclose(c.normal, (0, 0, -1))
    assert abs(c.aux_angle - np.pi / 2) <= 1e-15


def test_arc_longer_than_half_a_turn():
    # aux point before the target the long way round: sweep 270 deg
    c = circle_through_points([1, 0, 0], [-1, 0, 0], [0, -1, 0])
    assert abs(c.sweep - 1.5 * np.pi) <= 1e-15 and abs(c.aux_angle - np.pi) <= 1e-15


@SETTINGS
@given(points, points, points)
def test_random_triples(p1, p2, p3):
    # Near-collinear triangles have an ill-conditioned centre (error ~ eps / ratio); the 1e-12
    # claim is for triangles that are at least a little fat.
    assume(shape_ratio(p1, p2, p3) > 1e-3)
    c = circle_through_points(p1, p2, p3)
    center = np.array(c.center)
    for p in (p1, p2, p3):
        assert abs(np.linalg.norm(p - center) - c.radius) <= 1e-12 * c.radius
    scale = max(c.radius, 1.0)
    assert np.max(np.abs(c.point_at(0.0) - p1)) <= 1e-12 * scale
    assert np.max(np.abs(c.point_at(c.aux_angle) - p2)) <= 1e-12 * scale
    assert np.max(np.abs(c.point_at(c.sweep) - p3)) <= 1e-12 * scale
    assert 0 < c.aux_angle < c.sweep < 2 * np.pi
    n, u, v = np.array(c.normal), np.array(c.u), np.array(c.v)
    assert np.allclose(np.array([n, u, v]) @ np.array([n, u, v]).T, np.eye(3), atol=1e-14)
    assert np.allclose(np.cross(n, u), v, atol=1e-15)
    # counter-clockwise about the normal: (p2 - p1) x (p3 - p1) points along it
    assert np.cross(p2 - p1, p3 - p1) @ n > 0
    # the tangent is the derivative of point_at with respect to angle, divided by the radius
    t, h = 0.5 * c.sweep, 1e-6
    numeric = (c.point_at(t + h) - c.point_at(t - h)) / (2 * h * c.radius)
    assert np.allclose(c.tangent_at(t), numeric, atol=1e-6)


def test_point_at_is_array_capable():
    c = circle_through_points([1, 0, 0], [0, 1, 0], [-1, 0, 0])
    angles = np.linspace(0, c.sweep, 5)
    pts = c.point_at(angles)
    assert pts.shape == (5, 3) and c.tangent_at(angles).shape == (5, 3)
    assert np.allclose(np.linalg.norm(pts - np.array(c.center), axis=1), c.radius)
    assert np.allclose(c.arc_length(angles), angles * c.radius)


@pytest.mark.parametrize(
    "pts",
    [
        ([0, 0, 0], [1, 1, 1], [2, 2, 2]),  # on a line
        ([0, 0, 0], [2, 2, 2], [1, 1, 1]),  # on a line, aux outside
        ([1, 2, 3], [1, 2, 3], [4, 5, 6]),  # start == aux
        ([1, 2, 3], [4, 5, 6], [1, 2, 3]),  # start == target
        ([1, 1, 1], [1, 1, 1], [1, 1, 1]),  # all the same
        ([0, 0, 0], [1, 1e-10, 0], [2, 0, 0]),  # collinear within the relative tolerance
        ([0, 0, 0], [1000, 1e-7, 0], [2000, 0, 0]),  # the same shape, a thousand times larger
    ],
)
def test_collinear_points_raise(pts):
    with pytest.raises(CollinearPointsError, match="collinear"):
        circle_through_points(*pts)


def test_collinear_error_is_a_value_error_and_bad_input_rejected():
    assert issubclass(CollinearPointsError, ValueError)
    with pytest.raises(ValueError):
        circle_through_points([0, 0, np.nan], [1, 0, 0], [0, 1, 0])
    with pytest.raises(ValueError):
        circle_through_points([0, 0], [1, 0, 0], [0, 1, 0])


def test_small_but_fat_triangle_is_fine():
    c = circle_through_points([0, 0, 0], [1e-6, 1e-6, 0], [2e-6, 0, 0])
    assert abs(c.radius - 1e-6) <= 1e-18
