"""Closed-form inverse kinematics for ortho-parallel arms with a spherical wrist (OPW).

The arm's geometry is derived from the URDF chain at q = 0, never typed twice: axis 1 vertical
through the base origin, axes 2 and 3 horizontal and parallel, axes 4-6 meeting in the wrist centre.
The wrist centre fixes q1..q3 (a planar two-link problem after removing q1, with a lateral offset b),
the orientation fixes q4..q6 (a z-y-z Euler problem in a basis built from the wrist axes).
Eight branches: shoulder front/back x elbow up/down x wrist noflip/flip.
"""

from __future__ import annotations

import itertools
import math
from bisect import bisect_right as bisect
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from olp.robot import native
from olp.robot.kinematics import Chain, closest_points, wrap_angle

TOL = 1e-9  # geometric tolerance for recognising the structure


class NotOpw(Exception):
    """The chain is not ortho-parallel with a spherical wrist; the message says why."""


_wrap, _closest_points = wrap_angle, closest_points


def _nested(m: np.ndarray) -> tuple:
    return tuple(tuple(float(x) for x in row) for row in m)


@dataclass(frozen=True)
class OpwGeometry:
    """What the closed form needs, in the base frame of the arm at q = 0."""

    s1: float  # axis 1 = s1 * z
    s2: float  # axis 2 = s2 * y
    s3: float
    shoulder: complex  # axis 2 in the arm plane, x + i z
    upper_arm: complex  # axis 2 -> axis 3
    forearm: complex  # axis 3 -> wrist centre
    lateral: float  # y of the wrist centre in the arm plane (the OPW "b")
    wrist_in_flange: np.ndarray  # wrist centre in the flange frame
    basis: np.ndarray  # columns e5 x e4, e5, e4: the wrist becomes Rz(q4) Ry(q5) Rz(sigma q6)
    post_wrist: np.ndarray  # F5 F6 Fend: rotation folded out of the wrist
    sigma: float  # axis 6 = sigma * axis 4 at q5 = 0
    wrist_pre: tuple  # G = basis^T R_j4(0)^T as nested tuples: W = G Ry(-theta23) Rz(-q1') R P
    wrist_post: tuple  # P = post_wrist^T basis

    @property
    def upper_arm_length(self) -> float:
        return abs(self.upper_arm)

    @property
    def forearm_length(self) -> float:
        return abs(self.forearm)

    @property
    def beta_diff(self) -> float:
        return math.atan2(self.forearm.imag, self.forearm.real) - math.atan2(self.upper_arm.imag, self.upper_arm.real)

    @property
    def elbow_stretched(self) -> float:
        """The planar elbow angle v at which the arm is stretched (wrist centre on the upper-arm line)."""
        return float(np.angle(self.upper_arm) - np.angle(self.forearm))

    @cached_property
    def scalars(self) -> tuple:
        """The constants of the closed form as plain floats, in the order `_solve_one` unpacks them."""
        w, p, g = self.wrist_in_flange, self.wrist_post, self.wrist_pre
        l2, l3 = self.upper_arm_length, self.forearm_length
        return (float(w[0]), float(w[1]), float(w[2]), self.lateral, *p[0], *p[1], *p[2], *g[0], *g[1], *g[2],
                l2 * l2, l3 * l3, 2.0 * l2 * l3, self.shoulder.real, self.shoulder.imag,
                self.upper_arm.real, self.upper_arm.imag, self.forearm.real, self.forearm.imag,
                self.beta_diff, self.s1, self.s2, self.s3, self.sigma)

    @cached_property
    def native(self):
        """The constants for the compiled kernel (olp.robot.native): made once, when it is first used."""
        return native.kernel.kernel(self.scalars)

    def __getstate__(self) -> dict:
        """Pickled and copied without the compiled kernel's constants (made again where they are used)."""
        state = dict(self.__dict__)
        state.pop("native", None)
        return state

    @classmethod
    def from_chain(cls, chain: Chain) -> "OpwGeometry":
        if chain.dof != 6 or any(j.type not in ("revolute", "continuous") for j in chain.joints):
            raise NotOpw("needs six revolute joints")
        frames, flange = chain.fk_frames(np.zeros(6))
        dirs = [f[:3, :3] @ j.axis for f, j in zip(frames, chain.joints)]
        points = [f[:3, 3] for f in frames]
        z, y = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])
        if abs(abs(dirs[0] @ z) - 1) > TOL or np.hypot(*points[0][:2]) > TOL:
            raise NotOpw("axis 1 is not the vertical axis through the base origin")
        if abs(abs(dirs[1] @ y) - 1) > TOL or abs(abs(dirs[2] @ y) - 1) > TOL:
            raise NotOpw("axes 2 and 3 are not parallel to y at q = 0")
        meet = _closest_points(points[3], dirs[3], points[4], dirs[4])
        if meet is None or np.linalg.norm(meet[0] - meet[1]) > TOL:
            raise NotOpw("axes 4 and 5 do not intersect")
        centre = meet[0]
        off6 = centre - points[5]
        if np.linalg.norm(off6 - (off6 @ dirs[5]) * dirs[5]) > TOL:
            raise NotOpw("axis 6 does not pass through the wrist centre")
        rot = lambda m: m[:3, :3]  # noqa: E731
        e4 = chain.joints[3].axis
        f5, f6 = rot(chain.fixed[4]), rot(chain.fixed[5])
        e5 = f5 @ chain.joints[4].axis
        e6 = f5 @ f6 @ chain.joints[5].axis
        if abs(e4 @ e5) > TOL or abs(e6 @ e5) > TOL or abs(abs(e4 @ e6) - 1) > TOL:
            raise NotOpw("the wrist axes are not 4 perpendicular to 5, 6 parallel to 4 at q5 = 0")
        xz = lambda p: complex(p[0], p[2])  # noqa: E731
        if abs(xz(points[2]) - xz(points[1])) < TOL or abs(xz(centre) - xz(points[2])) < TOL:
            raise NotOpw("the upper arm or the forearm has no length")
        basis = np.column_stack([np.cross(e5, e4), e5, e4])
        return cls(
            s1=float(np.sign(dirs[0] @ z)), s2=float(np.sign(dirs[1] @ y)), s3=float(np.sign(dirs[2] @ y)),
            shoulder=xz(points[1]), upper_arm=xz(points[2]) - xz(points[1]), forearm=xz(centre) - xz(points[2]),
            lateral=float(centre[1]),
            wrist_in_flange=(np.linalg.inv(flange) @ np.append(centre, 1.0))[:3],
            basis=basis,
            post_wrist=f5 @ f6 @ rot(chain.end), sigma=float(np.sign(e4 @ e6)),
            wrist_pre=_nested(basis.T @ rot(frames[3]).T),
            wrist_post=_nested((f5 @ f6 @ rot(chain.end)).T @ basis),
        )


# Branch order of the 8 solutions: (shoulder, elbow, wrist) signs. Shoulder +1 = front (wrist centre
# in front of axis 1), elbow -1 = up (the -acos root: A3 beyond the stretched angle), wrist +1 = the
# q5 >= 0 root in the wrist basis.
BRANCH_SIGNS = tuple(itertools.product((1.0, -1.0), (-1.0, 1.0), (1.0, -1.0)))


def _solve_block(geo: "OpwGeometry", rot, pos, q4_hint, dest: np.ndarray, ok: np.ndarray) -> None:
    """The closed form for a block of m poses (rot[i][j], pos[i]: (m,) arrays): writes the 8 branches
    into dest (8, 6, m) and their reachability into ok (8, m). The same operations in the same order
    as `_solve_one`, so the same numbers (unreachable entries are computed, and masked by the caller).

    Sines and cosines come from the geometry (dot and cross products) wherever possible: fewer
    transcendental calls is what makes the batch fast. Where no pose of the block is at a wrist
    singularity the q4 hint is not consulted (the same values, fewer passes).
    """
    atan2, sqrt, arccos, hypot = np.arctan2, np.sqrt, np.arccos, np.hypot
    w = geo.wrist_in_flange
    cx = pos[0] + rot[0][0] * w[0] + rot[0][1] * w[1] + rot[0][2] * w[2]
    cy = pos[1] + rot[1][0] * w[0] + rot[1][1] * w[1] + rot[1][2] * w[2]
    cz = pos[2] + rot[2][0] * w[0] + rot[2][1] * w[1] + rot[2][2] * w[2]
    b = geo.lateral
    rho2 = cx * cx + cy * cy
    reach_ok = rho2 >= b * b - 1e-15
    radius = sqrt(np.maximum(rho2 - b * b, 0.0))
    inv_rho2 = 1.0 / np.maximum(rho2, 1e-300)
    # H = R P (P = post_wrist^T basis): only columns 0 and 2 of the wrist matrix are needed.
    p, g = geo.wrist_post, geo.wrist_pre
    h00 = rot[0][0] * p[0][0] + rot[0][1] * p[1][0] + rot[0][2] * p[2][0]
    h10 = rot[1][0] * p[0][0] + rot[1][1] * p[1][0] + rot[1][2] * p[2][0]
    h20 = rot[2][0] * p[0][0] + rot[2][1] * p[1][0] + rot[2][2] * p[2][0]
    h02 = rot[0][0] * p[0][2] + rot[0][1] * p[1][2] + rot[0][2] * p[2][2]
    h12 = rot[1][0] * p[0][2] + rot[1][1] * p[1][2] + rot[1][2] * p[2][2]
    h22 = rot[2][0] * p[0][2] + rot[2][1] * p[1][2] + rot[2][2] * p[2][2]
    l2, l3 = geo.upper_arm_length, geo.forearm_length
    sx, sz = geo.shoulder.real, geo.shoulder.imag
    ux, uz, fx, fz = geo.upper_arm.real, geo.upper_arm.imag, geo.forearm.real, geo.forearm.imag
    beta_diff, s1, s2, s3, sigma = geo.beta_diff, geo.s1, geo.s2, geo.s3, geo.sigma
    hint_c = hint_s = None
    pi = math.pi
    index = 0
    for shoulder_sign in (1.0, -1.0):
        r = shoulder_sign * radius
        # (cx, cy) = Rz(phi) (r, b): the arm plane's angle phi without calling atan2 twice.
        cphi, sphi = (cx * r + cy * b) * inv_rho2, (cy * r - cx * b) * inv_rho2
        q1 = dest[index, 0]
        np.multiply(atan2(sphi, cphi), s1, out=q1)
        px, pz = r - sx, cz - sz
        p2 = px * px + pz * pz
        cos_elbow = (p2 - l2 * l2 - l3 * l3) / (2.0 * l2 * l3)
        reach = reach_ok & (np.abs(cos_elbow) <= 1.0 + 1e-12)
        elbow = arccos(np.clip(cos_elbow, -1.0, 1.0))
        inv_p2 = 1.0 / np.maximum(p2, 1e-300)
        # K = Rz(-phi) H
        k00, k10, k20 = cphi * h00 + sphi * h10, -sphi * h00 + cphi * h10, h20
        k02, k12, k22 = cphi * h02 + sphi * h12, -sphi * h02 + cphi * h12, h22
        for elbow_sign in (-1.0, 1.0):
            v = _wrap(elbow_sign * elbow - beta_diff)
            cv, sv = np.cos(v), np.sin(v)
            # e = upper arm + e^{iv} forearm has the length of p; u rotates e onto p.
            ex, ez = ux + cv * fx - sv * fz, uz + sv * fx + cv * fz
            cu, su = (px * ex + pz * ez) * inv_p2, (pz * ex - px * ez) * inv_p2
            row, flipped = dest[index], dest[index + 1]
            if index % 4:
                row[0] = q1
            np.multiply(atan2(su, cu), -s2, out=row[1])
            np.multiply(v, -s3, out=row[2])
            # Ry(-theta) with theta = s2 q2 + s3 q3 = -(u + v), then W = G Ry(-theta) K.
            ct, st = cu * cv - su * sv, su * cv + cu * sv
            m00, m10, m20 = ct * k00 + st * k20, k10, -st * k00 + ct * k20
            m02, m12, m22 = ct * k02 + st * k22, k12, -st * k02 + ct * k22
            w00 = g[0][0] * m00 + g[0][1] * m10 + g[0][2] * m20
            w10 = g[1][0] * m00 + g[1][1] * m10 + g[1][2] * m20
            w20 = g[2][0] * m00 + g[2][1] * m10 + g[2][2] * m20
            w02 = g[0][0] * m02 + g[0][1] * m12 + g[0][2] * m22
            w12 = g[1][0] * m02 + g[1][1] * m12 + g[1][2] * m22
            w22 = g[2][0] * m02 + g[2][1] * m12 + g[2][2] * m22
            # W = Rz(q4) Ry(q5) Rz(sigma q6): column 2 is (c4 s5, s4 s5, c5).
            sin5 = hypot(w02, w12)
            singular = sin5 < 1e-12
            q4, q5, q6 = row[3], row[4], row[5]
            atan2(sin5, w22, out=q5)
            if singular.any():  # q4 keeps the hint there
                if hint_c is None:
                    hint_c, hint_s = np.cos(q4_hint), np.sin(q4_hint)
                inv5 = 1.0 / np.maximum(sin5, 1e-300)
                c4, s4 = np.where(singular, hint_c, w02 * inv5), np.where(singular, hint_s, w12 * inv5)
                q4[...] = np.where(singular, q4_hint, atan2(w12, w02))
            else:
                inv5 = 1.0 / sin5
                c4, s4 = w02 * inv5, w12 * inv5
                atan2(w12, w02, out=q4)
            # q6 from the residual Ry(-q5) Rz(-q4) W keeps FK(IK) exact near the singularity.
            np.multiply(atan2(-s4 * w00 + c4 * w10, w22 * (c4 * w00 + s4 * w10) - sin5 * w20), sigma, out=q6)
            # The flipped wrist: q4 + pi, -q5, q6 + pi (pi * sign(a) is copysign(pi, a)).
            flipped[:3] = row[:3]
            np.subtract(q4, pi * np.sign(q4 + 1e-300), out=flipped[3])
            np.negative(q5, out=flipped[4])
            np.subtract(q6, pi * np.sign(q6 + 1e-300), out=flipped[5])
            if singular.any():
                flipped[3] = np.where(singular, q4_hint, flipped[3])
                flipped[5] = np.where(singular, q6, flipped[5])
            ok[index] = ok[index + 1] = reach
            index += 2


def solve(geo: "OpwGeometry", matrix, q4_hint: float = 0.0) -> list[tuple[int, tuple[float, ...]]]:
    """All reachable branches for one flange pose (4x4): [(branch index, q wrapped to (-pi, pi])].
    The compiled kernel where it is built (olp.robot.native), else `_solve_one`: the same answers."""
    hint = (float(q4_hint) + math.pi) % (2.0 * math.pi) - math.pi
    kernel = native.kernel
    if kernel is not None:
        found = kernel.opw_solve(geo.native, matrix, hint)
        if found is not None:
            return found
    if type(matrix) is np.ndarray and matrix.dtype == np.float64:
        rows = matrix.tolist()
    else:
        rows = [[float(matrix[i][j]) for j in range(4)] for i in range(3)]
    return _solve_one(geo.scalars, rows, hint)


def _solve_one(constants, rows, hint) -> list[tuple[int, tuple[float, ...]]]:
    """`_solve` for one pose in plain floats (the same operations in the same order, so the same
    numbers; unreachable branches are skipped, not computed). `rows`: the 4x4's first three rows."""
    (w0, w1, w2, b, p00, p01, p02, p10, p11, p12, p20, p21, p22, g00, g01, g02, g10, g11, g12, g20, g21, g22,
     l2sq, l3sq, l2l3x2, sx, sz, ux, uz, fx, fz, beta_diff, s1, s2, s3, sigma) = constants
    (r00, r01, r02, x), (r10, r11, r12, y), (r20, r21, r22, z) = rows[0][:4], rows[1][:4], rows[2][:4]
    atan2, hypot, copysign, pi, two_pi = math.atan2, math.hypot, math.copysign, math.pi, 2.0 * math.pi
    cx = x + r00 * w0 + r01 * w1 + r02 * w2
    cy = y + r10 * w0 + r11 * w1 + r12 * w2
    cz = z + r20 * w0 + r21 * w1 + r22 * w2
    rho2 = cx * cx + cy * cy
    out: list = []
    if not rho2 >= b * b - 1e-15:
        return out
    radius = rho2 - b * b
    radius = math.sqrt(radius if radius > 0.0 else 0.0)
    inv_rho2 = 1.0 / (rho2 if rho2 > 1e-300 else 1e-300)
    h00 = r00 * p00 + r01 * p10 + r02 * p20
    h10 = r10 * p00 + r11 * p10 + r12 * p20
    h20 = r20 * p00 + r21 * p10 + r22 * p20
    h02 = r00 * p02 + r01 * p12 + r02 * p22
    h12 = r10 * p02 + r11 * p12 + r12 * p22
    h22 = r20 * p02 + r21 * p12 + r22 * p22
    hint_c = hint_s = None
    index = -2
    for shoulder_sign in (1.0, -1.0):
        r = shoulder_sign * radius
        cphi, sphi = (cx * r + cy * b) * inv_rho2, (cy * r - cx * b) * inv_rho2
        px, pz = r - sx, cz - sz
        p2 = px * px + pz * pz
        cos_elbow = (p2 - l2sq - l3sq) / l2l3x2
        if not abs(cos_elbow) <= 1.0 + 1e-12:
            index += 4
            continue
        q1 = s1 * atan2(sphi, cphi)
        elbow = math.acos(-1.0 if cos_elbow < -1.0 else 1.0 if cos_elbow > 1.0 else cos_elbow)
        inv_p2 = 1.0 / (p2 if p2 > 1e-300 else 1e-300)
        k00, k10, k20 = cphi * h00 + sphi * h10, -sphi * h00 + cphi * h10, h20
        k02, k12, k22 = cphi * h02 + sphi * h12, -sphi * h02 + cphi * h12, h22
        for elbow_sign in (-1.0, 1.0):
            index += 2
            v = (elbow_sign * elbow - beta_diff + pi) % two_pi - pi
            cv, sv = math.cos(v), math.sin(v)
            ex, ez = ux + cv * fx - sv * fz, uz + sv * fx + cv * fz
            cu, su = (px * ex + pz * ez) * inv_p2, (pz * ex - px * ez) * inv_p2
            q2, q3 = -s2 * atan2(su, cu), -s3 * v
            ct, st = cu * cv - su * sv, su * cv + cu * sv
            m00, m10, m20 = ct * k00 + st * k20, k10, -st * k00 + ct * k20
            m02, m12, m22 = ct * k02 + st * k22, k12, -st * k02 + ct * k22
            w00 = g00 * m00 + g01 * m10 + g02 * m20
            w10 = g10 * m00 + g11 * m10 + g12 * m20
            w20 = g20 * m00 + g21 * m10 + g22 * m20
            w02 = g00 * m02 + g01 * m12 + g02 * m22
            w12 = g10 * m02 + g11 * m12 + g12 * m22
            w22 = g20 * m02 + g21 * m12 + g22 * m22
            sin5 = hypot(w02, w12)
            q5 = atan2(sin5, w22)
            if sin5 < 1e-12:  # wrist singular: q4 keeps the hint
                if hint_c is None:
                    hint_c, hint_s = math.cos(hint), math.sin(hint)
                c4, s4, q4 = hint_c, hint_s, hint
            else:
                inv5 = 1.0 / sin5
                c4, s4, q4 = w02 * inv5, w12 * inv5, atan2(w12, w02)
            q6 = sigma * atan2(-s4 * w00 + c4 * w10, w22 * (c4 * w00 + s4 * w10) - sin5 * w20)
            out.append((index, (q1, q2, q3, q4, q5, q6)))
            if sin5 < 1e-12:
                out.append((index + 1, (q1, q2, q3, hint, -q5, q6)))
            else:
                # the flipped wrist: q4 + pi, -q5, q6 + pi (pi * sign(a) is copysign(pi, a))
                out.append((index + 1, (q1, q2, q3, q4 - copysign(pi, q4 + 1e-300), -q5,
                                        q6 - copysign(pi, q6 + 1e-300))))
    return out


def solve_batch(geo: "OpwGeometry", matrices: np.ndarray, q4_hint=None) -> tuple[np.ndarray, np.ndarray]:
    """All 8 branches for flange poses (N, 4, 4): joints (N, 8, 6) wrapped to (-pi, pi], valid (N, 8).

    Unreachable entries are NaN. Joint limits are not applied here.
    At a wrist singularity q4 takes `q4_hint` (N,) or 0 and q6 takes the rest.
    The compiled kernel where it is built (olp.robot.native), else `_solve_block` in numpy.
    """
    mats = np.asarray(matrices, dtype=float).reshape(-1, 4, 4)
    n = mats.shape[0]
    hint = np.zeros(n) if q4_hint is None else _wrap(np.broadcast_to(np.asarray(q4_hint, float), (n,)))
    kernel = native.kernel
    if kernel is not None:
        out, ok = np.empty((n, 8, 6)), np.empty((n, 8), dtype=bool)
        kernel.opw_solve_batch(geo.native, np.ascontiguousarray(mats), np.ascontiguousarray(hint), out, ok)
        return out, ok
    out = np.empty((8, 6, n))
    ok = np.zeros((8, n), dtype=bool)
    # Chunks small enough for the CPU cache: numpy is memory-bound on long temporaries.
    for start in range(0, n, _CHUNK):
        part = slice(start, min(start + _CHUNK, n))
        block = np.ascontiguousarray(mats[part].transpose(1, 2, 0))  # (4, 4, m): rows of contiguous columns
        dest = np.empty((8, 6, part.stop - start))
        _solve_block(geo, block[:3, :3], block[:3, 3], hint[part], dest, ok[:, part])
        out[:, :, part] = dest
    out = out.transpose(2, 0, 1)
    out[~ok.T] = np.nan
    return out, ok.T


_CHUNK = 8192  # measured best of 512..16384 on a 2-core machine (the answers do not depend on it)


def expand_turns(q, lower, upper, tol: float = 1e-10) -> list[tuple[float, ...]]:
    """Every q + 2 pi k (per axis) inside the limits: the extra turns of axes with range over 360 deg."""
    return turns_of(q, turn_axes(lower, upper, tol))


_TWO_PI = 2.0 * math.pi


def turn_axes(lower, upper, tol: float = 1e-10) -> tuple:
    """Per axis what `turns_of` needs; depends only on the robot: compute once. For a finite axis:
    a table over (-pi, pi] (where the closed forms put their values) of the whole turns (as 2 pi k)
    that bring a value inside the limits, `cuts` and `offsets` (`offsets[bisect(cuts, value)]`, None
    within 1e-9 of a point where the set changes or outside the table; a float where it is one turn),
    then the limits and the
    limits widened by `tol` for the values the table leaves to the exact rule."""
    axes = []
    for lo, hi in zip(lower, upper):
        lo, hi = float(lo), float(hi)
        if not (math.isfinite(lo) and math.isfinite(hi)):
            axes.append(None)  # a continuous axis: its turns are endless
            continue
        lo_t, hi_t = lo - tol, hi + tol
        axes.append((*_turn_table(lo, hi, lo_t, hi_t), lo, hi, lo_t, hi_t))
    return tuple(axes)


def _turn_table(lo: float, hi: float, lo_t: float, hi_t: float) -> tuple[list[float], list]:
    edge, margin = math.pi + 1e-6, 1e-9
    cuts: list[float] = [-edge]
    offsets: list = [None]
    if hi - lo > 16.0 * _TWO_PI:  # (a table of that many turns gains nothing)
        return cuts, offsets + [None]
    points = sorted(b - _TWO_PI * k for k in range(-10, 11) for b in (lo_t, lo, hi, hi_t)
                    if -edge < b - _TWO_PI * k < edge)
    for point in points + [edge + margin]:
        start = point - margin
        if start > cuts[-1]:  # a stretch with one set of turns, none on a limit
            mid = 0.5 * (cuts[-1] + start)
            k = math.ceil((lo_t - mid) / _TWO_PI)
            found = []
            while mid + _TWO_PI * k <= hi_t:
                found.append(_TWO_PI * k)
                k += 1
            cuts.append(start)
            offsets.append(found[0] if len(found) == 1 else tuple(found))  # one turn: a float
        if point + margin > cuts[-1]:
            cuts.append(point + margin)
            offsets.append(None)
    return cuts, offsets + [None]


def turns_of(q, axes) -> list[tuple[float, ...]]:
    """`expand_turns` with the limits prepared by `turn_axes`: the same values in the same order."""
    return turns_of_each((q,), (None,), axes)[0]


def turns_of_each(solutions, labels, axes) -> tuple[list[tuple[float, ...]], list]:
    """`turns_of` for several solutions at once: (every turn of each, in order; its label, repeated).
    The per-axis options of a value: every q + 2 pi k within the limits widened by their tolerance,
    clamped to the limits; from the axis's table where it has them (then no clamping is needed)."""
    rows: list = []
    out_labels: list = []
    add_row, add_label = rows.append, out_labels.append
    ceil, isfinite, two_pi, product = math.ceil, math.isfinite, _TWO_PI, itertools.product
    seen: list = [None] * len(axes)  # per axis the last value and its option (the closed forms share
    options: list = [None] * len(axes)  # q1 among four solutions, q2 and q3 between two: same objects)
    for q, label in zip(solutions, labels):
        row: list | None = []
        multi = -1  # the axis with several turns (-2: more than one such axis)
        for j, value in enumerate(q):
            if value is seen[j]:
                found = options[j]
                if found is None:
                    row = None
                    break
                if found.__class__ is list:
                    multi = j if multi == -1 else -2
                row.append(found)
                continue
            seen[j] = value
            options[j] = None
            axis = axes[j]
            if axis is not None:
                found = axis[1][bisect(axis[0], value)]  # (None for NaN: it sorts after every cut)
                if found.__class__ is float:  # the one turn
                    options[j] = found = value + found
                    row.append(found)
                    continue
                if found is not None:
                    if found:
                        multi = j if multi == -1 else -2
                        options[j] = found = [value + offset for offset in found]
                        row.append(found)
                        continue
                    row = None
                    break
            if not isfinite(value):
                row = None
                break
            if axis is None:  # a continuous axis: its turns are endless, the value stands
                options[j] = value
                row.append(value)
                continue
            _, _, lo, hi, lo_t, hi_t = axis
            k = ceil((lo_t - value) / two_pi)
            values = []
            while value + two_pi * k <= hi_t:
                v = value + two_pi * k
                v = lo if lo > v else v  # min(max(v, lo), hi), with the same pick among equals
                values.append(hi if hi < v else v)
                k += 1
            if not values:
                row = None
                break
            if len(values) > 1:
                multi = j if multi == -1 else -2
                options[j] = values
                row.append(values)
            else:
                options[j] = values[0]
                row.append(values[0])
        if row is None:
            continue
        if multi == -1:
            add_row(tuple(row))
            add_label(label)
            continue
        if multi >= 0:
            head, tail = tuple(row[:multi]), tuple(row[multi + 1:])
            for v in row[multi]:
                add_row((*head, v, *tail))
                add_label(label)
            continue
        for turned in product(*[x if type(x) is list else (x,) for x in row]):
            add_row(turned)
            add_label(label)
    return rows, out_labels
