"""Time along a joint path: toppra for Cartesian moves and blended chains, profiles for PTPs.

toppra (`olp.motion.topp`) finds the fastest s(t) along a chain's joint path q(s) (`olp.motion.chainpath`) under, at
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

import math
from dataclasses import dataclass, field

import numpy as np

from olp.motion.blending import Piece
from olp.issues import Issue
from olp.motion.chainpath import RESCALE, TOLERANCE, ChainPath, Checks, grid_limits, make_grid, sample_times
from olp.motion.errors import SpeedNotReachable
from olp.motion.jerk import flatten_dips, jerk_limits, limit_jerk, longest_ramp
from olp.motion.profiles import JerkLimitedPtp, JointProfilePtp
from olp.motion.rows import row_min
from olp.motion.topp import parametrise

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
        timed = parametrise(path, grid, limits, robot)
        ratios = checks.ratios(timed)
        need = _overshoot(ratios)
        if need <= 1.0 + TOLERANCE:
            break
        if need <= 1.0 + RESCALE or attempt == 2:  # a little: cheaper to slow down than to re-solve
            timed.slow_down(need)
            break
        _tighten(checks, ratios, timed, limits)
    if jerky:
        timed = limit_jerk(path, grid, checks, limits, timed, options.dt,
                           lambda: parametrise(path, grid, limits, robot))
    t = sample_times(timed.duration, options.dt)
    s_t, sd_t, sdd_t = timed.at(t)
    sample = path.sample_of(s_t)
    q, qd1, d2 = path.derivatives(s_t, (0, 1, 2), sample)
    q[-1] = path.q[-1]
    qd = qd1 * sd_t[:, None]
    qdd = d2 * (sd_t**2)[:, None] + qd1 * sdd_t[:, None]
    qd[-1], qdd[-1] = 0.0, 0.0
    chain = TimedChain(t, q, qd, qdd, path.owner[sample], {})
    # when each piece starts, and each blend ends (at its own last sample, on the next move): one call
    blend = [k for k in path.pieces if pieces[k].is_blend]
    times = timed.time_at(np.concatenate([path.bounds[:-1], path.s[path.ends[np.searchsorted(path.pieces, blend)]]]))
    starts, blend_ends = times[:len(path.pieces)], times[len(path.pieces):]
    ends = np.append(starts[1:], timed.duration)
    blend_end = dict(zip(blend, blend_ends))
    for k_piece, t0, t1 in zip(path.pieces, starts, ends):
        index = pieces[k_piece].index
        old = chain.segments.get(index)
        chain.segments[index] = (min(t0, old[0]), max(t1, old[1])) if old else (float(t0), float(t1))
        if k_piece in blend_end:
            chain.blends.append((index, float(t0), float(blend_end[k_piece])))
    chain.warnings = _unreachable_speed(robot, pieces, path, checks, options)
    return chain


def _tighten(checks: Checks, ratios, timed, limits) -> None:
    """Lower the bounds at the grid points around intervals where a limit slipped (`ratios`:
    checks.ratios(timed))."""
    rv, ra = ratios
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


def _overshoot(ratios) -> float:
    """The uniform time stretch that brings every check point within its limits (`ratios`:
    checks.ratios(timed))."""
    rv, ra = ratios
    need = max(float(rv.max()), math.sqrt(max(float(ra.max()), 0.0)))
    return need * (1 + 1e-6) if need > 1.0 else 1.0


def _unreachable_speed(robot, pieces, path: ChainPath, checks: Checks, options) -> list[Issue]:
    """Where the joints cannot move fast enough for the programmed TCP speed (outside blends):
    at the samples inside each Cartesian move's piece."""
    n = robot.dof
    ends = path.ends
    starts = np.append(0, ends[:-1] + 1)
    inner = [(k, a + 1, b) for k, a, b in zip(path.pieces, starts, ends)
             if pieces[k].cartesian and not pieces[k].is_blend and b - a >= 2]  # samples a+1 .. b-1
    if not inner:
        return []
    with np.errstate(divide="ignore", over="ignore"):
        sd_max = row_min(path.lim[:, :n] / np.abs(path.at_samples(1)))
    reachable = path.sample_rates()[0] * sd_max  # (the checks' rates at the samples: np.interp gives these)
    wanted = path.lim[:, 2 * n]
    short = reachable < wanted * (1 - 1e-3)
    out = []
    for k, a, b in inner:
        if not short[a:b].any():
            continue
        worst = float(np.min(reachable[a:b][short[a:b]]))
        piece = pieces[k]
        message = (f"programmed speed {1000 * wanted[a]:.0f} mm/s is not reachable: the axes allow only "
                   f"{1000 * worst:.0f} mm/s on part of the path")
        if options.strict_speed:
            raise SpeedNotReachable(message, hint="lower the speed or move the path away from singularities")
        out.append(Issue("warning", "speed_not_reachable", message, piece.index,
                         details={"reachable": worst, "programmed": float(wanted[a])}))
    return out
