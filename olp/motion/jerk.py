"""Jerk-limited timing of a toppra-timed chain (MotionOptions.path_jerk).

toppra's s(t) has steps in its acceleration (infinite jerk). Here the path speed is averaged over
a sliding window of T seconds (a FIR filter, the way many controllers limit jerk; `_Smoothed`):
the geometry q(s) stays as it is, the chain takes T longer, the path acceleration ramps over T
and the jerk is bounded. T starts at the acceleration ramp time (peak joint acceleration / jerk
limit) and grows while the jerk is too high; every limit and the joint jerk are then checked at
the samples and half-way between them, and a slip is removed as `olp.motion.timing` removes
toppra's own (the bounds lowered over the window and toppra again, or a uniform slow-down).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.motion.chainpath import BIG, RESCALE, TOLERANCE, ChainPath, Checks, sample_times


class _Smoothed:
    """A parametrisation's s(t) averaged over the last `window` seconds (s = 0 before its start,
    s = L after its end):  s_f(t) = 1/T * integral of s over [t - T, t].

    So ds_f/dt is the moving average of ds/dt (a FIR filter of the path speed): s_f runs through
    the same [0, L] from rest to rest, T longer; its acceleration (v(t) - v(t - T)) / T ramps
    where the base's acceleration steps, and its jerk (a(t) - a(t - T)) / T is bounded. With a
    constant acceleration between grid points (toppra) s is quadratic there and its integral
    cubic: everything is exact, nothing sampled."""

    def __init__(self, base, window: float) -> None:
        self.base, self.window = base, window
        scale = base.scale
        self.knots, self.s0 = base.times * scale, base.grid
        self.v, self.a = base.sd / scale, base.u / scale**2
        h = np.diff(self.knots)
        piece = self.s0[:-1] * h + self.v[:-1] * h * h / 2.0 + self.a * h**3 / 6.0
        self.area = np.concatenate([[0.0], np.cumsum(piece)])
        self.length, self.end = float(self.s0[-1]), float(self.knots[-1])

    @property
    def grid(self) -> np.ndarray:
        return self.base.grid

    @property
    def duration(self) -> float:
        return self.end + self.window

    def slow_down(self, factor: float) -> None:
        """Stretched in time: the base slower by `factor` and the window longer by it."""
        factor = max(1.0, factor)
        self.base.slow_down(factor)
        self.__init__(self.base, self.window * factor)

    def _base(self, t):
        """The base's integral of s, s, its speed and acceleration at times t (extended beyond
        its ends: at rest at 0 before, at rest at L after)."""
        tc = np.clip(t, 0.0, self.end)
        i = np.clip(np.searchsorted(self.knots, tc, side="right") - 1, 0, len(self.a) - 1)
        tau = tc - self.knots[i]
        s0, v, a = self.s0[i], self.v[i], self.a[i]
        area = self.area[i] + tau * (s0 + tau * (v / 2.0 + tau * a / 6.0))
        s = s0 + tau * (v + tau * a / 2.0)
        area = np.where(t > self.end, area + self.length * (t - self.end), area)
        inside = (t > 0.0) & (t < self.end)
        return area, s, np.where(inside, v + a * tau, 0.0), np.where(inside, a, 0.0)

    def at(self, t):
        t = np.asarray(t, dtype=float)
        area1, s1, v1, _ = self._base(t)
        area0, s0, v0, _ = self._base(t - self.window)
        w = self.window
        s = np.clip((area1 - area0) / w, 0.0, self.length)
        return s, np.maximum((s1 - s0) / w, 0.0), (v1 - v0) / w

    def time_at(self, s) -> np.ndarray:
        """t with s_f(t) = s: s_f is a cubic between the base's knots and the knots + T, so a
        bracket from those, then Newton kept inside the bracket (bisection where it would leave
        it). Plain Newton is not enough: where the chain crawls (a near-stop at a sharp blend)
        s_f is strongly convex and Newton from the slow side overshoots by many samples."""
        s = np.asarray(s, dtype=float)
        tt = np.union1d(self.knots, self.knots + self.window)
        st = self.at(tt)[0]
        k = np.clip(np.searchsorted(st, s, side="right") - 1, 0, len(tt) - 2)
        lo, hi = tt[k], tt[k + 1]
        span = st[k + 1] - st[k]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = lo + (hi - lo) * np.clip(np.where(span > 0, (s - st[k]) / span, 0.0), 0.0, 1.0)
        for _ in range(60):
            sf, sdf, _ = self.at(t)
            f = sf - s
            lo, hi = np.where(f <= 0.0, t, lo), np.where(f >= 0.0, t, hi)
            with np.errstate(divide="ignore", invalid="ignore"):
                newton = t - f / sdf
            inside = (sdf > 0.0) & (newton >= lo) & (newton <= hi)
            t_new = np.where(f == 0.0, t, np.where(inside, newton, 0.5 * (lo + hi)))
            done = np.all((np.abs(t_new - t) <= 1e-12) | (hi - lo <= 1e-12))
            t = t_new
            if done:
                break
        return t


JERK_TRIES = 6  # smoothings tried (longer windows, toppra again) before what is left is slowed away
JERK_SOLVES = 2  # of them with toppra again
SLOW_TRIES = 20  # uniform slow-downs at most, after them


def jerk_limits(path: ChainPath) -> np.ndarray | None:
    jerk = path.lim[:, 2 * path.n + 3:3 * path.n + 3]
    return jerk if np.all(np.isfinite(jerk)) else None


def longest_ramp(path: ChainPath) -> float:
    """Acceleration limit over jerk limit, the longest: the time to ramp up a full acceleration."""
    n = path.n
    return float(np.max(path.lim[:, n:2 * n] / path.lim[:, 2 * n + 3:3 * n + 3]))


def flatten_dips(path: ChainPath, grid, checks: Checks, limits, window: float) -> None:
    """Lower toppra's speed bound so a dip in the allowed speed is flat for `window` on each side.

    The smoothed speed is the mean of toppra's over the last `window` seconds, so at a dip it
    would be the mean of the speeds before and in the dip: toppra has to be as slow as the dip
    from `window` before it to `window` after it (about sqrt(x) * window of path each side). The
    dip's own speed is the one that keeps the joint acceleration and jerk with a constant path
    speed: |q''| s'^2 <= a and |q'''| s'^3 <= j (besides the velocity and TCP speed bounds)."""
    n = path.n
    at = checks.at
    d3 = np.abs(checks.d3)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        x = np.min(np.column_stack([
            (checks.vel / np.abs(checks.d1)) ** 2, 1.0 / np.maximum(checks.tcp_v, checks.tcp_w) ** 2,
            checks.acc / np.abs(checks.d2), (at[:, 2 * n + 3:] / d3) ** (2.0 / 3.0)]), axis=1)
    x = np.nan_to_num(np.minimum(x, BIG), nan=BIG)
    reach = np.sqrt(x) * window
    h = np.diff(grid)
    half = 0.5 * np.maximum(np.append(h, h[-1:]), np.append(h[:1], h))  # a dip between grid points
    near = np.abs(grid[:, None] - checks.s[None, :]) <= reach[None, :] + half[:, None]
    dip = np.min(np.where(near, x[None, :], BIG), axis=1)
    # a bound that only drifts (the TCP speed's along a LIN) is left: the checks see to the rest
    own = np.interp(grid, checks.s, x)
    limits["x_max"] = np.where(dip < 0.96 * own, np.minimum(limits["x_max"], dip), limits["x_max"])


def limit_jerk(path: ChainPath, grid, checks: Checks, limits, timed, dt: float, solve):
    """toppra's timing smoothed (`_Smoothed`) so the joint jerk keeps within its limits, and
    every other limit still holds at the samples and half-way between them.

    A jerk slip that the smoothing makes (the path acceleration changing over the window) gets a
    longer window; one from the path's shape (q''' s'^3, q'' s' s'') and a slip of another limit
    get toppra's bounds lowered over the stretch the window covers and toppra again; what is
    left then, a little, a uniform slow-down."""
    cap = 2.0 * longest_ramp(path)  # a longer window lowers no jerk: -a to a over 2 a / j
    window = min(_ramp_time(path, checks, timed), cap)
    solves, balanced = 0, False
    for attempt in range(JERK_TRIES):
        smooth = _Smoothed(timed, max(window, 1e-6))
        use = _use(path, smooth, dt)
        need = use.need
        if need <= 1.0 + TOLERANCE:
            return smooth
        if use.filter_jerk > 1.0 + TOLERANCE and window < cap:  # the filter's jerk goes with 1 / T
            window = min(window * use.filter_jerk * (1 + TOLERANCE), cap)
            if not balanced:
                window = _balance(timed, window)
                balanced = True
            continue
        if need > 1.0 + RESCALE and solves < JERK_SOLVES:
            _tighten_window(timed, limits, use)
            timed = solve()  # toppra again on the lowered bounds
            window = min(max(window, _ramp_time(path, checks, timed)), cap)
            solves += 1
            continue
        break
    # jerk goes with 1 / k^3 of a slow-down by k (a step in qdd with 1 / k^2). A feature shorter than
    # a sample period (the corner of a tiny blend) falls between the check times at another phase
    # after each slow-down and may show more of itself: slowed again until the samples keep it
    for _ in range(SLOW_TRIES):
        smooth.slow_down(need * (1 + 1e-6))
        need = _use(path, smooth, dt).need
        if need <= 1.0 + TOLERANCE:
            break
    return smooth


def _balance(timed, window: float) -> float:
    """Slow a short chain down before smoothing it when that is quicker in all: slower by k, its
    accelerations are 1 / k^2 and so is the window they need. k * duration + window / k^2 is
    least at k = (2 window / duration)^(1/3) (a short move that never cruises is worth it, a
    long one is not); returns the window for the slowed chain."""
    k = (2.0 * window / timed.duration) ** (1.0 / 3.0)
    if k <= 1.0:
        return window
    timed.slow_down(k)
    return window / (k * k)


def _ramp_time(path: ChainPath, checks: Checks, timed) -> float:
    """Peak joint acceleration over jerk limit along toppra's timing: the window that ramps an
    acceleration up from rest at the jerk limit."""
    n = path.n
    sd, sdd = timed.rates_at(checks.s)
    qdd = np.abs(checks.d2 * (sd**2)[:, None] + checks.d1 * sdd[:, None])
    jerk = checks.at[:, 2 * n + 3:3 * n + 3]
    return float(np.max(qdd / jerk))


@dataclass
class _Use:
    """Use of the limits at the check times of a smoothed timing: velocity-like, acceleration
    and jerk ratios (jerk per interval between check times), the part of the jerk the filter
    makes (q' times the change of the path acceleration), and each check time's window."""

    rv: np.ndarray
    ra: np.ndarray
    rj: np.ndarray
    filter_jerk: float
    window: tuple[np.ndarray, np.ndarray]

    @property
    def need(self) -> float:
        """The slow-down that would remove every slip (jerk as a step in qdd: 1 / k^2)."""
        return max(float(self.rv.max()), math.sqrt(max(float(self.ra.max()), 0.0)),
                   math.sqrt(max(float(self.rj.max()), 0.0)))


def _use(path: ChainPath, smooth: _Smoothed, dt: float) -> _Use:
    """The limits used by a smoothed timing at its samples and half-way between them: joint
    velocity, TCP speed and rotation, joint and TCP path acceleration, and joint jerk as the
    difference of qdd between neighbouring check times (a difference over a sample period, as
    the trajectory's samples give it, is the mean of two of them)."""
    n = path.n
    t = sample_times(smooth.duration, dt)
    tc = np.empty(2 * len(t) - 1)
    tc[0::2], tc[1::2] = t, 0.5 * (t[1:] + t[:-1])
    s, sd, sdd = smooth.at(tc)
    sample = path.sample_of(s)
    at = path.lim[sample]
    d1, d2 = path.derivatives(s, (1, 2), sample)
    qd = d1 * sd[:, None]
    qdd = d2 * (sd * sd)[:, None] + d1 * sdd[:, None]
    rv = (np.abs(qd) / at[:, :n]).max(axis=1)
    ra = (np.abs(qdd) / at[:, n:2 * n]).max(axis=1)
    if path.cartesian:
        rate, turn = path.sample_rates()
        p, w = np.interp(s, path.s, rate), np.interp(s, path.s, turn)
        tangential = p * sdd + np.interp(s, path.s, path.rate_slope()) * sd * sd
        with np.errstate(invalid="ignore", divide="ignore"):
            rv = np.maximum(rv, np.nan_to_num(np.maximum(p / at[:, 2 * n], w / at[:, 2 * n + 1]) * sd))
            ra = np.maximum(ra, np.nan_to_num(np.abs(tangential) / at[:, 2 * n + 2]))
    step = np.diff(tc)[:, None]
    jerk = np.minimum(at[1:, 2 * n + 3:], at[:-1, 2 * n + 3:])
    rj = (np.abs(np.diff(qdd, axis=0)) / step / jerk).max(axis=1)
    filt = np.abs(0.5 * (d1[1:] + d1[:-1]) * (np.diff(sdd)[:, None] / step)) / jerk
    return _Use(rv, ra, rj, float(filt.max()), (np.maximum(tc - smooth.window, 0.0), np.minimum(tc, smooth.end)))


def _tighten_window(timed, limits, use: _Use) -> None:
    """Lower toppra's bounds over the stretch of path that the window of each slipping check
    time covers (the smoothed speed there is the mean of toppra's speeds over that stretch)."""
    rj = np.maximum(np.append(use.rj, 0.0), np.append(0.0, use.rj))  # per check time
    bad = np.flatnonzero((use.rv > 1 + TOLERANCE) | (use.ra > 1 + TOLERANCE) | (rj > 1 + TOLERANCE))
    if not len(bad):
        return
    s_lo, s_hi = timed.at(use.window[0][bad])[0], timed.at(use.window[1][bad])[0]
    grid = timed.grid
    first = np.clip(np.searchsorted(grid, s_lo, side="right") - 1, 0, len(grid) - 1)
    last = np.clip(np.searchsorted(grid, s_hi, side="left"), 0, len(grid) - 1)
    fv, fa = np.ones(len(grid)), np.ones(len(grid))
    # speed bound (x = s'^2) down by the velocity ratio squared, the acceleration's, and the jerk's
    # to the power 2/3 (q''' s'^3); the acceleration bounds by the acceleration ratio
    fx = np.maximum(np.maximum(use.rv**2, use.ra), np.maximum(rj, 1.0) ** (2.0 / 3.0))
    for k, a, b in zip(bad, first, last):
        fv[a:b + 1] = np.maximum(fv[a:b + 1], fx[k])
        fa[a:b + 1] = np.maximum(fa[a:b + 1], use.ra[k])
    margin = 1 + TOLERANCE
    limits["x_max"] = limits["x_max"] / np.minimum(fv * margin, 16.0)
    limits["a_max"] = limits["a_max"] / np.minimum(np.maximum(fa, 1.0) * margin, 4.0)[:, None]
