"""The quaternion functions of olp.geometry.rotations give, bit for bit (signs of zero too), the numbers
of their plain formulations below (all candidates stacked and one taken, np.linalg.norm, the first
nonzero by argmax, the components by moveaxis): the fewer numpy calls they make instead change
no result (issue 15)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.geometry import rotations as rot

from .strategies import unit_quaternions


def ref_normalize(q):
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def ref_canonical(q):
    first = np.argmax(q != 0, axis=-1)[..., None]
    lead = np.take_along_axis(q, first, axis=-1)
    return np.where(lead < 0, -q, q) + 0.0


def ref_multiply(q1, q2):
    w1, x1, y1, z1 = np.moveaxis(q1, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(q2, -1, 0)
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=-1)


def ref_to_matrix(q):
    s = 2.0 / np.sum(q * q, axis=-1)
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y),
                     s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x),
                     s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)],
                    axis=-1).reshape(q.shape[:-1] + (3, 3))


def ref_matrix_to_quat(R):
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = np.moveaxis(R, (-2, -1), (0, 1))
    tr = r11 + r22 + r33
    candidates = np.stack([np.stack([1 + tr, r32 - r23, r13 - r31, r21 - r12], -1),
                           np.stack([r32 - r23, 1 + 2 * r11 - tr, r12 + r21, r13 + r31], -1),
                           np.stack([r13 - r31, r12 + r21, 1 + 2 * r22 - tr, r23 + r32], -1),
                           np.stack([r21 - r12, r13 + r31, r23 + r32, 1 + 2 * r33 - tr], -1)], axis=-2)
    best = np.argmax(np.stack([tr, r11, r22, r33], -1), axis=-1)
    q = np.take_along_axis(candidates, best[..., None, None], axis=-2)[..., 0, :]
    return ref_canonical(ref_normalize(q))


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape and np.array_equal(a, b) and np.array_equal(np.signbit(a), np.signbit(b))


# half turns, the identity, quarter turns: ties of the trace and the diagonal, zeros in the quaternion
SPECIAL = np.array([np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1]),
                    rot.rot_z(np.pi / 2), rot.rot_x(np.pi), rot.rot_y(-np.pi / 2),
                    [[0.0, 1, 0], [1, 0, 0], [0, 0, -1]]])


@settings(max_examples=60, deadline=None)
@given(qs=st.lists(unit_quaternions, min_size=1, max_size=12), scale=st.sampled_from([1.0, 3.0, 1e-3]),
       t=st.floats(-0.5, 1.5))
def test_quaternion_functions_are_their_plain_formulations(qs, scale, t):
    q = np.asarray(qs, dtype=float) * scale
    R = ref_to_matrix(q)
    same(rot.quat_to_matrix(q), R)
    same(rot.quat_normalize(q), ref_normalize(q))
    same(rot.quat_canonical(q), ref_canonical(q))
    same(rot.quat_canonical(-q), ref_canonical(-q))
    same(rot.quat_multiply(q, q[::-1]), ref_multiply(q, q[::-1]))
    same(rot.matrix_to_quat(R), ref_matrix_to_quat(R))
    same(rot.matrix_to_quat(R.reshape(-1, 1, 3, 3)), ref_matrix_to_quat(R.reshape(-1, 1, 3, 3)))
    for one in q:
        same(rot.quat_to_matrix(one), ref_to_matrix(one))


def test_special_matrices_and_zero_components_are_their_plain_formulations():
    same(rot.matrix_to_quat(SPECIAL), ref_matrix_to_quat(SPECIAL))
    zeros = np.array([[0.0, 0, -1, 0], [0.0, -0.0, 0, 1], [0.0, 0, 0, 0], [-0.0, -1, 0, 0], [1.0, 0, 0, 0]])
    same(rot.quat_canonical(zeros), ref_canonical(zeros))
    empty = np.zeros((0, 3, 3))
    same(rot.matrix_to_quat(empty), ref_matrix_to_quat(empty))
