"""Hypothesis strategies shared by the geometry tests."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

PI = np.pi
HALF_PI = np.pi / 2

# Angles a rotation library gets wrong first: zero, quarter and half turns, and values a hair
# away from them.
_SPECIAL = [0.0, 1e-10, -1e-10, HALF_PI, -HALF_PI, PI, -PI, PI - 1e-10, -PI + 1e-10]

angles = st.one_of(st.sampled_from(_SPECIAL), st.floats(-PI, PI))

# Pitch / B: exact gimbal lock, within 1e-10 of it, and anything in between.
_lock_offsets = st.one_of(st.just(0.0), st.floats(-1e-10, 1e-10), st.floats(-1e-6, 1e-6))
pitches = st.one_of(
    st.sampled_from([0.0, HALF_PI, -HALF_PI]),
    st.tuples(st.sampled_from([HALF_PI, -HALF_PI]), _lock_offsets).map(sum),
    st.floats(-HALF_PI, HALF_PI),
)

# Euler beta: locks at 0 and pi.
betas = st.one_of(
    st.sampled_from([0.0, PI, HALF_PI]),
    st.tuples(st.sampled_from([0.0, PI]), _lock_offsets).map(lambda t: abs(t[0] + t[1])),
    st.floats(0.0, PI),
)


def _normalise(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


_components = st.floats(-1.0, 1.0, allow_nan=False)

_r = np.sqrt(0.5)
_SPECIAL_QUATERNIONS = [
    (1.0, 0.0, 0.0, 0.0),
    (0.0, 1.0, 0.0, 0.0),  # half turns: w = 0, Shepperd's x, y, z branches
    (0.0, 0.0, 1.0, 0.0),
    (0.0, 0.0, 0.0, 1.0),
    (0.0, _r, -_r, 0.0),
    (_r, 0.0, _r, 0.0),  # quarter turn about y: RPY / ABC gimbal lock
    (_r, 0.0, -_r, 0.0),
    (1e-9, 1.0, 0.0, 0.0),  # just short of a half turn
]

unit_quaternions = st.one_of(
    st.sampled_from(_SPECIAL_QUATERNIONS).map(_normalise),
    st.tuples(_components, _components, _components, _components)
    .filter(lambda v: np.linalg.norm(v) > 1e-3)
    .map(_normalise),
)

unit_vectors = (
    st.tuples(_components, _components, _components)
    .filter(lambda v: np.linalg.norm(v) > 1e-3)
    .map(_normalise)
)

coordinates = st.floats(-2.0, 2.0, allow_nan=False)
points = st.tuples(coordinates, coordinates, coordinates).map(np.array)
