"""A guided twist as the joints of one control cycle (`olp.controller.leadthrough`): the joint
velocities by damped least squares, slowed down near a singularity, and the fractions of the
step that keep every joint inside its software limits and the monitored points (TCP, flange)
under the T1 speed cap.

The TCP twist (world axes) becomes the flange's twist in the robot base (the base where its
track has it), then joint velocities dq = J^T (J J^T + lambda^2 I)^-1 xi; lambda grows from 0 to
`MAX_DAMPING` as the smallest singular value of J falls under `SINGULAR_SIGMA`, and the speed is
scaled by that value's ratio to it (at least `MIN_SCALE`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olp.controller.jog_values import CAP_MARGIN

SINGULAR_SIGMA = 0.05  # smallest singular value under which damping and slow-down begin
MAX_DAMPING = 0.05  # lambda at a singularity (damped least squares)
MIN_SCALE = 0.05  # speed scale at a singularity


@dataclass(frozen=True)
class Step:
    """The joints one cycle of a guided twist reaches, and how much of the commanded step that is."""

    q_next: np.ndarray
    step: np.ndarray  # q_next - q
    scale: float  # the share of the commanded step taken (singularity, limits, speed cap)
    saturation: float  # the speed cap's share alone (1: the cap did not cut it): the twist saturates with it
    blocking: tuple[int, bool] | None  # (axis, at its upper limit) whose software limit cut the step


def joint_step(robot, base, q, tcp, twist, dt: float, margin: float, points, cap: float | None) -> Step:
    """The step from q one cycle `dt` of the TCP twist (world) takes: `joint_velocity`, then cut
    by `limit_scale` (margin rad) and by `speed_scale` (the monitored `points`, the cap m/s)."""
    dq, singular = joint_velocity(robot, base, q, tcp, twist)
    step = dq * dt * singular
    limit, blocking = limit_scale(robot, margin, q, step)
    step = step * limit
    q_next = q + step
    speed = speed_scale(points, cap, dt, q, q_next)
    if speed < 1.0:
        step = step * speed
        q_next = q + step
    return Step(q_next, step, singular * (limit * min(speed, 1.0)), speed, blocking)


class StepCheck:
    """The guard's verdict on each step of a guided arm (singularities, collisions): the
    assessment of where the arm stands is kept from the step that brought it there."""

    def __init__(self) -> None:
        self.looked = None  # the guard's Assessment of the joints the arm stands at

    def verdict(self, guard, q, q_next):
        """The guard's verdict on going from q to q_next (None: allowed)."""
        if self.looked is None or not np.array_equal(self.looked.q, q):
            self.looked = guard.assess(q, singular=True)
        after = guard.assess(q_next, singular=True)
        verdict = guard.verdict(self.looked, after)
        if verdict is None:
            self.looked = after
        return verdict


def joint_velocity(robot, base: np.ndarray, q, tcp: np.ndarray, twist) -> tuple[np.ndarray, float]:
    """Joint velocities for a TCP twist (world), by damped least squares, and the speed scale
    near singularities. `base`: the robot base in world, `tcp`: the TCP at q in world (4x4)."""
    rb = base[:3, :3]
    v, w = rb.T @ twist[:3], rb.T @ twist[3:]
    flange = robot.fk_matrix(q)
    lever = rb.T @ (tcp[:3, 3] - base[:3, 3]) - flange[:3, 3]
    xi = np.concatenate([v - np.cross(w, lever), w])  # the flange's twist, robot base axes
    jac = robot.jacobian(q)
    sigma = np.linalg.svd(jac, compute_uv=False)
    smallest = float(sigma[-1]) if len(sigma) >= 6 else 0.0
    ratio = min(smallest / SINGULAR_SIGMA, 1.0)
    lam2 = (1.0 - ratio ** 2) * MAX_DAMPING ** 2
    dq = jac.T @ np.linalg.solve(jac @ jac.T + lam2 * np.eye(6), xi)
    return dq, max(ratio, MIN_SCALE)


def limit_scale(robot, margin: float, q, step) -> tuple[float, tuple[int, bool] | None]:
    """The fraction of `step` that keeps every joint `margin` (rad) inside its limits, and the
    (axis, at the upper limit) that would cross first."""
    lo, hi = robot.lower + margin, robot.upper - margin
    scale, axis = 1.0, None
    for i, s in enumerate(step):
        if s > 0 and q[i] + s > hi[i]:
            room = max(hi[i] - q[i], 0.0)
        elif s < 0 and q[i] + s < lo[i]:
            room = max(q[i] - lo[i], 0.0)
        else:
            continue
        f = room / abs(s)
        if f < scale:
            scale, axis = f, (i, bool(s > 0))
    return scale, axis


def speed_scale(points, cap: float | None, dt: float, q, q_next) -> float:
    """Fraction of the step from q to q_next (one cycle `dt`) that keeps the monitored points
    (`points(q)`: world positions, TCP first) under the speed cap (m/s; None: no cap)."""
    if cap is None:
        return 1.0
    moved = float(np.linalg.norm(points(q_next) - points(q), axis=1).max())
    allowed = CAP_MARGIN * cap * dt
    return 1.0 if moved <= allowed else allowed / moved
