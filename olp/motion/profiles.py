"""Velocity profiles for point-to-point motion (lecture 10.2, with the corrected formulas).

One axis (or one path parameter) moves a distance s_e from rest to rest:

- trapezoid: t_a = v / a, t_e = s_e / v + t_a, t_v = t_e - t_a (constant acceleration phases);
- sine ("sin^2"): acceleration a sin^2(pi t / t_a), t_a = 2 v / a, same t_e and t_v.

Both turn triangular (no constant-velocity phase) when v cannot be reached: trapezoid when
v >= sqrt(a s_e), sine when v >= sqrt(a s_e / 2).

Several axes: asynchronous (each its own profile), synchronous (all end together: the leading
axis with the longest t_e sets t_e, the others move slower, with the smaller root of
v^2 - v a t_e + s a = 0), fully synchronous (common t_a and t_v: v_i = s_i / t_v, a_i = v_i / t_a,
or 2 v_i / t_a for the sine). `JerkLimitedPtp` is the time-optimal, synchronised motion under
velocity, acceleration and jerk limits, computed by ruckig.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

Shape = Literal["trapezoid", "sine"]
Sync = Literal["asynchronous", "synchronous", "full"]
SHAPES = ("trapezoid", "sine")
SYNCS = ("asynchronous", "synchronous", "full")


@dataclass(frozen=True)
class Profile:
    """Rest-to-rest motion of one axis: `distance` (>= 0) covered with cruise `velocity`, peak
    `acceleration`, acceleration time `t_a` and motion time `t_e`."""

    shape: Shape
    distance: float
    velocity: float
    acceleration: float
    t_a: float
    t_e: float

    @property
    def t_v(self) -> float:
        """Start of the deceleration."""
        return self.t_e - self.t_a

    @property
    def triangular(self) -> bool:
        return self.t_v <= self.t_a * (1 + 1e-12)

    def at(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at times t (clamped to [0, t_e])."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.t_e)
        if self.t_e == 0.0:
            zero = np.zeros_like(t)
            return zero, zero, zero
        accel = self._accelerating
        s1, v1, a1 = accel(t)
        s3, v3, a3 = accel(self.t_e - t)
        s2 = self.velocity * (t - 0.5 * self.t_a)
        rising, falling = t < self.t_a, t > self.t_v
        s = np.where(rising, s1, np.where(falling, self.distance - s3, s2))
        v = np.where(rising, v1, np.where(falling, v3, self.velocity))
        a = np.where(rising, a1, np.where(falling, -a3, 0.0))
        return s, v, a

    def _accelerating(self, t):
        """The acceleration phase from rest; the deceleration is its mirror image in time."""
        a, ta = self.acceleration, self.t_a
        if self.shape == "trapezoid":
            return 0.5 * a * t * t, a * t, np.full_like(t, a)
        w = 2.0 * math.pi / ta
        s = a * (t * t / 4.0 + ta * ta / (8.0 * math.pi**2) * (np.cos(w * t) - 1.0))
        v = a * (t / 2.0 - ta / (4.0 * math.pi) * np.sin(w * t))
        return s, v, a * np.sin(math.pi * t / ta) ** 2


def _check(distance: float, v_max: float, a_max: float) -> None:
    if not (math.isfinite(distance) and distance >= 0.0):
        raise ValueError(f"distance must be finite and >= 0, not {distance!r}")
    if not (math.isfinite(v_max) and v_max > 0.0 and math.isfinite(a_max) and a_max > 0.0):
        raise ValueError(f"velocity and acceleration limits must be positive, not {v_max!r}, {a_max!r}")


def _check_shape(shape: str) -> None:
    if shape not in SHAPES:
        raise ValueError(f"profile shape must be one of {SHAPES}, not {shape!r}")


def with_cruise(shape: Shape, distance: float, velocity: float, t_a: float) -> Profile:
    """The profile of `shape` that cruises at `velocity` after accelerating for `t_a`."""
    if distance == 0.0 or velocity == 0.0:
        return Profile(shape, 0.0, 0.0, 0.0, 0.0, 0.0)
    peak = (1.0 if shape == "trapezoid" else 2.0) * velocity / t_a
    return Profile(shape, distance, velocity, peak, t_a, distance / velocity + t_a)


def trapezoid(distance: float, v_max: float, a_max: float) -> Profile:
    """Fastest trapezoid; triangular with v = sqrt(a s_e) when v_max is out of reach."""
    _check(distance, v_max, a_max)
    v = min(v_max, math.sqrt(a_max * distance))
    return with_cruise("trapezoid", distance, v, v / a_max)


def sine(distance: float, v_max: float, a_max: float) -> Profile:
    """Fastest sin^2 profile; triangular with v = sqrt(a s_e / 2) when v_max is out of reach."""
    _check(distance, v_max, a_max)
    v = min(v_max, math.sqrt(a_max * distance / 2.0))
    return with_cruise("sine", distance, v, 2.0 * v / a_max)


def profile(shape: Shape, distance: float, v_max: float, a_max: float) -> Profile:
    _check_shape(shape)
    return (trapezoid if shape == "trapezoid" else sine)(distance, v_max, a_max)


def synchronous_velocity(shape: Shape, distance: float, a_max: float, t_e: float) -> float:
    """Cruise velocity that makes an axis end at t_e: the smaller root (the larger one would need
    2 t_a > t_e). Trapezoid: v^2 - v a t_e + s a = 0; sine: 2 v^2 - v a t_e + s a = 0."""
    if distance == 0.0:
        return 0.0
    if shape == "trapezoid":
        disc = a_max**2 * t_e**2 / 4.0 - distance * a_max
        return a_max * t_e / 2.0 - math.sqrt(max(disc, 0.0))
    disc = (a_max**2 * t_e**2 - 8.0 * distance * a_max) / 16.0
    return a_max * t_e / 4.0 - math.sqrt(max(disc, 0.0))


def axis_profiles(distances, v_max, a_max, shape: Shape = "trapezoid", sync: Sync = "full") -> list[Profile]:
    """Profiles for several axes moving |distances| at once."""
    _check_shape(shape)
    if sync not in SYNCS:
        raise ValueError(f"synchronisation must be one of {SYNCS}, not {sync!r}")
    s = np.abs(np.asarray(distances, dtype=float))
    v_max = np.broadcast_to(np.asarray(v_max, dtype=float), s.shape)
    a_max = np.broadcast_to(np.asarray(a_max, dtype=float), s.shape)
    alone = [profile(shape, float(si), float(vi), float(ai)) for si, vi, ai in zip(s, v_max, a_max)]
    if sync == "asynchronous" or not np.any(s > 0):
        return alone
    if sync == "synchronous":
        t_e = max(p.t_e for p in alone)
        out = []
        for p, ai in zip(alone, a_max):
            v = synchronous_velocity(shape, p.distance, float(ai), t_e)
            t_a = (1.0 if shape == "trapezoid" else 2.0) * v / float(ai)
            out.append(with_cruise(shape, p.distance, v, t_a) if v > 0 else p)
        return out
    t_a, t_v = full_sync_times(s, v_max, a_max, shape)
    return [with_cruise(shape, float(si), float(si) / t_v, t_a) for si in s]


def full_sync_times(s, v_max, a_max, shape: Shape = "trapezoid") -> tuple[float, float]:
    """Common (t_a, t_v) of the fastest fully synchronous motion.

    Every axis needs t_v >= s_i / v_max_i and t_v t_a >= k s_i / a_max_i (k = 1 trapezoid,
    2 sine). With the leading axis first in both, this is the lecture's rule (take its t_a and t_v);
    in general the fastest choice is t_v = max(V, sqrt(A)), t_a = A / t_v, so no axis exceeds its
    acceleration when another one leads the velocity.
    """
    k = 1.0 if shape == "trapezoid" else 2.0
    V = float(np.max(s / v_max))
    A = float(np.max(k * s / a_max))
    t_v = max(V, math.sqrt(A))
    return A / t_v, t_v


class JointProfilePtp:
    """A PTP in joint space timed by per-axis profiles: q(t) = q0 + sign_i s_i(t)."""

    def __init__(self, q0, q1, v_max, a_max, shape: Shape = "trapezoid", sync: Sync = "full") -> None:
        self.q0, self.q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
        delta = self.q1 - self.q0
        self.direction = np.sign(delta)
        self.profiles = axis_profiles(delta, v_max, a_max, shape, sync)
        self.duration = max((p.t_e for p in self.profiles), default=0.0)

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.asarray(t, dtype=float)
        if t.ndim == 1 and self.profiles and all(p.shape == "trapezoid" for p in self.profiles):
            s, v, a = trapezoids_at(self.profiles, t)
        else:
            cols = [p.at(t) for p in self.profiles]
            s, v, a = (np.stack([c[k] for c in cols], axis=-1) for k in range(3))
        return self.q0 + self.direction * s, self.direction * v, self.direction * a


def trapezoids_at(profiles: list[Profile], t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Profile.at of several trapezoid profiles at the times t (N,), all axes at once (N, n):
    its operations, element by element, so the same numbers."""
    distance, velocity, peak, t_a, t_e, t_v = (np.array(x) for x in zip(*[
        (p.distance, p.velocity, p.acceleration, p.t_a, p.t_e, p.t_v) for p in profiles]))
    t = np.minimum(np.maximum(t[:, None], 0.0), t_e)  # (np.clip)
    half = 0.5 * peak
    back = t_e - t
    rising, falling = t < t_a, t > t_v
    s = np.where(rising, half * t * t, np.where(falling, distance - half * back * back, velocity * (t - 0.5 * t_a)))
    v = np.where(rising, peak * t, np.where(falling, peak * back, velocity))
    a = np.where(rising, peak, np.where(falling, -peak, 0.0))
    still = t_e == 0.0  # Profile.at: at rest throughout
    if still.any():
        s, v, a = (np.where(still, 0.0, x) for x in (s, v, a))
    return s, v, a


class JerkLimitedPtp:
    """Time-optimal PTP under velocity, acceleration and jerk limits (ruckig), all axes synchronised.

    Phase synchronisation keeps the motion on the straight line in joint space, like the
    profile PTPs; where ruckig cannot do that it synchronises only the end time.
    """

    def __init__(self, q0, q1, v_max, a_max, j_max) -> None:
        import ruckig

        self.q0, self.q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
        n = len(self.q0)
        self._trajectory = ruckig.Trajectory(n)
        if np.allclose(self.q0, self.q1, rtol=0, atol=1e-12):
            self.duration = 0.0
            return
        inp = ruckig.InputParameter(n)
        inp.current_position, inp.target_position = self.q0.tolist(), self.q1.tolist()
        inp.current_velocity = inp.current_acceleration = [0.0] * n
        inp.target_velocity = inp.target_acceleration = [0.0] * n
        for name, limit in (("max_velocity", v_max), ("max_acceleration", a_max), ("max_jerk", j_max)):
            setattr(inp, name, np.broadcast_to(np.asarray(limit, dtype=float), (n,)).tolist())
        otg = ruckig.Ruckig(n)
        for mode in (ruckig.Synchronization.Phase, ruckig.Synchronization.Time):
            inp.synchronization = mode
            result = otg.calculate(inp, self._trajectory)
            if result in (ruckig.Result.Working, ruckig.Result.Finished):
                break
        else:  # invalid input is a caller's mistake: limits were validated before
            raise ValueError(f"ruckig could not plan the PTP: {result}")
        self.duration = float(self._trajectory.duration)

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if self.duration == 0.0:
            q = np.broadcast_to(self.q0, (len(t), len(self.q0))).copy()
            return q, np.zeros_like(q), np.zeros_like(q)
        rows = [self._trajectory.at_time(float(x)) for x in np.clip(t, 0.0, self.duration)]
        q, qd, qdd = (np.array([r[k] for r in rows]) for k in range(3))
        return q, qd, qdd
