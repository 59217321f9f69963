"""The compiled rest-to-rest solve (olp/motion/_toppkernel.c) against toppra's seidel solver, which
stays the reference (olp.motion.topp.toppra_rest_to_rest): the same grid velocities bit for bit,
None where the path is not controllable, the same NaNs where the forward pass gives up; on random
splines, grids (2 and 3 points too) and limits, and on the chains of small programs."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.interpolate import PPoly

import olp.motion.timing as timing
import olp.motion.topp as topp
from olp.motion import plan_instructions
from olp.motion.errors import SpeedNotReachable
from olp.native import load
from olp.program import Circ, Lin, Ptp, JointTarget

from .conftest import nominal, offset_target

COMPILED = topp.kernel
needs_kernel = pytest.mark.skipif(COMPILED is None, reason="the topp kernel is not built (or OLP_PURE_PYTHON=1)")


def test_the_kernel_is_built_in_this_checkout(monkeypatch):
    monkeypatch.delenv("OLP_PURE_PYTHON", raising=False)
    assert load("olp.motion._toppkernel") is not None, "olp/motion/_toppkernel.c is not built: run scripts/bootstrap"
    monkeypatch.setenv("OLP_PURE_PYTHON", "1")
    assert load("olp.motion._toppkernel") is None


@needs_kernel
def test_the_kernels_tolerances_are_toppras():
    from toppra import constants

    assert (COMPILED.TINY, COMPILED.SMALL, COMPILED.MAX_TRIES) == (constants.TINY, constants.SMALL, constants.MAX_TRIES)


def same(compiled, reference) -> bool:
    """Equal to the bit (NaNs where NaNs, signs of zero too), or both None."""
    if compiled is None or reference is None:
        return compiled is None and reference is None
    return (compiled.shape == reference.shape and np.array_equal(compiled, reference, equal_nan=True)
            and np.array_equal(np.signbit(compiled), np.signbit(reference)))


# -- random chains -----------------------------------------------------------------------------

def random_chain(rng, dof, intervals, points, c_scale, x_scale, a_scale, tcp=1e9, x_edit=None, a_edit=None,
                 rate_scale=0.0, rate_d_scale=0.0):
    """A random cubic PPoly path (coefficients times c_scale), a grid of `points` points over it
    (fewer where two coincide) and toppra's limits at the grid points: speed bounds x_scale times
    [0, 1), acceleration limits a_scale times [0.01, 10), `tcp` the TCP row's (1e9: "no limit"),
    one speed bound set to x_edit and one acceleration limit to a_edit."""
    x = np.concatenate([[0.0], np.cumsum(rng.uniform(0.01, 2.0, intervals))])
    c = rng.normal(size=(4, intervals, dof)) * c_scale
    length = float(x[-1])
    grid = np.unique(np.concatenate([[0.0, length], rng.uniform(0.0, length, points - 2)]))
    n = len(grid)
    x_max = rng.uniform(0.0, 1.0, n) * x_scale
    if x_edit is not None:
        x_max[rng.integers(n)] = x_edit
    a_max = rng.uniform(0.01, 10.0, (n, dof + 1)) * a_scale
    a_max[:, dof] = tcp
    if a_edit is not None:
        a_max[rng.integers(n), rng.integers(dof + 1)] = a_edit
    p_rate = np.abs(rng.normal(size=n)) * rate_scale
    p_rate_d = rng.normal(size=n) * rate_d_scale
    path = SimpleNamespace(spline=PPoly.construct_fast(c, x), length=length)
    return path, grid, {"x_max": x_max, "a_max": a_max, "p_rate": p_rate, "p_rate_d": p_rate_d}


@st.composite
def chains(draw):
    """Hypothesis draws the sizes and magnitudes (and shrinks them), numpy the values from a drawn
    seed: speed bounds over many magnitudes with zeros, huge and negative values (not
    controllable), acceleration limits down to 1e-8 against strongly curved paths, zero and tiny
    limits (infinite and huge rows), grids of 2 and 3 points among them."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    return random_chain(
        rng, dof=draw(st.integers(1, 6)), intervals=draw(st.integers(1, 4)), points=draw(st.integers(2, 12)),
        c_scale=draw(st.sampled_from([0.0, 0.1, 1.0, 10.0, 1000.0])),
        x_scale=draw(st.sampled_from([1e-9, 1e-6, 1e-2, 1.0, 100.0, 1e6, 1e9])),
        a_scale=draw(st.sampled_from([1e-8, 1e-4, 1.0, 1e3])), tcp=draw(st.sampled_from([1e9, 1.0, 0.1])),
        x_edit=draw(st.sampled_from([None, 0.0, -1.0, -1e-12, 1e9, 2e8])),
        a_edit=draw(st.sampled_from([None, 0.0, 1e-300])),
        rate_scale=draw(st.sampled_from([0.0, 1.0, 1000.0])), rate_d_scale=draw(st.sampled_from([0.0, 1.0, 1000.0])))


def outcome(sd) -> str:
    return "not controllable" if sd is None else "gave up" if np.isnan(sd).any() else "done"


@needs_kernel
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(chains())
def test_the_compiled_solve_is_toppras_to_the_bit(chain):
    path, grid, limits = chain
    with np.errstate(all="ignore"):
        reference = topp.toppra_rest_to_rest(path, grid, limits, None)
        compiled = topp.compiled_rest_to_rest(path, grid, limits)
    assert compiled is not NotImplemented
    assert same(compiled, reference), (outcome(compiled), outcome(reference), compiled, reference)
    status, solved = topp._compiled(path, grid, limits)
    if status == topp.DONE:  # Parametrisation's u and times too
        with np.errstate(all="ignore"):
            numpy = topp.Parametrisation(grid, reference)
        assert same(solved[1, :-1], numpy.u) and same(solved[2], numpy.times)


@needs_kernel
def test_where_the_forward_pass_gives_up_or_the_path_is_not_controllable_as_toppra_does():
    """Acceleration limits of 1e-8 against a strongly curved path (rows of 1e11: toppra's absolute
    tolerances are coarse there) make toppra's forward pass give up now and then (about 1 chain in
    100), and some of them are not controllable: the same chains, the same NaNs, as toppra."""
    rng = np.random.default_rng(15)
    found: dict[str, int] = {}
    for _ in range(3000):
        path, grid, limits = random_chain(rng, dof=int(rng.integers(1, 7)), intervals=int(rng.integers(1, 5)),
                                          points=int(rng.integers(2, 13)), c_scale=1000.0, x_scale=1.0,
                                          a_scale=1e-8)
        with np.errstate(all="ignore"):
            compiled = topp.compiled_rest_to_rest(path, grid, limits)
            kind = outcome(compiled)
            if found.get(kind, 0) < 6:
                assert same(compiled, topp.toppra_rest_to_rest(path, grid, limits, None)), kind
                found[kind] = found.get(kind, 0) + 1
        if len(found) == 3 and min(found.values()) == 6:
            break
    assert found == {"done": 6, "not controllable": 6, "gave up": 6}, found


# -- s(t) ----------------------------------------------------------------------------------------


@st.composite
def parametrisations(draw):
    """A Parametrisation from random grid velocities (zeros among them: standstills inside, rest at
    the ends or not), slowed down or not, and points to evaluate it at: inside, outside, on the
    grid points and their times, NaN."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.integers(2, 20))
    grid = np.concatenate([[0.0], np.cumsum(rng.uniform(1e-3, 1.0, n - 1))])
    sd = rng.uniform(0.0, 2.0, n) * rng.choice([0.0, 1.0], n, p=[0.1, 0.9])
    if draw(st.booleans()):
        sd[0] = sd[-1] = 0.0
    sd[rng.integers(n - 1) + np.array([0, 1])] = rng.uniform(0.1, 1.0, 2)  # one interval that moves
    with np.errstate(all="ignore"):
        timed = topp.Parametrisation(grid, sd)
    timed.slow_down(draw(st.sampled_from([1.0, 1.0 + 1e-6, 1.37, 3.0])))
    finite = timed.times[np.isfinite(timed.times)]
    edges = np.concatenate([grid, finite * timed.scale, [-1.0, grid[-1] + 1.0, math.nan, 0.0, -0.0]])
    points = np.concatenate([rng.uniform(-0.1, 1.1, draw(st.integers(0, 40))) * grid[-1], edges])
    return timed, rng.permutation(points)


@needs_kernel
@settings(max_examples=120, deadline=None)
@given(parametrisations())
def test_the_compiled_evaluations_of_s_t_are_numpys_to_the_bit(case):
    timed, points = case
    with np.errstate(all="ignore"):
        compiled = timed.at(points), timed.rates_at(points), (timed.time_at(points),)
        topp.kernel = None
        try:
            numpy = timed.at(points), timed.rates_at(points), (timed.time_at(points),)
        finally:
            topp.kernel = COMPILED
    for name, ours, theirs in zip(("at", "rates_at", "time_at"), compiled, numpy):
        for k, (a, b) in enumerate(zip(ours, theirs)):
            assert same(a, b), (name, k, a, b)


@needs_kernel
def test_the_evaluations_keep_the_points_shape():
    path, grid, limits = _line(points=5)
    timed = topp.parametrise(path, grid, limits, None)
    s, sd, sdd = timed.at(np.full((2, 3), 0.2))
    assert s.shape == sd.shape == sdd.shape == (2, 3)
    assert timed.time_at(np.array([[0.5]])).shape == (1, 1)
    scalar = timed.rates_at(0.5)
    topp.kernel = None
    try:
        assert [type(v) for v in scalar] == [type(v) for v in timed.rates_at(0.5)]
        assert scalar == timed.rates_at(0.5)
    finally:
        topp.kernel = COMPILED


# -- grids and arrays ---------------------------------------------------------------------------


def _line(length=1.0, dof=2, points=3):
    """A straight path q(s) = s e / |e| with unit acceleration limits."""
    e = np.arange(1.0, dof + 1.0)
    e /= np.linalg.norm(e)
    c = np.zeros((4, 1, dof))
    c[2, 0] = e
    path = SimpleNamespace(spline=PPoly.construct_fast(c, np.array([0.0, length])), length=length)
    grid = np.linspace(0.0, length, points)
    limits = {"x_max": np.full(points, 4.0), "a_max": np.ones((points, dof + 1)),
              "p_rate": np.zeros(points), "p_rate_d": np.zeros(points)}
    return path, grid, limits


@needs_kernel
@pytest.mark.parametrize("points", [2, 3, 50])
def test_a_straight_line_rises_and_falls_as_toppra_says(points):
    path, grid, limits = _line(points=points)
    compiled = topp.compiled_rest_to_rest(path, grid, limits)
    assert same(compiled, topp.toppra_rest_to_rest(path, grid, limits, None))
    assert compiled[0] == 0.0 and compiled[-1] == 0.0 and (points == 2 or compiled[1:-1].min() > 0.0)


@needs_kernel
@pytest.mark.parametrize("grid", [[0.0, 0.5, 0.9], [0.1, 0.5, 1.0], [0.0, 0.6, 0.6, 1.0], [0.0, 0.7, 0.4, 1.0]])
def test_a_bad_grid_is_refused_as_before(grid, monkeypatch):
    path, _, limits = _line(points=len(grid))
    with pytest.raises(ValueError, match="grid must rise strictly"):
        topp.parametrise(path, grid, limits, None)
    monkeypatch.setattr(topp, "kernel", None)
    with pytest.raises(ValueError, match="grid must rise strictly"):
        topp.parametrise(path, grid, limits, None)


@needs_kernel
def test_a_grid_with_nan_passes_the_grid_check_and_fails_as_toppra_does():
    path, _, limits = _line(points=3)
    grid = np.array([0.0, math.nan, 1.0])
    with np.errstate(all="ignore"):
        assert same(topp.compiled_rest_to_rest(path, grid, limits), topp.toppra_rest_to_rest(path, grid, limits, None))


@needs_kernel
def test_arrays_the_kernel_does_not_take_go_to_toppra(monkeypatch):
    path, grid, limits = _line(points=5)
    strided = dict(limits, a_max=np.ones((5, 6))[:, ::2])  # not C-contiguous
    assert topp.compiled_rest_to_rest(path, grid, strided) is NotImplemented
    reference = topp.toppra_rest_to_rest(path, grid, limits, None)
    assert same(topp.parametrise(path, grid, strided, None).sd, reference)
    monkeypatch.setattr(topp, "kernel", None)
    assert topp.compiled_rest_to_rest(path, grid, limits) is NotImplemented
    assert same(topp.parametrise(path, grid, limits, None).sd, reference)


@needs_kernel
def test_a_path_that_is_not_controllable_is_refused_both_ways(monkeypatch):
    path, grid, limits = _line(points=4)
    limits["x_max"][2] = -1.0
    assert topp.compiled_rest_to_rest(path, grid, limits) is None
    with pytest.raises(SpeedNotReachable):
        topp.parametrise(path, grid, limits, None)
    monkeypatch.setattr(topp, "kernel", None)
    with pytest.raises(SpeedNotReachable):
        topp.parametrise(path, grid, limits, None)


# -- planned chains -----------------------------------------------------------------------------


@needs_kernel
def test_planning_gives_the_same_trajectory_with_and_without_the_kernel(kr6, monkeypatch):
    compared = []
    ours = topp.parametrise

    def both(path, grid, limits, robot):
        g = np.array(grid, dtype=float)
        compared.append(same(topp.compiled_rest_to_rest(path, g, limits), topp.toppra_rest_to_rest(path, g, limits, robot)))
        return ours(path, grid, limits, robot)

    q = nominal("kuka_kr6_r900_sixx")
    moves = [Lin(offset_target(kr6, q, dx=0.1), speed=0.3, zone=0.02),
             Circ(offset_target(kr6, q, dx=0.15, dy=0.05), offset_target(kr6, q, dx=0.1, dy=0.1),
                  speed=0.2, zone=0.01),
             Ptp(JointTarget(tuple(q + 0.2)), zone_fraction=0.5),
             Lin(offset_target(kr6, q, dy=0.1, dz=-0.05), speed=0.5)]
    monkeypatch.setattr(timing, "parametrise", both)
    compiled = plan_instructions(kr6, moves, start=q)
    monkeypatch.setattr(timing, "parametrise", ours)
    monkeypatch.setattr(topp, "kernel", None)
    reference = plan_instructions(kr6, moves, start=q)
    assert compared and all(compared)
    for name in ("t", "q", "qd", "qdd"):
        assert np.array_equal(getattr(compiled, name), getattr(reference, name)), name
