"""quat_slerp: endpoints, constant angular speed, shortest path, nearly equal inputs."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from olp import geometry as g

from .strategies import unit_quaternions, unit_vectors

SETTINGS = settings(max_examples=300, deadline=None)


def same_rotation(q1, q2, tol=1e-12):
    return g.quat_angle(q1, q2) <= tol


@SETTINGS
@given(unit_quaternions, unit_quaternions)
def test_endpoints(q0, q1):
    assert np.max(np.abs(g.quat_slerp(q0, q1, 0.0) - q0)) <= 1e-15
    assert same_rotation(g.quat_slerp(q0, q1, 1.0), q1)


@SETTINGS
@given(unit_quaternions, unit_quaternions, st.floats(0.0, 1.0))
def test_constant_angular_speed(q0, q1, t):
    total = g.quat_angle(q0, q1)
    qt = g.quat_slerp(q0, q1, t)
    assert abs(g.quat_angle(qt, q0) - t * total) <= 1e-12
    assert abs(g.quat_angle(qt, q1) - (1 - t) * total) <= 1e-12  # on the arc, not off it


@SETTINGS
@given(unit_quaternions, unit_quaternions)
def test_shortest_path_ignores_the_sign_of_the_target(q0, q1):
    t = np.linspace(0, 1, 7)
    a = g.quat_slerp(q0, q1, t)
    b = g.quat_slerp(q0, -q1, t)  # antipodal: the same orientation
    assert all(same_rotation(x, y) for x, y in zip(a, b))
    # the short way: the angle from the start grows linearly up to the smallest angle (<= pi)
    total = g.quat_angle(q0, q1)
    assert total <= np.pi
    assert np.all(np.abs(g.quat_angle(a, q0) - t * total) <= 1e-12)


def test_antipodal_input_takes_the_short_way():
    q0 = g.matrix_to_quat(g.rot_z(0.0))
    q1 = -g.matrix_to_quat(g.rot_z(0.2))  # same as +0.2 about z
    mid = g.quat_slerp(q0, q1, 0.5)
    assert same_rotation(mid, g.matrix_to_quat(g.rot_z(0.1)))


@SETTINGS
@given(unit_quaternions, unit_vectors, st.sampled_from([0.0, 1e-300, 1e-16, 1e-13, 1e-10, 1e-7]))
def test_nearly_equal_quaternions_give_no_nan(q0, axis, angle):
    q1 = g.quat_multiply(q0, g.matrix_to_quat(g.axis_angle_to_matrix(axis, angle)))
    t = np.linspace(-0.5, 1.5, 9)
    qt = g.quat_slerp(q0, q1, t)
    assert np.all(np.isfinite(qt))
    assert np.allclose(np.linalg.norm(qt, axis=-1), 1, atol=1e-15)
    assert np.all(np.abs(g.quat_angle(qt, q0) - np.abs(t) * g.quat_angle(q0, q1)) <= 1e-15)


def test_array_t_and_extrapolation():
    q0 = np.array([1.0, 0, 0, 0])
    q1 = g.matrix_to_quat(g.rot_x(0.4))
    qt = g.quat_slerp(q0, q1, np.array([-1.0, 0.25, 2.0]))
    assert qt.shape == (3, 4)
    for q, angle in zip(qt, [-0.4, 0.1, 0.8]):
        assert same_rotation(q, g.matrix_to_quat(g.rot_x(angle)))


def test_batched_quaternions_with_batched_t():
    rng = np.random.default_rng(3)
    q0, q1 = g.quat_normalize(rng.normal(size=(2, 5, 4)))
    t = rng.uniform(size=5)
    qt = g.quat_slerp(q0, q1, t)
    for i in range(5):
        assert np.max(np.abs(qt[i] - g.quat_slerp(q0[i], q1[i], t[i]))) <= 1e-15
