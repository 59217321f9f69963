"""Time along a joint path: toppra for Cartesian moves and blended chains, profiles for PTPs.

A chain (moves joined by blends, at rest at both ends) is one joint path q(s), s its arc length
in joint space (unit speed keeps toppra well conditioned; it is C1 through the blends). toppra
finds the fastest s(t) under, at every grid point:

- joint velocity |q'_j| s' <= v_j, TCP speed |p'| s' <= v and TCP rotation speed |theta'| s' <= w
  (one bound on x = s'^2);
- joint acceleration |q'_j s'' + q''_j s'^2| <= a_j and TCP path acceleration
  |(|p'|) s'' + (|p'|)' s'^2| <= a (its tangential part, the lecture's a_p).

An override k scales velocities by k and accelerations by k^2: the same motion, slower in time by
1/k. Samples between grid points are checked afterwards; if the discretisation let a limit slip
by more than `TOLERANCE`, the chain is slowed uniformly until none does.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline, PPoly

from olp.motion.blending import Piece
from olp.motion.errors import MotionWarning, SpeedNotReachable
from olp.motion.kinematics import tcp_jacobian
from olp.motion.profiles import JerkLimitedPtp, JointProfilePtp

TOLERANCE = 4e-3  # relative overshoot between grid points that is corrected by slowing down
GRID_PER_CHAIN = 40  # grid intervals over a chain, at least ...
GRID_PER_PIECE = 4  # ... this many per piece (blends are short and curved)
CHECKS_PER_INTERVAL = 6
GRID_TURN = 0.1  # rad of joint-path direction change between grid points, at most
BIG = 1e9  # stands for "no limit" inside toppra

logging.getLogger("toppra").setLevel(logging.ERROR)


@dataclass
class TimedChain:
    """Samples of one timed chain from its start (t = 0): t, q, qd, qdd, the instruction of each
    sample, and per instruction its (start, end) time."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    owner: np.ndarray
    segments: dict[int, tuple[float, float]]
    warnings: list[MotionWarning] = field(default_factory=list)

    @property
    def duration(self) -> float:
        return float(self.t[-1])


def sample_times(duration: float, dt: float) -> np.ndarray:
    """0, dt, 2 dt, ... and the end time itself, so the last sample is the target."""
    t = np.arange(0.0, duration, dt)
    if duration - t[-1] < 0.25 * dt and len(t) > 1:
        t = t[:-1]  # no sliver of an interval at the end
    return np.append(t, duration)


# -- PTP with profiles ------------------------------------------------------------------------


def time_ptp(robot, piece: Piece, options, override: float) -> TimedChain:
    """A PTP that starts and ends at rest: lecture profiles (or ruckig) on the axes."""
    lim = piece.limits
    v = robot.velocity_limits * lim.joint_velocity * override
    a = robot.acceleration_limits * lim.joint_acceleration * override**2
    q0, q1 = piece.q[0], piece.q[-1]
    if options.ptp_profile == "jerk":
        j = robot.jerk_limits * lim.joint_acceleration * override**3
        motion = JerkLimitedPtp(q0, q1, v, a, j)
    else:
        motion = JointProfilePtp(q0, q1, v, a, options.ptp_profile, options.ptp_sync)
    t = sample_times(motion.duration, options.dt)
    q, qd, qdd = motion.sample(t)
    q[-1], qd[-1], qdd[-1] = q1, 0.0, 0.0
    owner = np.full(len(t), piece.index)
    return TimedChain(t, q, qd, qdd, owner, {piece.index: (0.0, motion.duration)})


# -- toppra -----------------------------------------------------------------------------------


class _Path:
    """A joint path for toppra (its AbstractGeometricPath protocol) from a scipy spline."""

    def __init__(self, spline: PPoly, length: float) -> None:
        self.spline, self.length = spline, length

    def __call__(self, s, order: int = 0):
        return self.spline(s, order)

    @property
    def dof(self) -> int:
        return self.spline.c.shape[2]

    @property
    def path_interval(self):
        return np.array([0.0, self.length])

    @property
    def waypoints(self):
        return None


def _constraints(path, grid, limits, robot):
    """toppra constraint objects for the speed bound on s'^2 and the acceleration rows."""
    from toppra.constraint import DiscretizationType, LinearConstraint

    class SpeedBound(LinearConstraint):
        def compute_constraint_params(self, path_, gridpoints):
            bound = np.column_stack([np.zeros(len(gridpoints)), limits["x_max"]])
            return None, None, None, None, None, None, bound

    class Accelerations(LinearConstraint):
        def __init__(self):
            super().__init__()
            self.set_discretization_type(DiscretizationType.Interpolation)

        def compute_constraint_params(self, path_, gridpoints):
            from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate

            n = robot.dof
            a = np.column_stack([path(gridpoints, 1), limits["p_rate"]])
            b = np.column_stack([path(gridpoints, 2), limits["p_rate_d"]])
            m = n + 1
            F = np.zeros((len(gridpoints), 2 * m, m))
            F[:, :m] = np.eye(m)
            F[:, m:] = -np.eye(m)
            g = np.column_stack([limits["a_max"], limits["a_max"]])
            return canlinear_colloc_to_interpolate(a, b, np.zeros_like(a), F, g, None, None, gridpoints)

    return [SpeedBound(), Accelerations()]


def _grid(path) -> np.ndarray:
    """Grid points: evenly over each piece, plus wherever the joint path turns (every
    GRID_TURN rad of direction change), so a tight blend is resolved however short it is."""
    bounds, total = path.bounds, path.length
    h = total / GRID_PER_CHAIN
    even = [np.linspace(lo, hi, max(GRID_PER_PIECE, math.ceil((hi - lo) / h)) + 1)[:-1]
            for lo, hi in zip(bounds[:-1], bounds[1:]) if hi > lo]
    probe = np.union1d(path.s, 0.5 * (path.s[1:] + path.s[:-1]))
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
    n, out = path.n, []
    for k, s in ((0, 0.0), (-1, path.length)):
        lim = path.lim[k]
        dq = np.abs(path.spline(np.array([s]), 1)[0])
        rate = path.tcp_rates(np.array([s]))[0][0] if np.isfinite(lim[2 * n]) else 0.0
        with np.errstate(divide="ignore"):
            v = min(np.min(lim[:n] / dq), lim[2 * n] / rate if rate > 0 else np.inf)
            a = min(np.min(lim[n:2 * n] / dq), lim[2 * n + 2] / rate if rate > 0 else np.inf)
        out.append(min(2.0 * v * v / (2.0 * a), 0.25 * path.length) if np.isfinite(v * a) and a > 0 else 0.0)
    return out[0], out[1]


def _per_sample_limits(robot, pieces, override):
    rows = []
    for p in pieces:
        lim = p.limits
        vel = robot.velocity_limits * lim.joint_velocity * override
        acc = robot.acceleration_limits * lim.joint_acceleration * override**2
        tcp = lim.tcp_speed * override if p.cartesian else math.inf
        ori = lim.orientation_speed * override if p.cartesian else math.inf
        tcp_acc = lim.tcp_acceleration * override**2 if p.cartesian else math.inf
        rows.append(np.tile(np.concatenate([vel, acc, [tcp, ori, tcp_acc]]), (len(p.q), 1)))
    return np.vstack(rows)


def _slope(s, y, j: int) -> np.ndarray:
    """dy/ds at sample j from it and its neighbours (second order, uneven spacing)."""
    if j == 0 or j == len(s) - 1:
        if len(s) == 2:
            return (y[1] - y[0]) / (s[1] - s[0])
        k = (0, 1, 2) if j == 0 else (j, j - 1, j - 2)
        h1, h2 = s[k[1]] - s[k[0]], s[k[2]] - s[k[1]]
        return (-(2 * h1 + h2) / (h1 * (h1 + h2)) * y[k[0]] + (h1 + h2) / (h1 * h2) * y[k[1]]
                - h1 / (h2 * (h1 + h2)) * y[k[2]])
    h1, h2 = s[j] - s[j - 1], s[j + 1] - s[j]
    return -h2 / (h1 * (h1 + h2)) * y[j - 1] + (h2 - h1) / (h1 * h2) * y[j] + h1 / (h2 * (h1 + h2)) * y[j + 1]


def piecewise_spline(s, y, cuts, slopes=None) -> PPoly:
    """C2 cubic splines between the cuts (sample indices where pieces meet), clamped to the given
    slopes there (else estimated from the neighbouring samples). One global spline would ring: a
    blend's curvature would leak into the straight parts next to it; this way pieces join C1 and
    keep their own shape."""
    edges = sorted(set(cuts) | {len(s) - 1})
    slopes = dict(slopes or {})
    for j in set(edges) - set(slopes):
        slopes[j] = _slope(s, y, j)
    parts = []
    for a, b in zip(edges[:-1], edges[1:]):
        if b > a:
            parts.append(CubicSpline(s[a : b + 1], y[a : b + 1], axis=0, bc_type=((1, slopes[a]), (1, slopes[b]))))
    x = np.concatenate([parts[0].x] + [p.x[1:] for p in parts[1:]])
    return PPoly(np.concatenate([p.c for p in parts], axis=1), x)


class _ChainPath:
    """The chain's samples joined into one joint path over its joint-space arc length s."""

    def __init__(self, robot, pieces: list[Piece], override: float) -> None:
        q = np.vstack([p.q for p in pieces])
        tcp = np.vstack([p.tcp for p in pieces])
        owner = np.concatenate([np.full(len(p.q), p.index) for p in pieces])
        lim = _per_sample_limits(robot, pieces, override)
        piece_id = np.repeat(np.arange(len(pieces)), [len(p.q) for p in pieces])
        # the pieces' own unit tangents where they are exact: blend ends (on the moves) and chain ends
        slope = np.full(q.shape, np.nan)
        first = np.cumsum([0] + [len(p.q) for p in pieces])[:-1]
        for k, p in enumerate(pieces):
            for j, t in zip((first[k], first[k] + len(p.q) - 1), p.tangents):
                if t is not None:
                    slope[j] = t
        keep = np.concatenate([[True], np.linalg.norm(np.diff(q, axis=0), axis=1) > 1e-9])
        self.q, self.tcp, self.owner, self.lim, self.piece_id = q[keep], tcp[keep], owner[keep], lim[keep], piece_id[keep]
        slope = slope[keep]
        self.s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.q, axis=0), axis=1))])
        self.length = float(self.s[-1])
        self.pieces = np.unique(self.piece_id)
        known = np.flatnonzero(np.isfinite(slope[:, 0]))
        cuts = sorted(set(known.tolist()) | {0})
        self.spline = piecewise_spline(self.s, self.q, cuts, {int(j): slope[j] for j in known})
        self.chain, self.tool = robot.chain, pieces[0].tool if pieces[0].tool is not None else np.eye(4)
        self.bounds = np.array([self.s[np.argmax(self.piece_id == k)] for k in self.pieces] + [self.length])
        self.n = robot.dof

    def sample_of(self, s) -> np.ndarray:
        """Index of the sample whose interval [s_k, s_k+1) holds s (its limits apply there)."""
        return np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.s) - 1)

    def tcp_rates(self, s) -> tuple[np.ndarray, np.ndarray]:
        """|dp/ds| and |d theta/ds| of the TCP on the path as it will run (J(q) q')."""
        _, jac = tcp_jacobian(self.chain, self.spline(s), self.tool)
        d1 = self.spline(s, 1)
        return (np.linalg.norm(np.einsum("nij,nj->ni", jac[:, :3], d1), axis=1),
                np.linalg.norm(np.einsum("nij,nj->ni", jac[:, 3:], d1), axis=1))

    def checks(self, grid) -> _Checks:
        return _Checks(self, grid)


class _Checks:
    """The path at the check points (CHECKS_PER_INTERVAL per grid interval and the spline's knots),
    computed once: limits slip between grid points, so every timing is checked there, evenly in s."""

    def __init__(self, path: _ChainPath, grid) -> None:
        frac = np.linspace(0.0, 1.0, CHECKS_PER_INTERVAL, endpoint=False)
        s = np.union1d((grid[:-1, None] + frac * np.diff(grid)[:, None]).ravel(), np.append(path.spline.x, grid[-1]))
        self.s = s[(s >= 0.0) & (s <= grid[-1])]
        n, at = path.n, path.lim[path.sample_of(self.s)]
        self.vel, self.acc = at[:, :n], at[:, n:2 * n]
        self.d1, self.d2 = path.spline(self.s, 1), path.spline(self.s, 2)
        cartesian = np.isfinite(at[:, 2 * n])
        self.tcp_v = np.zeros(len(self.s))  # rate / limit of TCP speed and rotation, 0 where none
        self.tcp_w = np.zeros(len(self.s))
        if cartesian.any():
            rate, turn = path.tcp_rates(self.s[cartesian])
            self.tcp_v[cartesian] = rate / at[cartesian, 2 * n]
            self.tcp_w[cartesian] = turn / at[cartesian, 2 * n + 1]
        self.interval = np.clip(np.searchsorted(grid, self.s, side="right") - 1, 0, len(grid) - 2)

    def ratios(self, timed) -> tuple[np.ndarray, np.ndarray]:
        """Use of the velocity-like (joints, TCP) and the acceleration limits at the check points."""
        sd, sdd = timed.rates_at(self.s)
        qd = np.abs(self.d1) * sd[:, None]
        qdd = np.abs(self.d2 * (sd**2)[:, None] + self.d1 * sdd[:, None])
        rv = np.maximum((qd / self.vel).max(axis=1), np.maximum(self.tcp_v, self.tcp_w) * sd)
        return rv, (qdd / self.acc).max(axis=1)


def _toppra(path: _ChainPath, grid, limits, robot) -> _Parametrisation:
    from toppra.algorithm import TOPPRA
    from toppra.algorithm.algorithm import ParameterizationAlgorithm
    from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper

    class Toppra(TOPPRA):
        # TOPPRA's constructor probes every optional solver package on each call (milliseconds of
        # failed imports); we always use seidel, so build the solver wrapper directly.
        def __init__(self, constraints, geometric, gridpoints):
            ParameterizationAlgorithm.__init__(self, constraints, geometric, gridpoints=gridpoints)
            self.solver_wrapper = seidelWrapper(self.constraints, self.path, self.gridpoints, solve_lp1d=True)

    geometric = _Path(path.spline, path.length)
    algo = Toppra(_constraints(geometric, grid, limits, robot), geometric, grid)
    _, sd, _ = algo.compute_parameterization(0.0, 0.0)
    if sd is None or np.any(~np.isfinite(sd)):
        raise SpeedNotReachable("no motion along the path keeps within the robot's limits",
                                hint="the path probably runs too close to a singularity")
    return _Parametrisation(grid, sd)


def time_chain(robot, pieces: list[Piece], options, override: float) -> TimedChain:
    path = _ChainPath(robot, pieces, override)
    grid = _grid(path)
    limits = _grid_limits(robot, path, grid)
    checks = path.checks(grid)
    for _ in range(3):
        timed = _toppra(path, grid, limits, robot)
        if not _tighten(checks, timed, limits):
            break
    else:
        timed.slow_down(_overshoot(checks, timed))
    t = sample_times(timed.duration, options.dt)
    s_t, sd_t, sdd_t = timed.at(t)
    qd1 = path.spline(s_t, 1)
    q = path.spline(s_t)
    q[-1] = path.q[-1]
    qd = qd1 * sd_t[:, None]
    qdd = path.spline(s_t, 2) * (sd_t**2)[:, None] + qd1 * sdd_t[:, None]
    qd[-1], qdd[-1] = 0.0, 0.0
    chain = TimedChain(t, q, qd, qdd, path.owner[path.sample_of(s_t)], {})
    starts = timed.time_at(path.bounds[:-1])
    ends = np.append(starts[1:], timed.duration)
    for k_piece, t0, t1 in zip(path.pieces, starts, ends):
        index = pieces[k_piece].index
        old = chain.segments.get(index)
        chain.segments[index] = (min(t0, old[0]), max(t1, old[1])) if old else (float(t0), float(t1))
    chain.warnings = _unreachable_speed(robot, pieces, path, options)
    return chain


def _tighten(checks: _Checks, timed, limits) -> bool:
    """Lower the bounds at the grid points around intervals where a limit slipped; True if any."""
    rv, ra = checks.ratios(timed)
    n_int = len(timed.grid) - 1
    worst_v, worst_a = np.ones(n_int), np.ones(n_int)
    np.maximum.at(worst_v, checks.interval, rv)
    np.maximum.at(worst_a, checks.interval, ra)
    bad_v, bad_a = worst_v > 1 + TOLERANCE, worst_a > 1 + TOLERANCE
    if not (bad_v.any() or bad_a.any()):
        return False
    # an acceleration peak between grid points comes from the path's curvature (q'' s'^2): both
    # the speed and the acceleration bounds around it come down
    for bad, worst, keys in ((bad_v, worst_v, (("x_max", 2),)), (bad_a, worst_a, (("x_max", 1), ("a_max", 1)))):
        for k in np.flatnonzero(bad):
            for key, power in keys:
                factor = (1.0 / min(worst[k] * (1 + TOLERANCE / 4), 4.0)) ** power
                limits[key][k : k + 2] = limits[key][k : k + 2] * factor
    return True


def _grid_limits(robot, path: _ChainPath, grid):
    """Bounds at the grid points: the tightest sample limit in either neighbouring grid interval,
    so a limit that drops (a slower blend) is kept over the whole interval before it."""
    n, s, lim = robot.dof, path.s, path.lim
    first = path.sample_of(grid[:-1])
    last = np.maximum(first, np.searchsorted(s, grid[1:], side="left") - 1)
    interval = np.array([lim[a : b + 1].min(axis=0) for a, b in zip(first, last)])
    at = np.minimum(np.vstack([interval[:1], interval]), np.vstack([interval, interval[-1:]]))
    vel, acc, tcp_v, ori_v, tcp_a = at[:, :n], at[:, n:2 * n], at[:, 2 * n], at[:, 2 * n + 1], at[:, 2 * n + 2]
    dq = np.abs(path.spline(grid, 1))
    rate, ori_rate = path.tcp_rates(grid)
    rate_d = np.gradient(rate, grid) if len(grid) > 2 else np.zeros_like(rate)
    with np.errstate(divide="ignore", over="ignore"):
        x_max = np.min(np.column_stack([(vel / dq) ** 2, (tcp_v / rate) ** 2, (ori_v / ori_rate) ** 2]), axis=1)
    a_max = np.column_stack([acc, np.where(np.isfinite(tcp_a), tcp_a, BIG)])
    return {"x_max": np.minimum(x_max, BIG), "a_max": a_max, "p_rate": rate,
            "p_rate_d": np.where(rate > 1e-9, rate_d, 0.0)}  # d|p'|/ds for the tangential acceleration


class _Parametrisation:
    """s(t) with constant s'' between grid points, from the grid velocities (toppra's output)."""

    def __init__(self, grid: np.ndarray, sd: np.ndarray) -> None:
        self.grid, self.sd = grid, sd
        ds = np.diff(grid)
        self.u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
        self.times = np.concatenate([[0.0], np.cumsum(2.0 * ds / (sd[:-1] + sd[1:]))])
        self.scale = 1.0

    @property
    def duration(self) -> float:
        return float(self.times[-1] * self.scale)

    def slow_down(self, factor: float) -> None:
        self.scale *= max(1.0, factor)

    def at(self, t):
        tau = np.asarray(t, dtype=float) / self.scale
        i = np.clip(np.searchsorted(self.times, tau, side="right") - 1, 0, len(self.u) - 1)
        dt = tau - self.times[i]
        s = self.grid[i] + self.sd[i] * dt + 0.5 * self.u[i] * dt * dt
        sd = self.sd[i] + self.u[i] * dt
        return np.minimum(s, self.grid[-1]), np.maximum(sd, 0.0) / self.scale, self.u[i] / self.scale**2

    def rates_at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """s' and s'' at path positions s (s'^2 is linear in s between grid points)."""
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self.grid, s, side="right") - 1, 0, len(self.u) - 1)
        x = np.maximum(self.sd[i] ** 2 + 2.0 * self.u[i] * (s - self.grid[i]), 0.0)
        return np.sqrt(x) / self.scale, self.u[i] / self.scale**2

    def time_at(self, s) -> np.ndarray:
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self.grid, s, side="right") - 1, 0, len(self.u) - 1)
        ds = s - self.grid[i]
        v0, u = self.sd[i], self.u[i]
        disc = np.sqrt(np.maximum(v0 * v0 + 2.0 * u * ds, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            dt = np.where(np.abs(u) > 1e-12, (disc - v0) / u, ds / np.maximum(v0, 1e-300))
        return (self.times[i] + np.where(ds > 0, dt, 0.0)) * self.scale


def _overshoot(checks: _Checks, timed) -> float:
    """The uniform time stretch that brings every check point within its limits."""
    rv, ra = checks.ratios(timed)
    need = max(float(rv.max()), math.sqrt(max(float(ra.max()), 0.0)))
    return need * (1 + 1e-4) if need > 1.0 else 1.0


def _unreachable_speed(robot, pieces, path: _ChainPath, options) -> list[MotionWarning]:
    """Where the joints cannot move fast enough for the programmed TCP speed (outside blends)."""
    n = robot.dof
    out = []
    for k in path.pieces:
        piece, sel = pieces[k], path.piece_id == k
        if not piece.cartesian or piece.is_blend or sel.sum() < 3:
            continue
        ss, at = path.s[sel][1:-1], path.lim[sel][1:-1]
        with np.errstate(divide="ignore"):
            sd_max = np.min(at[:, :n] / np.abs(path.spline(ss, 1)), axis=1)
        reachable = path.tcp_rates(ss)[0] * sd_max
        wanted = at[:, 2 * n]
        short = reachable < wanted * (1 - 1e-3)
        if short.any():
            worst = float(np.min(reachable[short]))
            message = (f"programmed speed {1000 * wanted[0]:.0f} mm/s is not reachable: the axes allow only "
                       f"{1000 * worst:.0f} mm/s on part of the path")
            if options.strict_speed:
                raise SpeedNotReachable(message, hint="lower the speed or move the path away from singularities")
            out.append(MotionWarning("speed_not_reachable", message, piece.index, None, None,
                                     {"reachable": worst, "programmed": float(wanted[0])}))
    return out
