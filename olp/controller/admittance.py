"""The admittance law of lead-through (`olp.controller.leadthrough`), on plain arrays.

Per Cartesian direction the operator's wrench at the TCP (force N, torque N m, world axes) drives
a twist (m/s, rad/s, world axes, at the TCP):

    M dv/dt + D v + K x = P w        (M, D, K diagonal 6-vectors, x the offset from the anchor)

integrated semi-implicitly, one control cycle at a time (`velocity`). P (`projection`) keeps the
directions the mode lets move: all of them ('free', 'floating'), translation, rotation, one
axis, a plane. The held directions are pulled back to the anchor pose (`hold`), so the TCP does
not creep off the axis through the linearisation; K is zero but in the floating mode, where
springs pull the TCP back to the anchor along the chosen frame's directions (`spring`). With no
wrench a twist below `REST_TWIST` is exactly zero: the arm stays where it was released.
"""

from __future__ import annotations

import numpy as np

from olp.geometry import matrix_to_rotvec

MODES = ("free", "translation", "rotation", "axis", "plane", "floating")
DEFAULT_MASS = (10.0, 10.0, 10.0, 0.2, 0.2, 0.2)  # kg, kg m^2
DEFAULT_DAMPING = (100.0, 100.0, 100.0, 2.0, 2.0, 2.0)  # N s/m, N m s/rad
DEFAULT_FLOATING_STIFFNESS = (2000.0, 2000.0, 2000.0, 50.0, 50.0, 50.0)  # N/m, N m/rad
HOLD_GAIN = 20.0  # 1/s: how fast the held directions are pulled back to the anchor
REST_TWIST = 1e-6  # m/s (rad/s) under which a released arm is at rest
REST_OFFSET = 1e-9  # m (rad) of held-direction error ignored at rest


def vec6(value, name) -> np.ndarray:
    """Six non-negative numbers (x y z rx ry rz) from six or one; ValueError naming `name`."""
    v = np.broadcast_to(np.asarray(value, dtype=float), (6,)).copy()
    if not np.all(np.isfinite(v)) or np.any(v < 0):
        raise ValueError(f"{name} must be six non-negative numbers")
    return v


def unit(v, name) -> np.ndarray:
    """`v` scaled to length 1; ValueError naming `name` if it is (nearly) zero."""
    v = np.asarray(v, dtype=float).reshape(3)
    n = float(np.linalg.norm(v))
    if not n > 1e-12:
        raise ValueError(f"{name} must be a non-zero 3-vector")
    return v / n


def gains(mass, damping, stiffness, mode: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M, D and K as 6-vectors from six numbers or one each; K None: zero, or in the floating
    mode `DEFAULT_FLOATING_STIFFNESS`. ValueError for a negative or a zero mass."""
    mass = vec6(mass, "mass")
    if np.any(mass <= 0):
        raise ValueError("mass must be positive")
    if stiffness is None:
        stiffness = DEFAULT_FLOATING_STIFFNESS if mode == "floating" else 0.0
    return mass, vec6(damping, "damping"), vec6(stiffness, "stiffness")


def projection(mode: str, rotation, axis: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """6x6 projection onto the twist directions `mode` lets move (world axes). `rotation()`
    gives the rotation to world of the frame `axis` and `normal` are given in (asked only for
    the 'axis' and 'plane' modes)."""
    p = np.zeros((6, 6))
    if mode in ("free", "floating"):
        return np.eye(6)
    if mode == "translation":
        p[:3, :3] = np.eye(3)
    elif mode == "rotation":
        p[3:, 3:] = np.eye(3)
    elif mode == "axis":
        d = rotation() @ axis
        p[:3, :3] = np.outer(d, d)
    elif mode == "plane":
        n = rotation() @ normal
        p[:3, :3] = np.eye(3) - np.outer(n, n)
    return p


def offset(tcp: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """The TCP's offset from the anchor (both world 4x4): translation (m), rotation vector (rad)."""
    return np.concatenate([tcp[:3, 3] - anchor[:3, 3], matrix_to_rotvec(tcp[:3, :3] @ anchor[:3, :3].T)])


def spring(stiffness: np.ndarray, rotation: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """The floating springs' pull (world axes) for an offset from the anchor; `stiffness` is per
    direction of the frame whose rotation to world is `rotation`."""
    r = rotation
    local = np.concatenate([r.T @ offset[:3], r.T @ offset[3:]])
    pull = stiffness * local
    return np.concatenate([r @ pull[:3], r @ pull[3:]])


def velocity(twist, wrench, pull, proj, mass, damping, dt: float) -> np.ndarray:
    """The twist one cycle `dt` later: semi-implicit Euler of M dv/dt = w - K x - D v in the
    directions `proj` lets move (`pull` = K x), exactly zero at rest."""
    v = (mass * twist + dt * (wrench - pull)) / (mass + dt * damping)
    v = proj @ v
    if not np.any(wrench) and not np.any(np.abs(pull) > 1e-9) and not np.any(np.abs(v) > REST_TWIST):
        v = np.zeros(6)
    return v


def hold(proj: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """The twist that pulls the held directions (those `proj` keeps still) back to the anchor;
    zero once they are there."""
    held = (np.eye(6) - proj) @ offset
    if not np.any(np.abs(held) > REST_OFFSET):
        return np.zeros(6)
    return -HOLD_GAIN * held


def decelerate(twist: np.ndarray, linear: float, angular: float, dt: float) -> None:
    """Bring the twist's speed down by `linear` (m/s^2) and its turn rate by `angular` (rad/s^2)
    over `dt`, each along the direction it has (in place)."""
    for part, rate in ((slice(0, 3), linear), (slice(3, 6), angular)):
        size = float(np.linalg.norm(twist[part]))
        twist[part] *= max(size - rate * dt, 0.0) / size if size > 0.0 else 0.0
