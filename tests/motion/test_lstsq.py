"""olp.motion.base._lstsq (the joint rate of a Cartesian move's tangent) is np.linalg.lstsq bit for
bit, on square, rank-deficient and strided matrices (non-finite numbers take numpy's own path)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.motion.base import _lstsq


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.sampled_from([3, 6]), deficient=st.booleans())
def test_lstsq_is_numpys(seed, n, deficient):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(6, 6))
    if deficient:
        a[:, 0] = a[:, 1]
    a = a[:n, :n]  # a strided view, as the arm's block of a Jacobian
    b = rng.normal(size=n)
    assert np.array_equal(_lstsq(a, b), np.linalg.lstsq(a, b, rcond=None)[0])
