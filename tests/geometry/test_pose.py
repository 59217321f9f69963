"""Pose: construction, canonical form, algebra, vendor edges, batches."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.geometry import Pose, matrices_to_poses, poses_to_matrices, rotations as rot

from .strategies import points, unit_quaternions

SETTINGS = settings(max_examples=200, deadline=None)
poses = st.builds(Pose, points, unit_quaternions)
degrees = st.floats(-180.0, 180.0)
millimetres = st.floats(-3000.0, 3000.0)


def matrix_close(a: Pose, b: Pose, tol=1e-12):
    return np.max(np.abs(a.matrix - b.matrix)) <= tol


# -- construction and value semantics ------------------------------------------------------------


def test_default_is_identity():
    assert Pose() == Pose.identity()
    assert np.array_equal(Pose().matrix, np.eye(4))
    assert Pose().position == (0.0, 0.0, 0.0) and Pose().quaternion == (1.0, 0.0, 0.0, 0.0)


def test_fields_become_tuples_of_floats_and_quaternion_is_canonical():
    p = Pose(np.array([1, 2, 3]), np.array([-2.0, 0, 0, 0]))
    assert p.position == (1.0, 2.0, 3.0) and all(type(v) is float for v in p.position)
    assert p.quaternion == (1.0, 0.0, 0.0, 0.0)
    assert Pose((0, 0, 0), (0, 0, -1, 0)).quaternion == (0.0, 0.0, 1.0, 0.0)
    assert Pose((0, 0, 0), (-0.5, -0.5, 0.5, 0.5)).quaternion == (0.5, 0.5, -0.5, -0.5)


@pytest.mark.parametrize(
    ("position", "quaternion"),
    [((np.nan, 0, 0), (1, 0, 0, 0)), ((0, 0, np.inf), (1, 0, 0, 0)), ((0, 0, 0), (np.nan, 0, 0, 0)),
     ((0, 0, 0), (0, 0, 0, 0)), ((0, 0), (1, 0, 0, 0)), ((0, 0, 0), (1, 0, 0))],
)  # fmt: skip
def test_invalid_input_rejected(position, quaternion):
    with pytest.raises(ValueError):
        Pose(position, quaternion)


def test_equality_and_hash():
    a = Pose.from_kuka_abc(500, 0, 1000, 90, 0, 180)
    b = Pose.from_kuka_abc(500, 0, 1000, 90, 0, 180)
    assert a == b and hash(a) == hash(b)
    assert len({a, b, Pose()}) == 2
    assert a != Pose.from_kuka_abc(500, 0, 1000, 90, 0, 179)
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.position = (0, 0, 0)


@SETTINGS
@given(poses)
def test_rebuilding_from_fields_is_stable(p):
    assert Pose(p.position, p.quaternion) == p
    assert dataclasses.replace(p, position=(1.0, 2.0, 3.0)).quaternion == p.quaternion


def test_properties_are_fresh_arrays():
    p = Pose.from_xyz_rpy(0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
    p.p[0] = 99.0
    p.matrix[0, 3] = 99.0
    assert p.position[0] == 0.1
    assert p.q.shape == (4,) and p.rotation.shape == (3, 3) and p.matrix.shape == (4, 4)


# -- algebra -------------------------------------------------------------------------------------


@SETTINGS
@given(poses, poses, poses)
def test_composition_is_associative_and_matches_matrices(a, b, c):
    assert matrix_close((a @ b) @ c, a @ (b @ c))
    assert np.max(np.abs((a @ b).matrix - a.matrix @ b.matrix)) <= 1e-12


@SETTINGS
@given(poses)
def test_inverse(p):
    assert (p @ p.inv()).isclose(Pose(), 1e-12, 1e-12)
    assert (p.inv() @ p).isclose(Pose(), 1e-12, 1e-12)
    assert np.max(np.abs(p.inv().matrix - np.linalg.inv(p.matrix))) <= 1e-12


@SETTINGS
@given(poses, points)
def test_transform_point_is_the_matrix_product(p, x):
    expected = (p.matrix @ np.append(x, 1.0))[:3]
    assert np.max(np.abs(p.transform_point(x) - expected)) <= 1e-12
    assert np.max(np.abs(p.rotate_vector(x) - p.rotation @ x)) <= 1e-12


def test_transform_points_batch():
    p = Pose.from_xyz_rpy(0.1, -0.2, 0.3, 0.5, -0.4, 2.0)
    pts = np.random.default_rng(4).normal(size=(6, 3))
    out = p.transform_points(pts)
    assert out.shape == (6, 3)
    for x, y in zip(pts, out):
        assert np.max(np.abs(p.transform_point(x) - y)) <= 1e-15
    assert p.rotate_vector(pts).shape == (6, 3)


def test_composition_order_is_a_then_b_in_a_frame():
    a = Pose.from_xyz_rpy(1, 0, 0, 0, 0, math.pi / 2)  # 1 m along x, turned 90 deg about z
    b = Pose.from_translation(1, 0, 0)  # 1 m along a's x, which is the world y
    assert np.allclose((a @ b).position, (1, 1, 0), atol=1e-15)


def test_interpolate_and_distance():
    a = Pose.from_xyz_rpy(0, 0, 0, 0, 0, 0)
    b = Pose.from_xyz_rpy(1, 2, 2, 0, 0, 1.0)
    assert a.interpolate(b, 0.0) == a
    assert a.interpolate(b, 1.0).isclose(b, 1e-15, 1e-15)
    mid = a.interpolate(b, 0.5)
    assert mid.isclose(Pose.from_xyz_rpy(0.5, 1, 1, 0, 0, 0.5), 1e-15, 1e-15)
    dp, da = a.distance(b)
    assert dp == 3.0 and abs(da - 1.0) <= 1e-15
    assert a.isclose(Pose.from_translation(0, 0, 1e-10))
    assert not a.isclose(Pose.from_translation(0, 0, 1e-8))


# -- conversions ---------------------------------------------------------------------------------


@SETTINGS
@given(millimetres, millimetres, millimetres, degrees, st.floats(-89.0, 89.0), degrees)
def test_kuka_abc_round_trip(x, y, z, a, b, c):
    p = Pose.from_kuka_abc(x, y, z, a, b, c)
    back = p.to_kuka_abc()
    assert all(isinstance(v, float) for v in back)
    assert np.max(np.abs(np.array(back[:3]) - (x, y, z))) <= 1e-9
    for got, want in zip(back[3:], (a, b, c)):
        assert abs((got - want + 180.0) % 360.0 - 180.0) <= 1e-9
        assert -180.0 < got <= 180.0
    assert matrix_close(Pose.from_kuka_abc(*back), p)


def test_kuka_example_and_180_wrap():
    p = Pose.from_kuka_abc(500, 0, 1000, 90, 0, 180)
    assert np.array_equal(p.rotation, [[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    assert p.to_kuka_abc() == (500.0, 0.0, 1000.0, 90.0, 0.0, 180.0)
    assert Pose.from_kuka_abc(1, 2, 3, 30, 20, -180) == Pose.from_kuka_abc(1, 2, 3, 30, 20, 180)
    assert Pose.from_kuka_abc(1, 2, 3, 30, 20, -180).to_kuka_abc()[5] == 180.0


def test_kuka_lock_sets_c_to_zero():
    p = Pose.from_kuka_abc(0, 0, 0, 30, 90, 40)
    x, y, z, a, b, c = p.to_kuka_abc()
    assert (b, c) == (90.0, 0.0) and abs(a - (30 - 40)) <= 1e-12
    assert matrix_close(Pose.from_kuka_abc(x, y, z, a, b, c), p)


def test_abb_round_trip():
    p = Pose.from_abb(100, 200, 300, 0.5, 0.5, 0.5, 0.5)
    assert p.to_abb() == ((100.0, 200.0, 300.0), (0.5, 0.5, 0.5, 0.5))
    assert p.to_abb_quaternion() == (0.5, 0.5, 0.5, 0.5)
    flipped = Pose.from_abb(0, 0, 0, -0.5, -0.5, -0.5, -0.5)
    assert flipped == Pose.from_abb(0, 0, 0, 0.5, 0.5, 0.5, 0.5)


@SETTINGS
@given(poses)
def test_angle_conversions_round_trip(p):
    assert matrix_close(Pose.from_xyz_rpy(*p.to_xyz_rpy()), p)
    assert matrix_close(Pose.from_zyz(*p.to_zyz()), p)
    assert matrix_close(Pose.from_matrix(p.matrix), p)
    assert matrix_close(Pose.from_rotation(p.rotation, p.position), p)
    axis, angle = rot.matrix_to_axis_angle(p.rotation)
    assert matrix_close(Pose.from_axis_angle(p.position, axis, angle), p)
    assert matrix_close(Pose.from_rotvec(p.position, rot.matrix_to_rotvec(p.rotation)), p)


def test_named_constructors():
    assert Pose.from_translation(1, 2, 3).position == (1.0, 2.0, 3.0)
    p = Pose.from_xyz_rpy(0, 0, 0, 0.1, 0.2, 0.3)
    assert np.allclose(p.rotation, rot.rpy_to_matrix(0.1, 0.2, 0.3), atol=1e-15)
    assert np.allclose(p.to_xyz_rpy()[3:], (0.1, 0.2, 0.3), atol=1e-15)
    q = Pose.from_axis_angle((0, 0, 0), (0, 0, 2), math.pi / 2)
    c45 = math.cos(math.pi / 4)
    assert np.allclose(q.quaternion, (c45, 0, 0, c45), atol=1e-15)
    assert Pose.from_rotvec((0, 0, 0), (0, 0, 0)) == Pose()


def test_from_matrix_repairs_rounding_and_rejects_garbage():
    p = Pose.from_xyz_rpy(0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
    rounded = np.round(p.matrix, 6)
    q = Pose.from_matrix(rounded)
    assert q.isclose(p, 1e-6, 1e-5)
    with pytest.raises(ValueError):
        Pose.from_matrix(np.diag([1.0, 1.0, -1.0, 1.0]))  # reflection
    with pytest.raises(ValueError):
        Pose.from_matrix(np.diag([2.0, 2.0, 2.0, 1.0]))  # scaled
    bad_row = np.eye(4)
    bad_row[3, 0] = 1.0
    with pytest.raises(ValueError):
        Pose.from_matrix(bad_row)
    with pytest.raises(ValueError):
        Pose.from_matrix(np.eye(3))


def test_repr_in_mm_and_degrees():
    text = repr(Pose.from_kuka_abc(500, 0, 1000, 90, 0, 180))
    assert text == (
        "Pose(x=500.000 mm, y=0.000 mm, z=1000.000 mm, A=90.000 deg, B=0.000 deg, C=180.000 deg)"
    )


# -- batches ---------------------------------------------------------------------------------


@SETTINGS
@given(st.lists(poses, max_size=6))
def test_batch_matrices_agree_with_per_pose(ps):
    T = poses_to_matrices(ps)
    assert T.shape == (len(ps), 4, 4)
    for p, t in zip(ps, T):
        assert np.array_equal(t, p.matrix)
    back = matrices_to_poses(T)
    assert len(back) == len(ps)
    for p, b in zip(ps, back):
        assert b == Pose.from_matrix(p.matrix)
        assert matrix_close(b, p)


def test_matrices_to_poses_rejects_bad_input():
    with pytest.raises(ValueError):
        matrices_to_poses(np.eye(4))
    with pytest.raises(ValueError):
        matrices_to_poses(np.stack([np.eye(4), np.diag([1.0, 1.0, -1.0, 1.0])]))
