"""A chain of pieces (moves and blends) as one joint path q(s) for timing, s the arc length in
joint space: unit speed keeps toppra well conditioned, and the path is C1 through the blends.

`ChainPath` joins the samples and carries each sample's limits; `make_grid` places toppra's grid
points (evenly, where the path turns, on the ramps at both ends); `Checks` evaluates the path
between them, where the discretisation can let a limit slip; `grid_limits` turns the sample
limits into the bounds toppra gets at its grid points.
"""

from __future__ import annotations

import math

import numpy as np

from olp.motion.blending import Piece
from olp.motion.curves import joined_spline
from olp.robot.batch import tcp_jacobian

GRID_PER_CHAIN = 40  # grid intervals over a chain, at least ...
GRID_PER_PIECE = 4  # ... this many per piece (blends are short and curved)
GRID_TURN = 0.1  # rad of joint-path direction change between grid points, at most
CHECKS_PER_INTERVAL = 6
BIG = 1e9  # stands for "no limit" inside toppra
TOLERANCE = 2e-3  # relative overshoot between grid points that is left as it is
RESCALE = 0.01  # up to this overshoot the chain is slowed down uniformly, beyond it re-solved


def per_sample_limits(robot, pieces, override):
    """Per sample: joint velocities (n), accelerations (n), TCP speed, rotation speed, path
    acceleration, joint jerks (n; scaled like the accelerations, as the jerk-limited PTP does)."""
    jerk_limits = robot.jerk_limits if len(robot.jerk_limits) == robot.dof else np.full(robot.dof, math.inf)
    rows = []
    for p in pieces:
        lim = p.limits
        vel = robot.velocity_limits * lim.joint_velocity * override
        acc = robot.acceleration_limits * lim.joint_acceleration * override**2
        jerk = jerk_limits * lim.joint_acceleration * override**3
        tcp = lim.tcp_speed * override if p.cartesian else math.inf
        ori = lim.orientation_speed * override if p.cartesian else math.inf
        tcp_acc = lim.tcp_acceleration * override**2 if p.cartesian else math.inf
        rows.append(np.concatenate([vel, acc, [tcp, ori, tcp_acc], jerk]))
    return np.repeat(np.array(rows), [len(p.q) for p in pieces], axis=0)

class ChainPath:
    """The chain's samples joined into one joint path over its joint-space arc length s."""

    def __init__(self, robot, pieces: list[Piece], override: float) -> None:
        q = np.vstack([p.q for p in pieces])
        sizes = [len(p.q) for p in pieces]
        owner = np.repeat([p.index for p in pieces], sizes)
        lim = per_sample_limits(robot, pieces, override)
        piece_id = np.repeat(np.arange(len(pieces)), sizes)
        # the pieces' own unit tangents where they are exact: blend ends (on the moves) and chain ends
        slope = np.full(q.shape, np.nan)
        first = np.cumsum([0] + sizes)[:-1]
        for k, p in enumerate(pieces):
            for j, t in zip((first[k], first[k] + len(p.q) - 1), p.tangents):
                if t is not None:
                    slope[j] = t
        keep = np.concatenate([[True], np.linalg.norm(np.diff(q, axis=0), axis=1) > 1e-9])
        self.q, self.owner, self.lim = q[keep], owner[keep], lim[keep]
        self.piece_id = piece_id[keep]
        slope = slope[keep]
        self.s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.q, axis=0), axis=1))])
        self.length = float(self.s[-1])
        starts = np.concatenate([[0], np.flatnonzero(np.diff(self.piece_id)) + 1])  # piece_id rises
        self.pieces = self.piece_id[starts]  # (np.unique of it)
        # C2 within pieces, C1 where they meet: one global C2 spline would ring, a blend's
        # curvature leaking into the straight parts next to it
        known = np.flatnonzero(np.isfinite(slope[:, 0]))
        self.spline = joined_spline(self.s, self.q, {int(j): slope[j] for j in known})
        self.cartesian = any(p.cartesian for p in pieces)
        self.chain, self.tool = robot.chain, pieces[0].tool if pieces[0].tool is not None else np.eye(4)
        self.bounds = np.append(self.s[starts], self.length)  # where each piece starts, and the end
        self.n = robot.dof
        self._rates = None
        self._rate_slope = None

    def sample_of(self, s) -> np.ndarray:
        """Index of the sample whose interval [s_k, s_k+1) holds s (its limits apply there)."""
        return np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.s) - 1)

    def sample_rates(self) -> tuple[np.ndarray, np.ndarray]:
        """tcp_rates at the samples (computed once; smooth, so other points interpolate them)."""
        if self._rates is None:
            self._rates = self.tcp_rates(self.s) if self.cartesian else (np.zeros(len(self.s)),) * 2
        return self._rates

    def rate_slope(self) -> np.ndarray:
        """d|p'|/ds at the samples (for the TCP's tangential acceleration |p'| s'' + |p'|' s'^2)."""
        if self._rate_slope is None:
            rate = self.sample_rates()[0]
            self._rate_slope = np.gradient(rate, self.s) if len(self.s) > 2 else np.zeros_like(rate)
        return self._rate_slope

    def tcp_rates(self, s) -> tuple[np.ndarray, np.ndarray]:
        """|dp/ds| and |d theta/ds| of the TCP on the path as it will run (J(q) q')."""
        _, jac = tcp_jacobian(self.chain, self.spline(s), self.tool)
        d1 = self.spline(s, 1)
        return (np.linalg.norm(np.einsum("nij,nj->ni", jac[:, :3], d1), axis=1),
                np.linalg.norm(np.einsum("nij,nj->ni", jac[:, 3:], d1), axis=1))

    def checks(self, grid) -> Checks:
        return Checks(self, grid)

class Checks:
    """The path at the check points (CHECKS_PER_INTERVAL per grid interval and the spline's knots),
    computed once: limits slip between grid points, so every timing is checked there, evenly in s."""

    def __init__(self, path: ChainPath, grid) -> None:
        frac = np.linspace(0.0, 1.0, CHECKS_PER_INTERVAL, endpoint=False)
        s = np.union1d((grid[:-1, None] + frac * np.diff(grid)[:, None]).ravel(), np.append(path.spline.x, grid[-1]))
        self.s = s[(s >= 0.0) & (s <= grid[-1])]
        n, at = path.n, path.lim[path.sample_of(self.s)]
        self.vel, self.acc = at[:, :n], at[:, n:2 * n]
        self.d1, self.d2 = path.spline(self.s, 1), path.spline(self.s, 2)
        cartesian = np.isfinite(at[:, 2 * n])
        # |dp/ds| and |d theta/ds| (smooth along the path): exact at the samples, interpolated between
        rate, turn = path.sample_rates()
        self.rate, self.turn = np.interp(self.s, path.s, rate), np.interp(self.s, path.s, turn)
        with np.errstate(divide="ignore", invalid="ignore"):
            self.tcp_v = np.where(cartesian, self.rate / at[:, 2 * n], 0.0)  # rate per limit
            self.tcp_w = np.where(cartesian, self.turn / at[:, 2 * n + 1], 0.0)
        self.interval = np.clip(np.searchsorted(grid, self.s, side="right") - 1, 0, len(grid) - 2)

    def rates_at(self, points) -> tuple[np.ndarray, np.ndarray]:
        """The TCP rates at grid points or samples (all of them are check points)."""
        k = np.clip(np.searchsorted(self.s, points), 0, len(self.s) - 1)
        return self.rate[k], self.turn[k]

    def ratios(self, timed) -> tuple[np.ndarray, np.ndarray]:
        """Use of the velocity-like (joints, TCP) and the acceleration limits at the check points."""
        sd, sdd = timed.rates_at(self.s)
        qd = np.abs(self.d1) * sd[:, None]
        qdd = np.abs(self.d2 * (sd**2)[:, None] + self.d1 * sdd[:, None])
        rv = np.maximum((qd / self.vel).max(axis=1), np.maximum(self.tcp_v, self.tcp_w) * sd)
        return rv, (qdd / self.acc).max(axis=1)

def make_grid(path) -> np.ndarray:
    """Grid points: evenly over each piece, plus wherever the joint path turns (every
    GRID_TURN rad of direction change), so a tight blend is resolved however short it is."""
    bounds, total = path.bounds, path.length
    h = total / GRID_PER_CHAIN
    even = [np.linspace(lo, hi, max(GRID_PER_PIECE, math.ceil((hi - lo) / h)) + 1)[:-1]
            for lo, hi in zip(bounds[:-1], bounds[1:]) if hi > lo]
    probe = path.s
    bend = np.abs(path.spline(probe, 2)).max(axis=1)
    turned = np.concatenate([[0.0], np.cumsum(0.5 * (bend[1:] + bend[:-1]) * np.diff(probe))])
    extra = np.interp(np.arange(GRID_TURN, turned[-1], GRID_TURN), turned, probe)
    start, end = _ramps(path)
    ramps = [np.linspace(0.0, start, 8), total - np.linspace(0.0, end, 8)]
    grid = np.union1d(np.concatenate(even + [extra] + ramps), [total])
    return grid[np.concatenate([[True], np.diff(grid) > 1e-9 * max(total, 1.0)])]


def _ramps(path) -> tuple[float, float]:
    """Path length (in s) of the speed-up at the start and the slow-down at the end, at most a
    quarter of the chain each: the grid needs points there however short the ramp is."""
    n, ends = path.n, np.array([0.0, path.length])
    rates = path.sample_rates()[0][[0, -1]]
    dq = np.abs(path.spline(ends, 1))
    out = []
    for k in (0, 1):
        lim = path.lim[0 if k == 0 else -1]
        rate = rates[k] if np.isfinite(lim[2 * n]) else 0.0
        with np.errstate(divide="ignore", over="ignore"):
            v = min(np.min(lim[:n] / dq[k]), lim[2 * n] / rate if rate > 0 else np.inf)
            a = min(np.min(lim[n:2 * n] / dq[k]), lim[2 * n + 2] / rate if rate > 0 else np.inf)
        out.append(min(v * v / a, 0.25 * path.length) if np.isfinite(v * a) and a > 0 else 0.0)
    return out[0], out[1]

def grid_limits(robot, path: ChainPath, grid, checks: Checks):
    """Bounds at the grid points: the tightest sample limit in either neighbouring grid interval,
    so a limit that drops (a slower blend) is kept over the whole interval before it."""
    n, s, lim = robot.dof, path.s, path.lim
    first = path.sample_of(grid[:-1])
    last = np.maximum(first, np.searchsorted(s, grid[1:], side="left") - 1)
    # the least limit over samples first..last of each interval, in one reduction: pairs
    # (first, last + 1) of indices, every second segment wanted (a row of inf closes the last)
    ends = np.column_stack([first, last + 1]).ravel()
    interval = np.minimum.reduceat(np.vstack([lim, np.full((1, lim.shape[1]), np.inf)]), ends, axis=0)[::2]
    at = np.minimum(np.vstack([interval[:1], interval]), np.vstack([interval, interval[-1:]]))
    vel, acc, tcp_v, ori_v, tcp_a = at[:, :n], at[:, n:2 * n], at[:, 2 * n], at[:, 2 * n + 1], at[:, 2 * n + 2]
    dq = np.abs(path.spline(grid, 1))
    rate, ori_rate = checks.rates_at(grid)
    rate_d = np.gradient(rate, grid) if len(grid) > 2 else np.zeros_like(rate)
    with np.errstate(divide="ignore", over="ignore"):
        x_max = np.min(np.column_stack([(vel / dq) ** 2, (tcp_v / rate) ** 2, (ori_v / ori_rate) ** 2]), axis=1)
    a_max = np.column_stack([acc, np.where(np.isfinite(tcp_a), tcp_a, BIG)])
    return {"x_max": np.minimum(x_max, BIG), "a_max": a_max, "p_rate": rate,
            "p_rate_d": np.where(rate > 1e-9, rate_d, 0.0)}  # d|p'|/ds for the tangential acceleration


def sample_times(duration: float, dt: float) -> np.ndarray:
    """0, dt, 2 dt, ... and the end time itself, so the last sample is the target."""
    t = np.arange(0.0, duration, dt)
    if duration - t[-1] < 0.25 * dt and len(t) > 1:
        t = t[:-1]  # no sliver of an interval at the end
    return np.append(t, duration)
