"""matrix_to_quat of one matrix (its float path) gives the batch's numbers bit for bit, also where
the largest of the trace and the diagonal is tied (half turns, the identity)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings

from olp.geometry.rotations import matrix_to_quat, quat_to_matrix

from .strategies import unit_quaternions


@settings(max_examples=200, deadline=None)
@given(q=unit_quaternions)
def test_one_matrix_is_the_batch(q):
    R = quat_to_matrix(np.asarray(q, dtype=float))
    assert matrix_to_quat(R).tolist() == matrix_to_quat(R[None])[0].tolist()


def test_ties_pick_as_the_batch():
    for R in (np.eye(3), np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0]),
              np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])):
        assert matrix_to_quat(R).tolist() == matrix_to_quat(R[None])[0].tolist()
