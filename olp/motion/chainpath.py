"""A chain of pieces (moves and blends) as one joint path q(s) for timing, s the arc length in
joint space: unit speed keeps toppra well conditioned, and the path is C1 through the blends.

`ChainPath` joins the samples and carries each sample's limits; `make_grid` places toppra's grid
points (evenly, where the path turns, on the ramps at both ends); `Checks` evaluates the path
between them, where the discretisation can let a limit slip; `grid_limits` turns the sample
limits into the bounds toppra gets at its grid points.

The path is evaluated here by `ChainPath.derivatives` (several derivative orders from one interval
search) and `ChainPath.at_samples` (the derivatives at the samples, read off the coefficients):
the same arithmetic as scipy's PPoly evaluation, so the same numbers as `path.spline(s, nu)`,
which toppra is given.
"""

from __future__ import annotations

import math

import numpy as np

from olp.motion.blending import Piece
from olp.motion.curves import joined_spline
from olp.motion.rows import row_max, row_min, row_norms
from olp.robot.batch import tcp_jacobian

GRID_PER_CHAIN = 40  # grid intervals over a chain, at least ...
GRID_PER_PIECE = 4  # ... this many per piece (blends are short and curved)
GRID_TURN = 0.1  # rad of joint-path direction change between grid points, at most
CHECKS_PER_INTERVAL = 6
BIG = 1e9  # stands for "no limit" inside toppra
TOLERANCE = 2e-3  # relative overshoot between grid points that is left as it is
RESCALE = 0.01  # up to this overshoot the chain is slowed down uniformly, beyond it re-solved
_FRACTIONS = np.linspace(0.0, 1.0, CHECKS_PER_INTERVAL, endpoint=False)  # check points in a grid interval
_RAMP = np.arange(8.0)  # grid points on each ramp (np.linspace(0, ramp, 8))


def piece_limits(robot, pieces, override) -> np.ndarray:
    """Per piece, the limits of its samples: joint velocities (n), accelerations (n), TCP speed,
    rotation speed, path acceleration, joint jerks (n; scaled like the accelerations, as the
    jerk-limited PTP does)."""
    n = robot.dof
    jerk_limits = robot.jerk_limits if len(robot.jerk_limits) == n else np.full(n, math.inf)
    jv, ja, speed, turn, acc = np.array([(p.limits.joint_velocity, p.limits.joint_acceleration, p.limits.tcp_speed,
                                          p.limits.orientation_speed, p.limits.tcp_acceleration) for p in pieces],
                                        dtype=float).T
    cartesian = np.array([p.cartesian for p in pieces])
    rows = np.empty((len(pieces), 3 * n + 3))
    rows[:, :n] = robot.velocity_limits * jv[:, None] * override
    rows[:, n:2 * n] = robot.acceleration_limits * ja[:, None] * override**2
    rows[:, 2 * n + 3:] = jerk_limits * ja[:, None] * override**3
    rows[:, 2 * n] = np.where(cartesian, speed * override, math.inf)
    rows[:, 2 * n + 1] = np.where(cartesian, turn * override, math.inf)
    rows[:, 2 * n + 2] = np.where(cartesian, acc * override**2, math.inf)
    return rows


def spline_terms(c: np.ndarray, z: np.ndarray, orders) -> list[np.ndarray]:
    """Derivatives `orders` of the polynomials with coefficients c (k arrays or floats; highest
    power first) at the offsets z from their breakpoints (z broadcast against c[0]), term by term
    as scipy's PPoly evaluation sums them (c * z^p * p!/(p - nu)!, the powers built up by
    multiplication, from 0): the same numbers."""
    k = len(c)
    powers = [None, z]  # z^0 (a factor 1, left out), z^1, ...
    for _ in range(2, k):
        powers.append(powers[-1] * powers[1])
    out = []
    for nu in orders:
        res = 0.0 if nu < k else np.zeros_like(c[0])
        for p in range(nu, k):
            term = c[k - 1 - p] if p == nu else c[k - 1 - p] * powers[p - nu]
            factor = math.perm(p, nu)
            res = res + (term * float(factor) if factor != 1 else term)
        out.append(res)
    return out


class ChainPath:
    """The chain's samples joined into one joint path over its joint-space arc length s."""

    def __init__(self, robot, pieces: list[Piece], override: float) -> None:
        q = np.concatenate([p.q for p in pieces])
        sizes = [len(p.q) for p in pieces]  # (none is empty)
        piece_id = np.repeat(np.arange(len(pieces)), sizes)
        step = row_norms(np.diff(q, axis=0))
        keep = step > 1e-9
        first = np.cumsum([0] + sizes)[:-1]
        # the pieces' own unit tangents where they are exact: blend ends (on the moves) and chain ends
        slopes = {}
        for k, p in enumerate(pieces):
            for j, t in zip((first[k], first[k] + len(p.q) - 1), p.tangents):
                if t is not None:
                    slopes[int(j)] = t
        starts = first
        if not keep.all():
            keep = np.concatenate([[True], keep])
            at = np.cumsum(keep) - 1  # index of each kept sample among the kept ones
            slopes = {int(at[j]): t for j, t in slopes.items() if keep[j]}
            q, piece_id = q[keep], piece_id[keep]
            step = row_norms(np.diff(q, axis=0))
            starts = np.concatenate([[0], np.flatnonzero(np.diff(piece_id)) + 1])  # piece_id rises
        self.q, self.piece_id = q, piece_id
        self.owner = np.array([p.index for p in pieces])[piece_id]
        self.piece_rows = rows = piece_limits(robot, pieces, override)
        self.lim_by_axis = np.take(np.ascontiguousarray(rows.T), piece_id, axis=1)  # (L, N)
        self.lim = self.lim_by_axis.T  # each sample's limits, (N, L)
        self.s = np.concatenate([[0.0], np.cumsum(step)])
        self.length = float(self.s[-1])
        self.pieces = piece_id[starts]  # (np.unique of it)
        self.ends = np.append(starts[1:], len(self.s)) - 1  # each piece's last sample
        # C2 within pieces, C1 where they meet: one global C2 spline would ring, a blend's
        # curvature leaking into the straight parts next to it
        slopes = {j: np.array(t, dtype=float) for j, t in sorted(slopes.items())}
        self.spline = joined_spline(self.s, self.q, {j: t for j, t in slopes.items() if math.isfinite(t[0])})
        self.cartesian = any(p.cartesian for p in pieces)
        self.chain, self.tool = robot.chain, pieces[0].tool if pieces[0].tool is not None else np.eye(4)
        self.bounds = np.append(self.s[starts], self.length)  # where each piece starts, and the end
        self.n = robot.dof
        self._rates = None
        self._rate_slope = None
        self._at_samples = {}
        self._c = self.spline.c
        self._c_by_axis = None

    def sample_of(self, s) -> np.ndarray:
        """Index of the sample whose interval [s_k, s_k+1) holds s (its limits apply there)."""
        return np.maximum(np.searchsorted(self.s, s, side="right") - 1, 0)  # (at most the last)

    def derivatives(self, s, orders, sample=None, by_axis: bool = False) -> list[np.ndarray]:
        """path.spline(s, nu) for each nu in orders from one interval search (`sample`: sample_of(s),
        if known): the spline's knots are the samples. by_axis: transposed, (n, len(s))."""
        s = np.asarray(s, dtype=float)
        if sample is None:
            sample = self.sample_of(s)
        i = np.minimum(sample, len(self.s) - 2)
        z = s - np.take(self.s, i)
        if not by_axis:
            return spline_terms(np.take(self._c, i, axis=1), z[:, None], orders)
        if self._c_by_axis is None:
            self._c_by_axis = np.ascontiguousarray(self._c.transpose(0, 2, 1))
        return spline_terms(np.take(self._c_by_axis, i, axis=2), z, orders)

    def at_samples(self, order: int) -> np.ndarray:
        """path.spline(self.s, order), kept: at a knot the offset is 0 and only one term is left
        (the last sample lies at the end of the last polynomial)."""
        if order not in self._at_samples:
            c, k = self._c, self._c.shape[0]
            out = np.zeros((len(self.s), c.shape[2]))
            if order < k:
                out[:-1] = c[k - 1 - order]
                if order > 1:
                    out[:-1] *= float(math.factorial(order))
                out[:-1] += 0.0  # (scipy's sum starts from 0: no negative zero)
            out[-1] = spline_terms(c[:, -1], float(self.s[-1] - self.s[-2]), (order,))[0]  # (the last sample)
            self._at_samples[order] = out
        return self._at_samples[order]

    def sample_rates(self) -> tuple[np.ndarray, np.ndarray]:
        """tcp_rates at the samples (computed once; smooth, so other points interpolate them)."""
        if self._rates is None:
            if self.cartesian:
                self._rates = self._rates_of(self.at_samples(0), self.at_samples(1))
            else:
                self._rates = (np.zeros(len(self.s)),) * 2
        return self._rates

    def rate_slope(self) -> np.ndarray:
        """d|p'|/ds at the samples (for the TCP's tangential acceleration |p'| s'' + |p'|' s'^2)."""
        if self._rate_slope is None:
            rate = self.sample_rates()[0]
            self._rate_slope = gradient(rate, self.s) if len(self.s) > 2 else np.zeros_like(rate)
        return self._rate_slope

    def tcp_rates(self, s) -> tuple[np.ndarray, np.ndarray]:
        """|dp/ds| and |d theta/ds| of the TCP on the path as it will run (J(q) q')."""
        return self._rates_of(*self.derivatives(s, (0, 1)))

    def _rates_of(self, q, d1) -> tuple[np.ndarray, np.ndarray]:
        _, jac = tcp_jacobian(self.chain, q, self.tool)
        twist = np.einsum("nij,nj->ni", jac, d1)  # (the rows' sums as over either half alone)
        return row_norms(twist[:, :3]), row_norms(twist[:, 3:])

    def checks(self, grid) -> Checks:
        return Checks(self, grid)


def gradient(f: np.ndarray, x: np.ndarray) -> np.ndarray:
    """np.gradient(f, x) of a 1-D f (second order inside, first order at the ends), with numpy's
    own arithmetic, so the same numbers, without its argument handling."""
    dx = np.diff(x)
    out = np.empty_like(f)
    if (dx == dx[0]).all():
        out[1:-1] = (f[2:] - f[:-2]) / (2.0 * dx[0])
        out[0] = (f[1] - f[0]) / dx[0]
        out[-1] = (f[-1] - f[-2]) / dx[0]
        return out
    dx1, dx2 = dx[:-1], dx[1:]
    a = -dx2 / (dx1 * (dx1 + dx2))
    b = (dx2 - dx1) / (dx1 * dx2)
    c = dx1 / (dx2 * (dx1 + dx2))
    out[1:-1] = a * f[:-2] + b * f[1:-1] + c * f[2:]
    out[0] = (f[1] - f[0]) / dx[0]
    out[-1] = (f[-1] - f[-2]) / dx[-1]
    return out


def _sorted_unique(values: np.ndarray) -> np.ndarray:
    """np.unique of a 1-D float array (no NaNs)."""
    values = np.sort(values, kind="stable")  # (quick on the few sorted runs it is made of)
    return values[np.concatenate([[True], values[1:] != values[:-1]])]


class Checks:
    """The path at the check points (CHECKS_PER_INTERVAL per grid interval and the spline's knots),
    computed once: limits slip between grid points, so every timing is checked there, evenly in s.
    The grid points are check points (`grid_at`: where). Per-axis values are kept by axis (n, M),
    where reductions over the axes are quick; `at`, `vel`, `acc`, `d1`, `d2`, `d3` are (M, ...) views."""

    def __init__(self, path: ChainPath, grid) -> None:
        s = _sorted_unique(np.concatenate([(grid[:-1, None] + _FRACTIONS * np.diff(grid)[:, None]).ravel(),
                                           path.s, grid[-1:]]))
        self.s = s[(s >= 0.0) & (s <= grid[-1])]
        self.sample = path.sample_of(self.s)
        n = path.n
        self.by_axis = np.take(path.lim_by_axis, self.sample, axis=1)  # the limits, (L, M)
        at = self.by_axis
        self._vel, self._acc = at[:n], at[n:2 * n]
        self._path = path
        self._d1, self._d2 = path.derivatives(self.s, (1, 2), self.sample, by_axis=True)
        self._abs_d1 = np.abs(self._d1)
        cartesian = np.isfinite(at[2 * n])
        # |dp/ds| and |d theta/ds| (smooth along the path): exact at the samples, interpolated between
        rate, turn = path.sample_rates()
        self.rate, self.turn = np.interp(self.s, path.s, rate), np.interp(self.s, path.s, turn)
        with np.errstate(divide="ignore", invalid="ignore"):
            self.tcp_v = np.where(cartesian, self.rate / at[2 * n], 0.0)  # rate per limit
            self.tcp_w = np.where(cartesian, self.turn / at[2 * n + 1], 0.0)
        self.tcp_vw = np.maximum(self.tcp_v, self.tcp_w)
        self.interval = np.minimum(np.maximum(np.searchsorted(grid, self.s, side="right") - 1, 0), len(grid) - 2)
        self.grid_at = np.searchsorted(self.s, grid)
        self._d3 = None

    at = property(lambda self: self.by_axis.T)
    vel = property(lambda self: self._vel.T)
    acc = property(lambda self: self._acc.T)
    d1 = property(lambda self: self._d1.T)
    d2 = property(lambda self: self._d2.T)

    @property
    def d3(self) -> np.ndarray:
        """The path's third derivative at the check points (computed once)."""
        if self._d3 is None:
            self._d3 = self._path.derivatives(self.s, (3,), self.sample)[0]
        return self._d3

    def rates_at(self, points) -> tuple[np.ndarray, np.ndarray]:
        """The TCP rates at grid points or samples (all of them are check points)."""
        k = np.minimum(np.searchsorted(self.s, points), len(self.s) - 1)
        return self.rate[k], self.turn[k]

    def ratios(self, timed) -> tuple[np.ndarray, np.ndarray]:
        """Use of the velocity-like (joints, TCP) and the acceleration limits at the check points."""
        sd, sdd = timed.rates_at(self.s)
        qd = self._abs_d1 * sd
        qdd = np.abs(self._d2 * sd**2 + self._d1 * sdd)
        rv = np.maximum((qd / self._vel).max(axis=0), self.tcp_vw * sd)
        return rv, (qdd / self._acc).max(axis=0)


def make_grid(path) -> np.ndarray:
    """Grid points: evenly over each piece, plus wherever the joint path turns (every
    GRID_TURN rad of direction change), so a tight blend is resolved however short it is."""
    bounds, total = path.bounds, path.length
    h = total / GRID_PER_CHAIN
    lo, hi = bounds[:-1], bounds[1:]
    lo, hi = lo[hi > lo], hi[hi > lo]
    # per piece np.linspace(lo, hi, m + 1)[:-1]: lo + i (hi - lo) / m, its arithmetic
    m = np.maximum(GRID_PER_PIECE, np.ceil((hi - lo) / h)).astype(int)
    first = np.cumsum(m) - m
    i = np.arange(m.sum()) - np.repeat(first, m)
    even = i * np.repeat((hi - lo) / m, m) + np.repeat(lo, m)
    bend = row_max(np.abs(path.at_samples(2)))
    probe = path.s
    turned = np.concatenate([[0.0], np.cumsum(0.5 * (bend[1:] + bend[:-1]) * np.diff(probe))])
    extra = np.interp(np.arange(GRID_TURN, turned[-1], GRID_TURN), turned, probe)
    start, end = _ramps(path)
    ramps = _RAMP[:, None] * (np.array([start, end]) / 7.0)  # np.linspace(0, ramp, 8) of both
    ramps[-1] = start, end
    grid = _sorted_unique(np.concatenate([even, extra, ramps[:, 0], total - ramps[:, 1], [total]]))
    return grid[np.concatenate([[True], np.diff(grid) > 1e-9 * max(total, 1.0)])]


def _ramps(path) -> tuple[float, float]:
    """Path length (in s) of the speed-up at the start and the slow-down at the end, at most a
    quarter of the chain each: the grid needs points there however short the ramp is."""
    n = path.n
    rates = path.sample_rates()[0][[0, -1]]
    dq = np.abs(path.at_samples(1)[[0, -1]])
    lim = path.lim[[0, -1]]
    with np.errstate(divide="ignore", over="ignore"):
        v_joint, a_joint = (lim[:, :n] / dq).min(axis=1), (lim[:, n:2 * n] / dq).min(axis=1)
    out = []
    for k in (0, 1):
        rate = float(rates[k]) if math.isfinite(lim[k, 2 * n]) else 0.0
        v = min(float(v_joint[k]), float(lim[k, 2 * n]) / rate if rate > 0 else math.inf)
        a = min(float(a_joint[k]), float(lim[k, 2 * n + 2]) / rate if rate > 0 else math.inf)
        out.append(min(v * v / a, 0.25 * path.length) if math.isfinite(v * a) and a > 0 else 0.0)
    return out[0], out[1]


def grid_limits(robot, path: ChainPath, grid, checks: Checks):
    """Bounds at the grid points: the tightest sample limit in either neighbouring grid interval,
    so a limit that drops (a slower blend) is kept over the whole interval before it."""
    n, s = robot.dof, path.s
    at_grid = checks.grid_at
    first = checks.sample[at_grid[:-1]]  # path.sample_of(grid[:-1])
    last = np.maximum(first, np.searchsorted(s, grid[1:], side="left") - 1)
    # the least limit over samples first..last of each interval: a sample's limits are its
    # piece's, so the least over the pieces they belong to (most intervals lie in one piece)
    p0, p1 = np.take(path.piece_id, first), np.take(path.piece_id, last)
    rows = path.piece_rows
    interval = np.take(rows, p0, axis=0)
    for j in np.flatnonzero(p1 > p0):
        interval[j] = rows[p0[j]:p1[j] + 1].min(axis=0)
    at = np.empty((len(grid), rows.shape[1]))
    at[0], at[-1] = interval[0], interval[-1]
    np.minimum(interval[:-1], interval[1:], out=at[1:-1])
    vel, acc, tcp_v, ori_v, tcp_a = at[:, :n], at[:, n:2 * n], at[:, 2 * n], at[:, 2 * n + 1], at[:, 2 * n + 2]
    dq = np.abs(checks.d1[at_grid])
    rate, ori_rate = checks.rate[at_grid], checks.turn[at_grid]
    # (no TCP limit on a joint path: its rates are 0 and their slope is not used)
    rate_d = gradient(rate, grid) if len(grid) > 2 and path.cartesian else np.zeros_like(rate)
    with np.errstate(divide="ignore", over="ignore"):
        x_max = np.minimum(row_min((vel / dq) ** 2), np.minimum((tcp_v / rate) ** 2, (ori_v / ori_rate) ** 2))
    a_max = np.column_stack([acc, np.where(np.isfinite(tcp_a), tcp_a, BIG)])
    return {"x_max": np.minimum(x_max, BIG), "a_max": a_max, "p_rate": rate,
            "p_rate_d": np.where(rate > 1e-9, rate_d, 0.0)}  # d|p'|/ds for the tangential acceleration


def sample_times(duration: float, dt: float) -> np.ndarray:
    """0, dt, 2 dt, ... and the end time itself, so the last sample is the target."""
    t = np.arange(0.0, duration, dt)
    if duration - t[-1] < 0.25 * dt and len(t) > 1:
        t = t[:-1]  # no sliver of an interval at the end
    return np.append(t, duration)
