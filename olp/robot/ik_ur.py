"""Closed-form inverse kinematics for arms built like the Universal Robots (UR-type).

The structure, recognised from the URDF chain at q = 0 (never typed twice): axes 2, 3 and 4
parallel (direction y), axis 1 and axis 5 perpendicular to them, axes 5 and 6 meeting in a point W
and perpendicular. No spherical wrist, so OPW does not apply; the arm is solved with the
product-of-exponentials form F = E1(q1) ... E6(q6) M0 in sub-problems:

1. W is fixed by the flange pose and moved by joints 1-4 only; joints 2-4 keep its offset along
   y, so the offset along the rotated y fixes q1 (two roots: shoulder left/right).
2. The component of axis 6 along the rotated y depends on q5 alone (two roots: wrist up/down).
3. q6 turns a known vector onto another about axis 6; the sum of the parallel joints' angles
   follows from the orientation.
4. A point on axis 4 is then known and the parallel axes 2 and 3 are a planar two-link arm
   (two roots: elbow up/down); q4 completes the sum.

Eight branches. At the wrist singularity (axis 6 parallel to axes 2-4) q6 takes the hint and the
parallel joints take the rest.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from olp.robot import native
from olp.robot.kinematics import Chain, closest_points, wrap_angle

TOL = 1e-9  # geometric tolerance for recognising the structure
SINGULAR = 1e-9  # |sin| of the wrist angle under which q6 is free


class NotUr(Exception):
    """The chain is not UR-type; the message says why."""


_wrap, _closest_points = wrap_angle, closest_points


_SKEW: dict[bytes, np.ndarray] = {}


def _skew_t(axis) -> np.ndarray:
    """K^T with v @ K^T = axis x v (np.cross is slow on small arrays); a handful of axes, cached."""
    key = axis.tobytes()
    found = _SKEW.get(key)
    if found is None:
        x, y, z = axis
        found = _SKEW[key] = np.array([[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]])
    return found


def _rotate(axis, angle, v):
    """Rodrigues: the vectors v (N, 3) turned about the unit `axis` (3,) by `angle` (N,)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return v * c + (v @ _skew_t(axis)) * s + (v @ axis)[:, None] * axis * (1.0 - c)


def _rotate_fixed(axis, angle, w):
    """A fixed vector w (3,) turned about `axis` by each `angle` (N,): w + s (a x w) + (1 - c)(a (a.w) - w)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return w + s * np.cross(axis, w) + (1.0 - c) * (axis * (axis @ w) - w)


def _angle_about(axis, u, v):
    """The angle turning u onto v about `axis` (both projected onto the plane normal to it)."""
    return np.arctan2(np.sum((u @ _skew_t(axis)) * v, axis=1), np.sum(u * v, axis=1) - (u @ axis) * (v @ axis))


@dataclass(frozen=True)
class UrGeometry:
    """Axis points o (6, 3) and unit directions a (6, 3) at q = 0 in the base frame, the flange
    pose m0 at q = 0, and the derived constants."""

    o: np.ndarray
    a: np.ndarray
    m0: np.ndarray
    y: np.ndarray  # direction of the parallel axes 2-4
    signs: np.ndarray  # a_i . y for axes 2, 3, 4 (+1 or -1)
    offset: float  # (W - o1) . y: W's fixed offset along the parallel axes
    wrist_in_flange: np.ndarray  # W in the flange frame
    axis6_in_flange: np.ndarray
    upper_arm: np.ndarray  # o3 - o2 and o4 - o3 across the parallel axes
    forearm: np.ndarray

    @cached_property
    def scalar(self) -> dict:
        """The constants `solve` needs, as plain floats."""
        a, y = self.a, self.y
        m0_inv = np.linalg.inv(self.m0)
        vec = lambda v: [float(x) for x in v]  # noqa: E731
        big_a, big_b = float(y @ a[5]), float(y @ np.cross(a[4], a[5]))
        return {
            "o": [vec(p) for p in self.o], "a": [vec(d) for d in a], "y": vec(y), "x1": vec(np.cross(a[0], y)),
            "w_f": vec(self.wrist_in_flange), "a6_f": vec(self.axis6_in_flange),
            "phase5": math.atan2(big_b, big_a),
            "m0": [vec(r) for r in self.m0[:3, :3]], "m0_inv": [vec(r) for r in m0_inv[:3, :3]],
            "m0_inv_t": vec(m0_inv[:3, 3]), "o45": vec(self.o[3] - self.o[4]),
            "l2": float(np.linalg.norm(self.upper_arm)), "l3": float(np.linalg.norm(self.forearm)),
            "gamma0": float(_angle_about(y, self.upper_arm[None], self.forearm[None])[0]),
            "upper": vec(self.upper_arm), "fore": vec(self.forearm), "signs": [float(s) for s in self.signs],
        }

    @cached_property
    def native_constants(self) -> list[float]:
        """`scalar` as the compiled kernel reads it (olp/robot/_ikkernel.c, ur_solve_one): 86 numbers."""
        c = self.scalar
        flat = [x for p in c["o"] for x in p] + [x for d in c["a"] for x in d] + c["y"] + c["x1"] + c["w_f"]
        flat += c["a6_f"] + [c["phase5"]] + [x for r in c["m0"] for x in r] + [x for r in c["m0_inv"] for x in r]
        flat += c["m0_inv_t"] + c["o45"] + [c["l2"], c["l3"], c["gamma0"]] + c["upper"] + c["fore"] + c["signs"]
        return flat + [float(self.offset)]

    @cached_property
    def native(self):
        """The constants for the compiled kernel (olp.robot.native): made once, when it is first used."""
        return native.kernel.kernel(None, ur=self.native_constants)

    def __getstate__(self) -> dict:
        """Pickled and copied without the compiled kernel's constants (made again where they are used)."""
        state = dict(self.__dict__)
        state.pop("native", None)
        return state

    @classmethod
    def from_chain(cls, chain: Chain) -> "UrGeometry":
        if chain.dof != 6 or any(j.type not in ("revolute", "continuous") for j in chain.joints):
            raise NotUr("needs six revolute joints")
        frames, flange = chain.fk_frames(np.zeros(6))
        a = np.array([f[:3, :3] @ j.axis for f, j in zip(frames, chain.joints)])
        a /= np.linalg.norm(a, axis=1, keepdims=True)
        o = np.array([f[:3, 3] for f in frames])
        y = a[1]
        if np.linalg.norm(np.cross(a[2], y)) > TOL or np.linalg.norm(np.cross(a[3], y)) > TOL:
            raise NotUr("axes 2, 3 and 4 are not parallel")
        if abs(a[0] @ y) > TOL or abs(a[4] @ y) > TOL:
            raise NotUr("axes 1 and 5 are not perpendicular to axes 2-4")
        if abs(a[4] @ a[5]) > TOL:
            raise NotUr("axes 5 and 6 are not perpendicular")
        meet = _closest_points(o[4], a[4], o[5], a[5])
        if meet is None or np.linalg.norm(meet[0] - meet[1]) > TOL:
            raise NotUr("axes 5 and 6 do not intersect")
        w0 = meet[0]

        def across(v):  # the part of v normal to the parallel axes
            return v - (v @ y) * y

        upper, fore = across(o[2] - o[1]), across(o[3] - o[2])
        if np.linalg.norm(upper) < TOL or np.linalg.norm(fore) < TOL:
            raise NotUr("the parallel axes 2-4 do not form a two-link arm")
        inv = np.linalg.inv(flange)
        return cls(o=o, a=a, m0=flange, y=y, signs=np.sign(a[1:4] @ y), offset=float((w0 - o[0]) @ y),
                   wrist_in_flange=inv[:3, :3] @ w0 + inv[:3, 3], axis6_in_flange=flange[:3, :3].T @ a[5],
                   upper_arm=upper, forearm=fore)


# Branch order of the 8 solutions: (q1 root, q5 root, q3 root), each +1 / -1.
BRANCH_SIGNS = tuple(itertools.product((1.0, -1.0), (1.0, -1.0), (1.0, -1.0)))


def _apply(rot, v):
    """rot (M, 3, 3) times v (M, 3)."""
    return np.matmul(rot, v[:, :, None])[:, :, 0]


def solve_batch(geo: UrGeometry, matrices: np.ndarray, q6_hint=None) -> tuple[np.ndarray, np.ndarray]:
    """All 8 branches for flange poses (N, 4, 4): joints (N, 8, 6) wrapped to (-pi, pi], valid (N, 8).

    Unreachable entries are NaN; joint limits are not applied here. At the wrist singularity q6
    takes `q6_hint` (N,) or 0. Each stage doubles the rows (its two roots) instead of looping.
    """
    mats = np.asarray(matrices, dtype=float).reshape(-1, 4, 4)
    n = len(mats)
    kernel = native.kernel
    if kernel is not None:  # pose by pose with `solve`'s operations, compiled (within a few ulp)
        hint = np.zeros(n) if q6_hint is None else np.broadcast_to(np.asarray(q6_hint, float), (n,))
        out, ok = np.empty((n, 8, 6)), np.empty((n, 8), dtype=bool)
        kernel.ur_solve_batch(geo.native, np.ascontiguousarray(mats), np.ascontiguousarray(hint), out, ok)
        return out, ok
    hint = np.zeros(n) if q6_hint is None else _wrap(np.broadcast_to(np.asarray(q6_hint, float), (n,)))
    o, a, y = geo.o, geo.a, geo.y
    x1 = np.cross(a[0], y)  # with y, spans the plane normal to axis 1
    m0_rot, m0_inv = geo.m0[:3, :3], np.linalg.inv(geo.m0)

    # 1. q1 from W's offset along the rotated y: two roots -> rows (k1, n)
    rot, pos = mats[:, :3, :3], mats[:, :3, 3]
    r = _apply(rot, np.broadcast_to(geo.wrist_in_flange, (n, 3))) + pos - o[0]
    ca, sa = r @ y, r @ x1
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = geo.offset / np.hypot(ca, sa)
    ok = np.tile(np.abs(ratio) <= 1.0 + 1e-12, 2)
    spread = np.arccos(np.clip(ratio, -1.0, 1.0))
    q1 = np.concatenate([np.arctan2(sa, ca) + spread, np.arctan2(sa, ca) - spread])
    rot, pos, hint = np.concatenate([rot, rot]), np.concatenate([pos, pos]), np.tile(hint, 2)
    y1 = _rotate_fixed(a[0], q1, y)

    # 2. q5: axis 6 along the rotated y is A cos q5 + B sin q5 -> rows (k5, k1, n)
    big_a, big_b = y @ a[5], y @ np.cross(a[4], a[5])
    axis6 = _apply(rot, np.broadcast_to(geo.axis6_in_flange, (2 * n, 3)))
    # the angle between axis 6 and the parallel axes (A, B is a unit pair: axis 5 is normal to both);
    # atan2, not acos, which loses half the digits near the wrist singularity where they align
    spread5 = np.arctan2(np.linalg.norm(np.cross(axis6, y1), axis=1), np.sum(axis6 * y1, axis=1))
    free = np.tile(np.abs(np.sin(spread5)) < SINGULAR, 2)
    q5 = np.arctan2(big_b, big_a) + np.concatenate([spread5, -spread5])
    q1, ok, hint = np.tile(q1, 2), np.tile(ok, 2), np.tile(hint, 2)
    rot, pos, y1 = np.concatenate([rot, rot]), np.concatenate([pos, pos]), np.concatenate([y1, y1])
    m = 4 * n

    # 3. q6 turns v = Q^T y onto u = R5(q5)^T y (Q = R1(q1)^T R R0^T); then the parallel joints'
    #    sum phi from R_y(phi) = Q R6(q6)^T R5(q5)^T, read off on x1
    v = np.matmul(rot.transpose(0, 2, 1), y1[:, :, None])[:, :, 0] @ m0_rot.T
    u = _rotate_fixed(a[4], -q5, y)
    q6 = np.where(free, hint, _angle_about(a[5], v, u))
    t = _rotate(a[5], -q6, _rotate_fixed(a[4], -q5, x1))
    t = _rotate(a[0], -q1, _apply(rot, t @ m0_rot))
    phi = _angle_about(y, np.broadcast_to(x1, (m, 3)), t)

    # 4. a point on axis 4 (joints 4-6 undone from the flange), then the planar two-link arm of
    #    axes 2 and 3: two roots -> rows (k3, k5, k1, n)
    p = o[4] + _rotate_fixed(a[4], -q5, o[3] - o[4])
    p = o[5] + _rotate(a[5], -q6, p - o[5])
    p = _apply(rot, p @ m0_inv[:3, :3].T + m0_inv[:3, 3]) + pos
    reach = _rotate(a[0], -q1, p - o[0]) + o[0] - o[1]
    reach = reach - (reach @ y)[:, None] * y
    l2, l3 = np.linalg.norm(geo.upper_arm), np.linalg.norm(geo.forearm)
    cos3 = (np.sum(reach * reach, axis=1) - l2 * l2 - l3 * l3) / (2.0 * l2 * l3)
    ok = np.tile(ok & (np.abs(cos3) <= 1.0 + 1e-12), 2)
    gamma0 = _angle_about(y, geo.upper_arm[None], geo.forearm[None])[0]
    spread3 = np.arccos(np.clip(cos3, -1.0, 1.0))
    theta3 = np.concatenate([spread3, -spread3]) - gamma0
    reach = np.concatenate([reach, reach])
    elbow = geo.upper_arm + _rotate_fixed(y, theta3, geo.forearm)
    theta2 = _angle_about(y, elbow, reach)
    s2, s3, s4 = geo.signs
    q = np.column_stack([np.tile(q1, 2), s2 * theta2, s3 * theta3, s4 * (np.tile(phi, 2) - theta2 - theta3),
                         np.tile(q5, 2), np.tile(q6, 2)])
    # rows (k3, k5, k1, n) -> (n, k1, k5, k3): the branch index (k1 * 2 + k5) * 2 + k3
    q = _wrap(q).reshape(2, 2, 2, n, 6).transpose(3, 2, 1, 0, 4).reshape(n, 8, 6)
    ok = ok.reshape(2, 2, 2, n).transpose(3, 2, 1, 0).reshape(n, 8)
    q[~ok] = np.nan
    return q, ok


def solve(geo: UrGeometry, matrix, q6_hint: float = 0.0) -> list[tuple[int, tuple[float, ...]]]:
    """All reachable branches for one flange pose (4x4): [(branch index, q wrapped to (-pi, pi])].

    The same sub-problems as `solve_batch` in plain floats: for one pose numpy's per-call cost
    would be most of the time. The compiled kernel where it is built (olp.robot.native): the same
    operations in C."""
    kernel = native.kernel
    if kernel is not None:
        found = kernel.ur_solve(geo.native, matrix, float(q6_hint))
        if found is not None:
            return found
    c = geo.scalar
    rot = [[float(matrix[i][j]) for j in range(3)] for i in range(3)]
    pos = [float(matrix[i][3]) for i in range(3)]
    o, a, y, x1 = c["o"], c["a"], c["y"], c["x1"]
    r = _sub(_add(_mv(rot, c["w_f"]), pos), o[0])
    ca, sa = _dot(r, y), _dot(r, x1)
    rho = math.hypot(ca, sa)
    if rho == 0.0 or abs(geo.offset / rho) > 1.0 + 1e-12:
        return []
    spread1 = math.acos(max(-1.0, min(1.0, geo.offset / rho)))
    axis6 = _mv(rot, c["a6_f"])
    out = []
    for k1, q1 in enumerate((math.atan2(sa, ca) + spread1, math.atan2(sa, ca) - spread1)):
        c1, s1 = math.cos(q1), math.sin(q1)
        y1 = _turn(a[0], c1, s1, y)
        # the angle between axis 6 and the parallel axes by atan2 (acos loses half the digits
        # near the wrist singularity, where they align)
        spread5 = math.atan2(math.sqrt(_dot(*[_cross(axis6, y1)] * 2)), _dot(axis6, y1))
        v = _mv(c["m0"], _mtv(rot, y1))
        for k5, q5 in enumerate((c["phase5"] + spread5, c["phase5"] - spread5)):
            c5, s5 = math.cos(q5), math.sin(q5)
            u = _turn(a[4], c5, -s5, y)
            q6 = _wrap_float(q6_hint) if abs(math.sin(spread5)) < SINGULAR else _angle(a[5], v, u)
            c6, s6 = math.cos(q6), math.sin(q6)
            t = _turn(a[5], c6, -s6, _turn(a[4], c5, -s5, x1))
            t = _turn(a[0], c1, -s1, _mv(rot, _mtv(c["m0"], t)))
            phi = _angle(y, x1, t)
            p = _add(o[4], _turn(a[4], c5, -s5, c["o45"]))
            p = _add(o[5], _turn(a[5], c6, -s6, _sub(p, o[5])))
            p = _add(_mv(rot, _add(_mv(c["m0_inv"], p), c["m0_inv_t"])), pos)
            reach = _sub(_add(_turn(a[0], c1, -s1, _sub(p, o[0])), o[0]), o[1])
            along = _dot(reach, y)
            reach = [reach[i] - along * y[i] for i in range(3)]
            cos3 = (_dot(reach, reach) - c["l2"] ** 2 - c["l3"] ** 2) / (2.0 * c["l2"] * c["l3"])
            if abs(cos3) > 1.0 + 1e-12:
                continue
            spread3 = math.acos(max(-1.0, min(1.0, cos3)))
            for k3, theta3 in enumerate((spread3 - c["gamma0"], -spread3 - c["gamma0"])):
                elbow = _add(c["upper"], _turn(y, math.cos(theta3), math.sin(theta3), c["fore"]))
                theta2 = _angle(y, elbow, reach)
                s2, s3, s4 = c["signs"]
                q = (q1, s2 * theta2, s3 * theta3, s4 * (phi - theta2 - theta3), q5, q6)
                out.append(((k1 * 2 + k5) * 2 + k3, tuple(_wrap_float(v) for v in q)))
    return out


# -- plain-float vector helpers for `solve` ---------------------------------------------------


def _wrap_float(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _dot(u, v) -> float:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _add(u, v):
    return [u[0] + v[0], u[1] + v[1], u[2] + v[2]]


def _sub(u, v):
    return [u[0] - v[0], u[1] - v[1], u[2] - v[2]]


def _cross(u, v):
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def _mv(m, v):
    return [m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]]


def _mtv(m, v):
    return [m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2], m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2]]


def _turn(k, c: float, s: float, v):
    """Rodrigues with the angle's cosine and sine given."""
    kv, cross = _dot(k, v) * (1.0 - c), _cross(k, v)
    return [v[i] * c + cross[i] * s + k[i] * kv for i in range(3)]


def _angle(k, u, v) -> float:
    return math.atan2(_dot(k, _cross(u, v)), _dot(u, v) - _dot(u, k) * _dot(v, k))
