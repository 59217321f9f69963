"""Time along a joint path: toppra for Cartesian moves and blended chains, profiles for PTPs.

toppra finds the fastest s(t) along a chain's joint path q(s) (`olp.motion.chainpath`) under, at
every grid point:

- joint velocity |q'_j| s' <= v_j, TCP speed |p'| s' <= v and TCP rotation speed |theta'| s' <= w
  (one bound on x = s'^2);
- joint acceleration |q'_j s'' + q''_j s'^2| <= a_j and TCP path acceleration
  |(|p'|) s'' + (|p'|)' s'^2| <= a (its tangential part, the lecture's a_p).

An override k scales velocities by k and accelerations by k^2: the same motion, slower in time by
1/k. Between grid points a limit can slip; where it slips by more than RESCALE the bounds around
are lowered and toppra runs again, a smaller slip is removed by slowing the chain down uniformly.

toppra's s(t) has steps in its acceleration (infinite jerk); with MotionOptions.path_jerk it is
smoothed in time so the joint jerk is bounded too (`olp.motion.jerk`).
"""

from __future__ import annotations

import functools
import logging
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PPoly

from olp.motion.blending import Piece
from olp.motion.chainpath import RESCALE, TOLERANCE, ChainPath, Checks, grid_limits, make_grid, sample_times
from olp.issues import Issue
from olp.motion.errors import SpeedNotReachable
from olp.motion.jerk import flatten_dips, jerk_limits, limit_jerk, longest_ramp
from olp.motion.profiles import JerkLimitedPtp, JointProfilePtp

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
    warnings: list[Issue] = field(default_factory=list)
    blends: list[tuple[int, float, float]] = field(default_factory=list)  # (into instruction, start, end)

    @property
    def duration(self) -> float:
        return float(self.t[-1])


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
    speed_bound, accelerations = _constraint_classes()
    return [speed_bound(limits), accelerations(path, limits)]


@functools.cache
def _constraint_classes():
    """The two constraint classes (made once: toppra is imported on first use)."""
    from toppra.constraint import DiscretizationType, LinearConstraint

    class SpeedBound(LinearConstraint):
        def __init__(self, limits):
            super().__init__()
            self.limits = limits

        def compute_constraint_params(self, path_, gridpoints):
            bound = np.column_stack([np.zeros(len(gridpoints)), self.limits["x_max"]])
            return None, None, None, None, None, None, bound

    class Accelerations(LinearConstraint):
        """|a u + b x| <= a_max per joint and for the TCP, at each grid point and (interpolation
        discretisation) at the next one reached with x + 2 delta u. The rows are divided by their
        limits so F and g are the same at every grid point ("identical"): toppra's seidel wrapper
        then sets up all grid points in one matrix product instead of a Python loop over them."""

        def __init__(self, path, limits):
            super().__init__()
            self.set_discretization_type(DiscretizationType.Interpolation)
            self.identical = True
            self.path, self.limits = path, limits

        def compute_constraint_params(self, path_, gridpoints):
            path, limits = self.path, self.limits
            scale = 1.0 / limits["a_max"]
            a = np.column_stack([path(gridpoints, 1), limits["p_rate"]]) * scale
            b = np.column_stack([path(gridpoints, 2), limits["p_rate_d"]]) * scale
            m = a.shape[1]
            step = 2.0 * np.diff(gridpoints)[:, None]
            a_next = np.vstack([a[1:] + step * b[1:], a[-1:]])  # the last point has no next one
            b_next = np.vstack([b[1:], b[-1:]])
            a2, b2 = np.hstack([a, a_next]), np.hstack([b, b_next])
            eye = np.eye(2 * m)
            return a2, b2, np.zeros_like(a2), np.vstack([eye, -eye]), np.ones(4 * m), None, None

    return SpeedBound, Accelerations


def _toppra(path: ChainPath, grid, limits, robot) -> _Parametrisation:
    from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper

    # the seidel solver wrapper alone: toppra's TOPPRA class around it probes every optional
    # solver package on construction and keeps per-stage records; `_rest_to_rest` runs its
    # compute_parameterization(0, 0) on the wrapper directly
    grid = np.array(grid, dtype=float)
    if grid[0] != 0.0 or grid[-1] != path.length or np.any(np.diff(grid) <= 0.0):
        raise ValueError("toppra's grid must rise strictly over the whole path")
    geometric = _Path(path.spline, path.length)
    solver = seidelWrapper(_constraints(geometric, grid, limits, robot), geometric, grid, solve_lp1d=True)
    sd = _rest_to_rest(solver)
    if sd is None or np.any(~np.isfinite(sd)):
        raise SpeedNotReachable("no motion along the path keeps within the robot's limits",
                                hint="the path probably runs too close to a singularity")
    return _Parametrisation(grid, sd)


def _rest_to_rest(solver) -> np.ndarray | None:
    """The grid velocities s' of toppra's TOPPRA.compute_parameterization(0, 0) with the seidel
    solver: the same stage-wise solves with the same arguments, in the same order, so the same
    numbers, without the per-stage bookkeeping of toppra's Python loop (argument checks, logging
    tests, arrays of each stage's results we do not use), and without the solves whose answer is
    known (a set's lower end where the next one reaches rest: 0, which toppra gets up to rounding).
    None where toppra returns None (the path is not controllable); NaNs where its forward pass
    gives up."""
    from toppra.constants import MAX_TRIES, SMALL, TINY

    n = solver.get_no_stages()
    deltas = [float(d) for d in solver.get_deltas()]
    solve = solver.solve_stagewise_optim
    nan = math.nan
    upper = np.zeros(solver.get_no_vars())
    upper[0], upper[1] = 1e-9, -1.0
    lower = -upper
    # the controllable sets K[i] = (lo[i], hi[i]), backwards from rest at the end. Every constraint
    # here holds at rest (x = s'^2 = 0 and u = s'' = 0: the rows have no constant part and the speed
    # bound starts at 0), so where the next set reaches down to rest this one does too: lo[i] = 0
    # without the solve (whose answer there is 0 up to rounding, below 4e-15)
    lo, hi = [0.0] * (n + 1), [0.0] * (n + 1)
    solver.setup_solver()
    for i in range(n - 1, -1, -1):
        x_hi = solve(i, None, upper, nan, nan, lo[i + 1], hi[i + 1])[1]
        x_lo = 0.0 if lo[i + 1] == 0.0 else solve(i, None, lower, nan, nan, lo[i + 1], hi[i + 1])[1]
        if x_lo < 0:
            x_lo = 0.0
        if math.isnan(x_lo) or math.isnan(x_hi):
            return None  # (toppra leaves its solver open here too)
        lo[i], hi[i] = float(x_lo), float(x_hi)
    solver.close_solver()
    if SMALL < lo[0] or hi[0] + SMALL < 0.0:  # rest at the start is not controllable
        return None
    xs = [0.0] * (n + 1)
    forward = np.zeros(solver.get_no_vars())
    forward[1] = -1.0
    tries, i = 0, 0
    solver.setup_solver()
    while i < n:
        forward[0] = -2 * deltas[i]
        u = solve(i, None, forward, xs[i], xs[i], lo[i + 1], hi[i + 1])[0]
        if math.isnan(u):  # barely infeasible by rounding: toppra's remedy, a little slower here
            if tries < MAX_TRIES:
                xs[i] = max(xs[i] - TINY, 0.999 * xs[i])
                tries += 1
            else:
                xs[i + 1:] = [nan] * (n - i)
                break
        else:
            tries = 0
            x_next = xs[i] + 2 * deltas[i] * float(u)
            x_next = max(x_next - TINY, 0.9999 * x_next)
            xs[i + 1] = min(hi[i + 1], max(lo[i + 1], x_next))
            i += 1
    solver.close_solver()
    return np.sqrt(np.array(xs))


def time_chain(robot, pieces: list[Piece], options, override: float) -> TimedChain:
    path = ChainPath(robot, pieces, override)
    grid = make_grid(path)
    checks = path.checks(grid)
    limits = grid_limits(robot, path, grid, checks)
    jerky = options.path_jerk and jerk_limits(path) is not None
    if jerky:
        # half the longest ramp time: most windows are shorter, a dip that needs more is re-solved
        flatten_dips(path, grid, checks, limits, 0.5 * longest_ramp(path))
    for attempt in range(3):
        timed = _toppra(path, grid, limits, robot)
        need = _overshoot(checks, timed)
        if need <= 1.0 + TOLERANCE:
            break
        if need <= 1.0 + RESCALE or attempt == 2:  # a little: cheaper to slow down than to re-solve
            timed.slow_down(need)
            break
        _tighten(checks, timed, limits)
    if jerky:
        timed = limit_jerk(path, grid, checks, limits, timed, options.dt,
                           lambda: _toppra(path, grid, limits, robot))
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
        if pieces[k_piece].is_blend:  # it ends at its own last sample, on the next move
            last = path.s[np.flatnonzero(path.piece_id == k_piece)[-1]]
            chain.blends.append((index, float(t0), float(timed.time_at(np.array([last]))[0])))
    chain.warnings = _unreachable_speed(robot, pieces, path, checks, options)
    return chain


def _tighten(checks: Checks, timed, limits) -> None:
    """Lower the bounds at the grid points around intervals where a limit slipped."""
    rv, ra = checks.ratios(timed)
    n_int = len(timed.grid) - 1
    worst_v, worst_a = np.ones(n_int), np.ones(n_int)
    np.maximum.at(worst_v, checks.interval, rv)
    np.maximum.at(worst_a, checks.interval, ra)
    bad_v, bad_a = worst_v > 1 + TOLERANCE, worst_a > 1 + TOLERANCE
    # an acceleration peak between grid points comes from the path's curvature (q'' s'^2): both
    # the speed and the acceleration bounds around it come down
    for bad, worst, keys in ((bad_v, worst_v, (("x_max", 2),)), (bad_a, worst_a, (("x_max", 1), ("a_max", 1)))):
        for k in np.flatnonzero(bad):
            for key, power in keys:
                factor = (1.0 / min(worst[k] * (1 + TOLERANCE / 4), 4.0)) ** power
                limits[key][k : k + 2] = limits[key][k : k + 2] * factor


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


def _overshoot(checks: Checks, timed) -> float:
    """The uniform time stretch that brings every check point within its limits."""
    rv, ra = checks.ratios(timed)
    need = max(float(rv.max()), math.sqrt(max(float(ra.max()), 0.0)))
    return need * (1 + 1e-6) if need > 1.0 else 1.0


def _unreachable_speed(robot, pieces, path: ChainPath, checks: Checks, options) -> list[Issue]:
    """Where the joints cannot move fast enough for the programmed TCP speed (outside blends)."""
    n = robot.dof
    out = []
    for k in path.pieces:
        piece, sel = pieces[k], path.piece_id == k
        if not piece.cartesian or piece.is_blend or sel.sum() < 3:
            continue
        ss, at = path.s[sel][1:-1], path.lim[sel][1:-1]
        with np.errstate(divide="ignore", over="ignore"):
            sd_max = np.min(at[:, :n] / np.abs(path.spline(ss, 1)), axis=1)
        reachable = checks.rates_at(ss)[0] * sd_max
        wanted = at[:, 2 * n]
        short = reachable < wanted * (1 - 1e-3)
        if short.any():
            worst = float(np.min(reachable[short]))
            message = (f"programmed speed {1000 * wanted[0]:.0f} mm/s is not reachable: the axes allow only "
                       f"{1000 * worst:.0f} mm/s on part of the path")
            if options.strict_speed:
                raise SpeedNotReachable(message, hint="lower the speed or move the path away from singularities")
            out.append(Issue("warning", "speed_not_reachable", message, piece.index,
                             details={"reachable": worst, "programmed": float(wanted[0])}))
    return out
