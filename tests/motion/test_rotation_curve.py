"""olp.motion.curves.RotationCurve is scipy's RotationSpline, bit for bit: on random keys (tiny,
ordinary and large turns between them, repeated keys, uneven times), inside and outside the keys'
times; and it is what SPLINE's slerp orientation runs on."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, RotationSpline

from olp.motion.curves import RotationCurve
from olp.motion.spline import SplinePath


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 9), scale=st.sampled_from([1e-6, 1e-4, 0.1, 1.0, 2.5]),
       repeat=st.booleans())
def test_rotation_curve_is_scipys_rotation_spline(seed, n, scale, repeat):
    rng = np.random.default_rng(seed)
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.05, 1.0, n - 1))])
    matrices = Rotation.from_rotvec(rng.normal(size=(n, 3)) * scale).as_matrix()
    if repeat:
        matrices[rng.integers(1, n)] = matrices[0]
    keys = Rotation.from_matrix(matrices)
    t = np.concatenate([np.linspace(times[0] - 0.1, times[-1] + 0.1, 41), times])
    ours, scipys = RotationCurve(times, keys), RotationSpline(times, keys)
    assert np.array_equal(ours(t), scipys(t).as_matrix())
    assert np.array_equal(ours.steps.magnitude(), (keys[:-1].inv() * keys[1:]).magnitude())


def test_rotation_curve_refuses_what_rotation_spline_refuses():
    keys = Rotation.from_rotvec([[0.0, 0, 0], [0, 0, 1], [0, 1, 0]])
    for times in ([0.0, 1.0, 1.0], [0.0, 2.0, 1.0], [0.0, 1.0]):
        with pytest.raises(ValueError):
            RotationCurve(times, keys)


def test_spline_path_orientation_runs_through_the_keys():
    poses = np.repeat(np.eye(4)[None], 4, axis=0)
    poses[:, :3, 3] = [[0, 0, 0], [0.1, 0.05, 0], [0.2, 0.0, 0.02], [0.3, 0.04, 0.0]]
    poses[:, :3, :3] = Rotation.from_rotvec([[0, 0, 0], [0.2, 0, 0], [0.2, 0.3, 0], [0, 0.3, 0.4]]).as_matrix()
    path = SplinePath(poses)
    at_keys = path.rotations(path.node_fractions)
    np.testing.assert_allclose(at_keys, poses[:, :3, :3], atol=1e-12)
    assert path.angle == pytest.approx(np.sum(np.linalg.norm(Rotation.from_matrix(
        np.swapaxes(poses[:-1, :3, :3], 1, 2) @ poses[1:, :3, :3]).as_rotvec(), axis=1)), abs=1e-12)
