"""Curves through supporting points (lecture 10.3.4-10.3.7): cubic Hermite segments, the C2 cubic
spline, and cubic Bezier (Bernstein) segments with the supporting-point factor tau.

Pure geometry in any dimension; `olp.motion.spline` turns a curve into a TCP path.
"""

from __future__ import annotations

from math import comb

import numpy as np
from scipy.interpolate import CubicSpline, PPoly
from scipy.linalg import LinAlgError
from scipy.linalg.lapack import dgtsv

from olp.robot import native


def hermite_coefficients(p_start, p_target, v_start, v_target, t_e: float):
    """Lecture 10.3.5: p(t) = a3 t^3 + a2 t^2 + a1 t + a0 from the end points and velocities."""
    p0, p1 = np.asarray(p_start, float), np.asarray(p_target, float)
    v0, v1 = np.asarray(v_start, float), np.asarray(v_target, float)
    a0, a1 = p0, v0
    a2 = 3.0 / t_e**2 * (p1 - p0) - (v1 + 2.0 * v0) / t_e
    a3 = -2.0 / t_e**3 * (p1 - p0) + (v1 + v0) / t_e**2
    return a0, a1, a2, a3


def hermite_segments(points, velocities, t_e: float = 1.0) -> list[tuple[np.ndarray, ...]]:
    """Coefficients (a0, a1, a2, a3) of the segments between consecutive points."""
    p, v = np.asarray(points, float), np.asarray(velocities, float)
    return [hermite_coefficients(p[k], p[k + 1], v[k], v[k + 1], t_e) for k in range(len(p) - 1)]


class CubicCurve:
    """The C2 cubic spline through the points, knots at the cumulative chord lengths.

    'natural': zero second derivative at both ends; 'clamped': given end tangents (default: the
    unit directions of the first and last chords, so the parameter runs at unit speed there).
    """

    def __init__(self, points, kind: str = "natural", start_tangent=None, end_tangent=None) -> None:
        p = np.asarray(points, dtype=float)
        chords = np.linalg.norm(np.diff(p, axis=0), axis=1)
        self.knots = np.concatenate([[0.0], np.cumsum(chords)])
        if kind == "natural":
            bc = "natural"
        elif kind == "clamped":
            d0 = (p[1] - p[0]) / chords[0] if start_tangent is None else np.asarray(start_tangent, float)
            d1 = (p[-1] - p[-2]) / chords[-1] if end_tangent is None else np.asarray(end_tangent, float)
            bc = ((1, d0), (1, d1))
        else:
            raise ValueError(f"cubic spline kind must be 'natural' or 'clamped', not {kind!r}")
        self._spline = CubicSpline(self.knots, p, axis=0, bc_type=bc)
        self.t_end = float(self.knots[-1])

    @property
    def node_params(self) -> np.ndarray:
        return self.knots

    def __call__(self, t, order: int = 0) -> np.ndarray:
        return self._spline(t, order)


def bezier_controls(points, tau: float = 1.0) -> np.ndarray:
    """Control points (n, 4, d) of the cubic Bezier segments through the points (lecture 10.3.7).

    At an inner supporting point P_i the tangent is the chord of its neighbours,
    m_i = (P_{i+1} - P_{i-1}) / 2. The segment arriving there gets P2 = P_i - m_i / 3; the segment
    leaving extends that handle by the factor tau: P1 = P_i + tau (P_i - P2_before). tau = 1
    joins the segments C1 (the Catmull-Rom spline); other values keep the tangent direction
    only. The ends have no neighbour: their handles run along the first and last chord, a third of
    it times tau (the lecture's end rule P1 = P0 + tau (P3 - P0), scaled so tau = 1 starts evenly).
    """
    p = np.asarray(points, dtype=float)
    n = len(p) - 1
    if n < 1:
        raise ValueError("a Bezier spline needs at least two points")
    ctrl = np.zeros((n, 4, p.shape[1]))
    ctrl[:, 0], ctrl[:, 3] = p[:-1], p[1:]
    ctrl[0, 1] = p[0] + tau * (p[1] - p[0]) / 3.0
    ctrl[-1, 2] = p[-1] - tau * (p[-1] - p[-2]) / 3.0
    for i in range(1, n):
        incoming = p[i] - (p[i + 1] - p[i - 1]) / 6.0
        ctrl[i - 1, 2] = incoming
        ctrl[i, 1] = p[i] + tau * (p[i] - incoming)
    return ctrl


def bernstein(t, n: int = 3) -> np.ndarray:
    """B_i^n(t) = C(n, i) (1 - t)^(n - i) t^i for i = 0..n; shape (..., n + 1)."""
    t = np.asarray(t, dtype=float)[..., None]
    i = np.arange(n + 1)
    return np.array([comb(n, k) for k in i]) * (1.0 - t) ** (n - i) * t**i


class BezierCurve:
    """Cubic Bezier segments; parameter t in [0, n], segment k for t in [k, k + 1]."""

    def __init__(self, points, tau: float = 1.0) -> None:
        self.controls = bezier_controls(points, tau)
        self.t_end = float(len(self.controls))

    @property
    def node_params(self) -> np.ndarray:
        return np.arange(len(self.controls) + 1, dtype=float)

    def __call__(self, t, order: int = 0) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        k = np.clip(np.floor(t).astype(int), 0, len(self.controls) - 1)
        local = t - k
        c = self.controls[k]  # (N, 4, d)
        if order == 0:
            return np.einsum("ni,nid->nd", bernstein(local), c)
        if order == 1:  # derivative of a cubic Bezier: a quadratic one on the control differences
            return 3.0 * np.einsum("ni,nid->nd", bernstein(local, 2), np.diff(c, axis=1))
        raise ValueError("order must be 0 or 1")


def arc_length_table(curve, per_segment: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """(parameters, cumulative chord length) on a dense grid, for reparametrising by arc length."""
    nodes = curve.node_params
    t = np.concatenate([np.linspace(a, b, per_segment, endpoint=False) for a, b in zip(nodes[:-1], nodes[1:])]
                       + [[nodes[-1]]])
    pts = curve(t)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    return t, s


def joined_spline(x, y, slopes: dict[int, np.ndarray]) -> PPoly:
    """Cubic spline through (x, y) (y: (N, d)), C2 except at the knots whose slope is given.

    Knots in `slopes` are clamped to that slope (the spline is C1 there); between them it is the
    C2 spline, and where no slope is given at an end it is estimated from three samples. One
    tridiagonal solve for all pieces and dimensions (Hermite form: the unknowns are the slopes).
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = len(x)
    kernel = native.kernel
    if kernel is not None and y.ndim == 2 and n >= 2 and len(y) == n:  # the same numbers, compiled
        c = np.empty((4, n - 1, y.shape[1]))
        given = np.array([np.asarray(v, dtype=float) for v in slopes.values()]).reshape(len(slopes), y.shape[1])
        if kernel.joined_spline(np.ascontiguousarray(x), np.ascontiguousarray(y), np.array(list(slopes), dtype=float),
                                np.ascontiguousarray(given), c):
            raise LinAlgError("singular matrix")
        return PPoly.construct_fast(c, x)
    return _joined_spline(x, y, slopes)


def _joined_spline(x, y, slopes) -> PPoly:
    """joined_spline in numpy: the reference of the compiled one (native.kernel.joined_spline)."""
    n = len(x)
    h = np.diff(x)
    delta = np.diff(y, axis=0) / h[:, None]
    fixed = dict(slopes)
    for j in (0, n - 1):
        if j not in fixed:
            fixed[j] = _end_slope(x, y, j)
    ab = np.zeros((3, n))  # banded: upper, diagonal, lower
    rhs = np.zeros_like(y)
    inner = np.arange(1, n - 1)
    ab[1, inner] = 2.0 * (h[:-1] + h[1:])
    ab[0, inner + 1] = h[:-1]  # coefficient of m_{i+1} in row i
    ab[2, inner - 1] = h[1:]  # coefficient of m_{i-1} in row i
    rhs[inner] = 3.0 * (h[1:, None] * delta[:-1] + h[:-1, None] * delta[1:])
    for j, m in fixed.items():  # a given slope: the row becomes m_j = slope
        ab[1, j] = 1.0
        if j + 1 < n:
            ab[0, j + 1] = 0.0
        if j - 1 >= 0:
            ab[2, j - 1] = 0.0
        rhs[j] = m
    m = _tridiagonal(ab, rhs) if n > 2 else np.array([fixed[0], fixed[n - 1]])
    c = np.empty((4, n - 1, y.shape[1]))
    hh = h[:, None]
    c[0] = (m[:-1] + m[1:] - 2.0 * delta) / hh**2
    c[1] = (3.0 * delta - 2.0 * m[:-1] - m[1:]) / hh
    c[2] = m[:-1]
    c[3] = y[:-1]
    return PPoly.construct_fast(c, x)  # (x rises strictly: the checks of PPoly() cost more than the spline)


def _tridiagonal(ab, rhs) -> np.ndarray:
    """scipy.linalg.solve_banded((1, 1), ab, rhs) without its checks: the LAPACK routine it calls
    for one band either side (gtsv), on the same diagonals, so the same numbers."""
    *_, m, info = dgtsv(ab[2, :-1], ab[1], ab[0, 1:], rhs)
    if info > 0:
        raise LinAlgError("singular matrix")
    return m


def _end_slope(x, y, j: int) -> np.ndarray:
    """Slope at an end sample from it and its two neighbours (second order, uneven spacing)."""
    if len(x) == 2:
        return (y[1] - y[0]) / (x[1] - x[0])
    k = (0, 1, 2) if j == 0 else (j, j - 1, j - 2)
    h1, h2 = x[k[1]] - x[k[0]], x[k[2]] - x[k[1]]
    return (-(2 * h1 + h2) / (h1 * (h1 + h2)) * y[k[0]] + (h1 + h2) / (h1 * h2) * y[k[1]]
            - h1 / (h2 * (h1 + h2)) * y[k[2]])


class RotationCurve:
    """scipy's RotationSpline (rotations through keys at increasing times with a continuous angular
    rate and acceleration: on each interval the rotation vector from its first key is a cubic) with
    the same numbers bit for bit, built in a fraction of its time. The curve is N. Mayorov's
    ("Smooth attitude interpolation", 2019, the method RotationSpline implements): the rates at
    the ends are the end intervals' mean rates; those at the inner keys solve the block-tridiagonal
    system for a continuous angular acceleration, whose term quadratic in the rates is iterated
    (at most MAX_ITER solves, until a step is below TOL (1 + |rate|)). The same operations as
    RotationSpline's, but what does not change between the iterations (the band matrix, its LU
    factors, the rotation-angle factors) is made once, cross products without np.cross's
    wrappers; `rotations` is a scipy Rotation of the keys (its composition stays scipy's)."""

    MAX_ITER = 10
    TOL = 1e-9

    def __init__(self, times, rotations) -> None:
        times = np.asarray(times, dtype=float)
        dt = np.diff(times)
        if times.ndim != 1 or len(times) < 2 or len(rotations) != len(times) or np.any(dt <= 0):
            raise ValueError("a rotation curve needs n >= 2 strictly increasing times and n rotations")
        self.steps = rotations[:-1].inv() * rotations[1:]  # from each key to the next
        rotvecs = self.steps.as_rotvec()
        rates = rotvecs / dt[:, None]
        if len(rotations) == 2:
            rotvecs_dot = rates
        else:
            rates, rotvecs_dot = self._inner_rates(dt, rates, rotvecs)
        dt = dt[:, None]
        coeff = np.empty((4, len(times) - 1, 3))
        coeff[0] = (-2 * rotvecs + dt * rates + dt * rotvecs_dot) / dt ** 3
        coeff[1] = (3 * rotvecs - 2 * dt * rates - dt * rotvecs_dot) / dt ** 2
        coeff[2] = rates
        coeff[3] = 0
        self.times, self.rotations, self.rotvecs = times, rotations, rotvecs
        self._interpolator = PPoly.construct_fast(coeff, times)

    def _inner_rates(self, dt, rates, rotvecs):
        first = rates[0].copy()
        norm = np.linalg.norm(rotvecs, axis=1)
        big = norm > 1e-4
        safe = np.where(big, norm, 1.0)  # the factors' closed forms where the angle is not tiny, else their series
        skew = _skew(rotvecs)
        skew2 = np.matmul(skew, skew)
        k = np.where(big, (1 - 0.5 * safe / np.tan(0.5 * safe)) / safe**2, 1/12 + 1/720 * norm**2)
        to_dot = np.empty((len(rotvecs), 3, 3))  # angular rate -> rotation-vector rate
        to_dot[:] = np.identity(3)
        to_dot[:] += 0.5 * skew
        to_dot[:] += k[:, None, None] * skew2
        k1 = np.where(big, (1 - np.cos(safe)) / safe ** 2, 0.5 - norm ** 2 / 24)
        k2 = np.where(big, (safe - np.sin(safe)) / safe ** 3, 1 / 6 - norm ** 2 / 120)
        to_rate = np.empty((len(rotvecs), 3, 3))  # its inverse
        to_rate[:] = np.identity(3)
        to_rate[:] -= k1[:, None, None] * skew
        to_rate[:] += k2[:, None, None] * skew2
        band = _block_band(2 * to_rate[1:-1] / dt[1:-1, None, None], 2 * to_dot[1:-1] / dt[1:-1, None, None],
                           4 * (1 / dt[:-1] + 1 / dt[1:]))
        b0 = 6 * (rotvecs[:-1] * dt[:-1, None] ** -2 + rotvecs[1:] * dt[1:, None] ** -2)
        b0[0] -= 2 / dt[0] * to_rate[0].dot(first)
        b0[-1] -= 2 / dt[-1] * to_dot[-1].dot(rates[-1])
        solve = _band_solver(band)
        # the quadratic term's factors (they depend on the keys only) and its cross products' columns
        r, nm, sm, bg = rotvecs[:-1], norm[:-1], safe[:-1], big[:-1]
        q1 = np.where(bg, (-sm * np.sin(sm) - 2 * (np.cos(sm) - 1)) / sm ** 4, 1/12 - nm ** 2 / 180)[:, None]
        q2 = np.where(bg, (-2 * sm + 3 * np.sin(sm) - sm * np.cos(sm)) / sm ** 5, -1/60 + nm ** 2 / 12604)[:, None]
        q3 = np.where(bg, (sm - np.sin(sm)) / sm ** 3, 1/6 - nm ** 2 / 120)[:, None]
        nxt, prv = _NEXT, _PREV  # the columns (1, 2, 0) and (2, 0, 1): a x b = a[nxt] b[prv] - a[prv] b[nxt]
        r_a, r_b = r[:, nxt], r[:, prv]
        for _ in range(self.MAX_ITER):
            rotvecs_dot = np.einsum("ijk,ik->ij", to_dot, rates)
            v = rotvecs_dot[:-1]
            cp = r_a * v[:, prv] - r_b * v[:, nxt]  # r x v, as np.cross computes it
            ccp = r_a * cp[:, prv] - r_b * cp[:, nxt]  # r x cp
            dccp = v[:, nxt] * cp[:, prv] - v[:, prv] * cp[:, nxt]  # v x cp
            dp = np.add.reduce(r * v, axis=1)[:, None]
            new = solve((b0 - (dp * (q1 * cp + q2 * ccp) + q3 * dccp)).ravel()).reshape((-1, 3))
            delta = np.abs(new - rates[:-1])
            rates[:-1] = new
            if (delta < self.TOL * (1 + np.abs(new))).all():
                break
        rotvecs_dot = np.einsum("ijk,ik->ij", to_dot, rates)
        return np.vstack((first, rates[:-1])), rotvecs_dot

    def __call__(self, t) -> np.ndarray:
        """Rotation matrices (N, 3, 3) at times t (N,): the rotation of the interval's first key
        followed by the interpolated rotation vector (the end intervals continued outside)."""
        from scipy.spatial.transform import Rotation

        t = np.atleast_1d(np.asarray(t, dtype=float))
        rotvecs = self._interpolator(t)
        index = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        return (self.rotations[index] * Rotation.from_rotvec(rotvecs)).as_matrix()


_NEXT, _PREV = np.array([1, 2, 0]), np.array([2, 0, 1])


def _skew(x: np.ndarray) -> np.ndarray:
    """[x]x of vectors (N, 3): (N, 3, 3)."""
    out = np.zeros((len(x), 3, 3))
    out[:, 0, 1], out[:, 0, 2], out[:, 1, 2] = -x[:, 2], x[:, 1], -x[:, 0]
    out[:, 1, 0], out[:, 2, 0], out[:, 2, 1] = x[:, 2], -x[:, 1], x[:, 0]
    return out


def _block_band(lower, upper, diagonal) -> np.ndarray:
    """The block-tridiagonal matrix with 3x3 blocks `lower` (below the diagonal), `upper` and
    diagonal * I in LAPACK's band storage for five sub- and superdiagonals (11, 3 m)."""
    m = len(diagonal)
    band = np.zeros((11, 3 * m))
    i, j = np.meshgrid(np.arange(3), np.arange(3), indexing="ij")
    for k in range(m - 1):  # block (k + 1, k) below, (k, k + 1) above: a[i, j] sits at band[5 + i - j, j]
        band[5 + (3 * (k + 1) + i) - (3 * k + j), 3 * k + j] = lower[k]
        band[5 + (3 * k + i) - (3 * (k + 1) + j), 3 * (k + 1) + j] = upper[k]
    band[5] = np.repeat(diagonal, 3)
    return band


def _band_solver(band: np.ndarray):
    """x = solve_banded((5, 5), band, b), factored once: LAPACK's gbsv is gbtrf then gbtrs, so the
    same numbers as solving anew each time."""
    from scipy.linalg.lapack import dgbtrf, dgbtrs

    work = np.zeros((16, band.shape[1]))
    work[5:] = band
    lu, piv, info = dgbtrf(work, 5, 5)
    if info > 0:
        raise LinAlgError("singular matrix")
    return lambda b: dgbtrs(lu, 5, 5, b, piv)[0]
