"""The chain path's own evaluation gives what it replaces, in the same process to the bit: the
spline's derivatives (ChainPath.derivatives, at_samples) are scipy PPoly's, gradient is
np.gradient's, the row reductions of olp.motion.rows are numpy's; and a planned chain is the
same whichever is used."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.interpolate import PPoly

from olp.motion import chainpath, plan_instructions
from olp.motion.rows import row_max, row_min, row_norms
from olp.program import Circ, Lin, Ptp

from .conftest import nominal, offset_target

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


class _Path:
    """The parts of a ChainPath that its evaluation reads: the samples s and the spline on them."""

    derivatives = chainpath.ChainPath.derivatives
    at_samples = chainpath.ChainPath.at_samples
    sample_of = chainpath.ChainPath.sample_of

    def __init__(self, spline: PPoly) -> None:
        self.spline, self.s = spline, spline.x
        self._c, self._c_by_axis, self._at_samples = spline.c, None, {}


@st.composite
def splines(draw):
    k = draw(st.integers(2, 5))  # polynomial order (cubic: 4)
    steps = draw(arrays(float, draw(st.integers(1, 12)), elements=st.floats(1e-4, 2.0)))
    x = np.concatenate([[0.0], np.cumsum(steps)])
    d = draw(st.integers(1, 7))
    c = draw(arrays(float, (k, len(x) - 1, d), elements=finite))
    return PPoly.construct_fast(c, x)


@settings(max_examples=60, deadline=None)
@given(splines(), st.lists(st.floats(-0.5, 1.5), min_size=1, max_size=30))
def test_derivatives_are_scipys(spline, where):
    path = _Path(spline)
    s = np.concatenate([np.asarray(where) * spline.x[-1], spline.x])  # between, beyond and at the knots
    orders = (0, 1, 2, 3)
    for nu, (mine, by_axis) in enumerate(zip(path.derivatives(s, orders), path.derivatives(s, orders, by_axis=True))):
        np.testing.assert_array_equal(mine, spline(s, nu))
        np.testing.assert_array_equal(by_axis, spline(s, nu).T)
        np.testing.assert_array_equal(path.at_samples(nu), spline(spline.x, nu))


@settings(max_examples=60, deadline=None)
@given(arrays(float, st.integers(3, 40), elements=finite), st.data())
def test_gradient_is_numpys(f, data):
    steps = data.draw(st.one_of(st.just(np.full(len(f) - 1, 0.25)),
                                arrays(float, len(f) - 1, elements=st.floats(1e-3, 10.0))))
    x = np.concatenate([[0.0], np.cumsum(steps)])
    np.testing.assert_array_equal(chainpath.gradient(f, x), np.gradient(f, x))


@settings(max_examples=60, deadline=None)
@given(arrays(float, st.tuples(st.integers(1, 30), st.integers(1, 10)),
              elements=st.one_of(finite, st.floats(-1e-200, 1e-200), st.just(np.nan))))
def test_row_reductions_are_numpys(x):
    with np.errstate(invalid="ignore"):
        np.testing.assert_array_equal(row_norms(x), np.linalg.norm(x, axis=1))
        np.testing.assert_array_equal(row_max(x), x.max(axis=1))
        np.testing.assert_array_equal(row_min(x), x.min(axis=1))


def test_a_blended_chain_is_the_same_with_scipys_evaluation(kr6, monkeypatch):
    """The planned trajectory of a blended program, with the path evaluated here and by scipy
    (ChainPath.derivatives and at_samples replaced by calls of the spline)."""
    q = nominal("kuka_kr6_r900_sixx")
    moves = [Lin(offset_target(kr6, q, dx=0.1), speed=0.3, zone=0.02),
             Circ(offset_target(kr6, q, dx=0.15, dy=0.05), offset_target(kr6, q, dx=0.1, dy=0.1), speed=0.2,
                  zone=0.01),
             Ptp(offset_target(kr6, q, dy=0.1, dz=-0.05), zone_fraction=0.5),
             Lin(offset_target(kr6, q, dz=0.05), speed=0.5)]
    ours = plan_instructions(kr6, moves, start=q)

    def derivatives(self, s, orders, sample=None, by_axis=False):
        out = [self.spline(np.asarray(s, dtype=float), nu) for nu in orders]
        return [v.T for v in out] if by_axis else out

    monkeypatch.setattr(chainpath.ChainPath, "derivatives", derivatives)
    monkeypatch.setattr(chainpath.ChainPath, "at_samples", lambda self, nu: self.spline(self.s, nu))
    theirs = plan_instructions(kr6, moves, start=q)
    for name in ("t", "q", "qd", "qdd"):
        np.testing.assert_array_equal(getattr(ours, name), getattr(theirs, name))
