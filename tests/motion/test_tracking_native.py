"""The compiled parts of planning against their numpy references: the track along one branch of the
batch IK's answers (native.kernel.follow_track against tracking._track: the same joints bit for bit,
the same problems; random answers with samples out of reach, branch changes, steps across the half
turn, and a library robot's path), the path check (batch.path_check: the measures within 1e-12, the
same problems) and the joined spline (native.kernel.joined_spline: curves._joined_spline's
coefficients bit for bit)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from olp.motion import tracking
from olp.robot import native
from olp.robot.library import load_robot

COMPILED = native.kernel
needs_kernel = pytest.mark.skipif(COMPILED is None, reason="the IK kernel is not built (or OLP_PURE_PYTHON=1)")


@lru_cache(maxsize=None)
def robot(name):
    return load_robot(name)


def compiled_track(r, sols, q_start):
    q = np.empty((len(sols), sols.shape[2]))
    b, lost, flip = COMPILED.follow_track(np.ascontiguousarray(sols), q_start, q)
    if b < 0:
        return tracking._out_of_reach(sols, q_start)
    return q, tracking._track_problems(r, sols, q, q_start, b, lost, flip)


def same(compiled, python):
    (q_c, p_c), (q_p, p_p) = compiled, python
    assert np.array_equal(q_c, q_p)
    assert [(i, k, type(e), e.message) for i, k, e in p_c] == [(i, k, type(e), e.message) for i, k, e in p_p]


@needs_kernel
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_follow_track_compiled_is_the_numpy_track(data):
    r = robot("kuka_kr6_r900_sixx")
    seed = data.draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    n = data.draw(st.integers(1, 40))
    # a smooth path per branch, steps of up to `spread` rad (across the half turn too), then wrapped
    spread = data.draw(st.sampled_from([0.01, 0.3, 2.0]))
    start = rng.uniform(-np.pi, np.pi, (8, 6))
    sols = tracking._wrap(start + np.cumsum(rng.uniform(-spread, spread, (n, 8, 6)), axis=0))
    out = rng.random((n, 8)) < data.draw(st.sampled_from([0.0, 0.05, 0.3]))
    if data.draw(st.booleans()):
        out[0] = True  # nothing reaches the start
    sols[out] = np.nan
    q_start = sols[0, data.draw(st.integers(0, 7))].copy()
    if np.isnan(q_start).any() or data.draw(st.booleans()):
        q_start = rng.uniform(-np.pi, np.pi, 6)
    same(compiled_track(r, sols, q_start), tracking._track(r, sols, q_start))


@needs_kernel
def test_follow_track_on_a_robot_path_is_the_numpy_track():
    r = robot("abb_irb120")
    q0 = np.radians([0, 20, 10, 0, 50, 0])
    # the flange turning about its axis past the joint limits and out of reach along z
    flange = np.repeat(r.fk_matrix(q0)[None], 60, axis=0)
    flange[:, 2, 3] += np.linspace(0.0, 0.6, 60)
    sols, _ = r.ik_batch(flange)
    same(compiled_track(r, sols, q0), tracking._track(r, sols, q0))
    assert tracking._track(r, sols, q0)[1]  # the path leaves the reach: a problem found


@needs_kernel
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_path_check_compiled_is_the_numpy_check(data):
    """batch.path_check's measures within 1e-12 of singularity_measures; _check's problems (the first
    singular sample, jump and joint beyond its limit) the same as with the numpy code."""
    from olp.robot import batch
    from olp.robot.library import robot_names

    r = robot(data.draw(st.sampled_from(robot_names())))
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    n = data.draw(st.integers(1, 30))
    spread = data.draw(st.sampled_from([0.01, 0.2]))
    q = np.clip(r.home + np.cumsum(rng.uniform(-spread, spread, (n, r.dof)), axis=0), r.lower - 0.05, r.upper + 0.05)
    if r.dof >= 6 and data.draw(st.booleans()):
        q[rng.integers(n), 4] = 0.0  # a wrist singularity
    rows, jump, limit = batch.path_check(r, q, 0.15)
    reference = batch.singularity_measures(r, q)
    for k, kind in enumerate(("wrist", "shoulder", "elbow")):
        np.testing.assert_allclose(rows[:, k], reference[kind], rtol=0, atol=1e-12)
    checks = tracking.PathChecks(max_step=data.draw(st.sampled_from([0.01, 0.15])))
    compiled = tracking._check(r, q, checks)
    native.kernel = None
    try:
        python = tracking._check(r, q, checks)
    finally:
        native.kernel = COMPILED
    assert [(i, k, type(e), e.message) for i, k, e in compiled] == [(i, k, type(e), e.message) for i, k, e in python]


@needs_kernel
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 40), d=st.sampled_from([1, 3, 6]),
       scale=st.sampled_from([1e-3, 1.0, 10.0]), knots=st.integers(0, 5))
def test_joined_spline_compiled_is_the_numpy_spline(seed, n, d, scale, knots):
    """native.kernel.joined_spline (gtsv's elimination with its row interchanges, the ends' slopes, the
    coefficients) gives curves._joined_spline's coefficients bit for bit."""
    from olp.motion import curves

    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(1e-3, 1.0, n)) * scale
    y = np.cumsum(rng.normal(size=(n, d)), axis=0)
    slopes = {int(j): rng.normal(size=d) for j in rng.choice(n, size=min(knots, n), replace=False)}
    compiled, python = curves.joined_spline(x, y, slopes), curves._joined_spline(x, y, slopes)
    assert np.array_equal(compiled.c, python.c) and np.array_equal(np.signbit(compiled.c), np.signbit(python.c))
    assert np.array_equal(compiled.x, python.x)
