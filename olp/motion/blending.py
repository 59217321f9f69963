"""Approximate positioning: a move that ends in a zone rounds the corner into the next move.

The blend leaves move a where its TCP enters the zone (the sphere of the zone radius around the
programmed corner) and joins move b where b's TCP leaves it. In between, both moves run on
together and are cross-faded with the quintic smoothstep w(sigma) (w', w'' = 0 at both ends):

    x(sigma) = (1 - w) x_a(u_a + sigma (1 - u_a)) + w x_b(sigma u_b)

so the blend meets both paths with equal tangent and curvature. Two Cartesian moves blend in
space (positions cross-faded, orientations slerped by w, then IK); every sample is a convex
combination of points inside the sphere, so the blend stays in the zone. A blend with a PTP (or
a joint-interpolated orientation) is made in joint space; there the TCP is checked against the
sphere and the zone shrunk until it fits. A PTP zone given as a fraction (KUKA C_PTP) is a joint-
space zone: f = 1 blends the last half of the PTP and the first half of the next move.

A zone larger than half of either neighbouring move is shrunk so neighbouring blends never
overlap, with a warning.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from olp.geometry import matrix_to_quat, quat_slerp, quat_to_matrix
from olp.motion.base import MoveLimits, MovePath
from olp.issues import Issue
from olp.motion.errors import MotionError
from olp.motion.rows import row_norms
from olp.motion.tracking import follow_path
from olp.robot.batch import flange_poses

MIN_ZONE = 1e-5  # m: smaller zones blend nothing
SHRINK = 0.8  # factor per try when a joint-space blend pokes out of its sphere
SHRINK_TRIES = 12
ZONE_SLACK = 1e-6  # m: joint-space blend ends come from interpolated joints, exact to about 1e-9
_SUBSTEPS = np.arange(17.0)  # of a crossing's bracket (np.linspace(lo, hi, 17))


@dataclass(frozen=True)
class Corner:
    """Blend from move a at u_a to move b at u_b; `radius` of the zone used (None: a fraction)."""

    u_a: float
    u_b: float
    radius: float | None
    in_space: bool


@dataclass
class Piece:
    """Consecutive samples of one chain: joints (M, n), TCP poses (M, 4, 4) in the base frame,
    the instruction they belong to and the limits that apply."""

    index: int
    q: np.ndarray
    tcp: np.ndarray
    limits: MoveLimits
    cartesian: bool
    is_blend: bool = False
    tangents: tuple = (None, None)  # unit joint-space directions at the first and last sample, if known
    tool: np.ndarray | None = None  # flange -> TCP


def smoothstep(s):
    s = np.asarray(s, dtype=float)
    return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)


@functools.lru_cache(maxsize=64)
def _fade(m: int) -> tuple[np.ndarray, np.ndarray]:
    """m blend parameters sigma evenly over [0, 1] and their weights w = smoothstep(sigma) (read-only)."""
    sigma = np.linspace(0.0, 1.0, m)
    w = smoothstep(sigma)
    sigma.flags.writeable = w.flags.writeable = False
    return sigma, w


def _zone_of(instruction) -> tuple[float | None, float | None]:
    return instruction.zone, getattr(instruction, "zone_fraction", None)


def wants_blend(instruction) -> bool:
    zone, fraction = _zone_of(instruction)
    return (zone is not None and zone >= MIN_ZONE) or bool(fraction)


def _crossing(dist_fn, lo: float, hi: float, radius: float, rising: bool) -> float:
    """u in [lo, hi] (a bracket one sample wide) where the distance crosses `radius`; rising:
    from inside to outside. Sixteen sub-steps, then linear between the two around the crossing."""
    u = _SUBSTEPS * ((hi - lo) / 16) + lo  # np.linspace(lo, hi, 17), its arithmetic
    u[-1] = hi
    d = dist_fn(u)
    outside = d > radius
    k = int(np.argmax(outside)) if rising else int(len(u) - 1 - np.argmax(outside[::-1]))
    i, j = (max(k - 1, 0), k) if rising else (k, min(k + 1, len(u) - 1))
    (ui, uj), (di, dj) = u[[i, j]].tolist(), d[[i, j]].tolist()
    if dj == di:
        return ui
    return min(max(ui + (radius - di) * (uj - ui) / (dj - di), ui), uj)


def _distance(move: MovePath, robot, corner):
    return lambda u: row_norms(move.position_at(u, robot) - corner)


def plan_corner(robot, a: MovePath, b: MovePath, warnings: list) -> Corner | None:
    """Where to leave a and join b, or None if a's zone blends nothing."""
    zone, fraction = _zone_of(a.instruction)
    in_space = a.blends_in_space and b.blends_in_space
    corner = a.corner
    dist_a, dist_b = _distance(a, robot, corner), _distance(b, robot, corner)
    if fraction:
        u_a = 1.0 - fraction / 2.0
        if b.kind == "joint":
            return Corner(u_a, fraction / 2.0, None, in_space)
        zone, half_a = dist_a(np.array([u_a, 0.5])).tolist()
        if zone < MIN_ZONE:
            return None
    else:
        half_a = float(dist_a(np.array([0.5]))[0])
    d_a, d_b = row_norms(a.tcp[:, :3, 3] - corner), row_norms(b.tcp[:, :3, 3] - corner)
    half_b = float(dist_b(np.array([0.5]))[0])
    reach_a = max(float(d_a[a.u >= 0.5].max(initial=0.0)), half_a)
    reach_b = max(float(d_b[b.u <= 0.5].max(initial=0.0)), half_b)
    radius = min(zone, reach_a, reach_b)
    if radius < MIN_ZONE:
        _warn(warnings, a, "zone_ignored", "the zone cannot round this corner: the TCP barely moves; "
              "the robot stops exactly")
        return None
    if radius < zone * (1 - 1e-6) and not fraction:
        _warn(warnings, a, "zone_shrunk", f"zone shrunk from {1000 * zone:.1f} mm to {1000 * radius:.1f} mm: "
              "it was larger than half of a neighbouring move", zone=zone, radius=radius)
    return _corner_at(a, b, radius, dist_a, dist_b, in_space, (half_a, half_b), (d_a, d_b))


def _corner_at(a, b, radius, dist_a, dist_b, in_space, halves=None, samples=None) -> Corner:
    """Entry into the zone on the second half of a, exit on the first half of b (`halves`: the
    distances from the corner at u = 0.5, `samples`: at the samples of a and b, if known)."""
    if halves is None:
        halves = (float(dist_a(np.array([0.5]))[0]), float(dist_b(np.array([0.5]))[0]))
    if samples is None:
        samples = row_norms(a.tcp[:, :3, 3] - a.corner), row_norms(b.tcp[:, :3, 3] - a.corner)
    half_a = a.u > 0.5
    u = np.concatenate([[0.5], a.u[half_a]])
    d = np.concatenate([[halves[0]], samples[0][half_a]])
    out = np.flatnonzero(d > radius)
    u_a = 0.5 if not out.size or out[-1] == len(u) - 1 else _crossing(dist_a, u[out[-1]], u[out[-1] + 1], radius, False)
    half_b = b.u < 0.5
    u = np.concatenate([b.u[half_b], [0.5]])
    d = np.concatenate([samples[1][half_b], [halves[1]]])
    out = np.flatnonzero(d > radius)
    u_b = 0.5 if not out.size or out[0] == 0 else _crossing(dist_b, u[out[0] - 1], u[out[0]], radius, True)
    return Corner(max(u_a, 0.5), min(u_b, 0.5), radius, in_space)


def _warn(warnings, move: MovePath, kind: str, message: str, **details) -> None:
    source = getattr(move.instruction, "source", None)
    warnings.append(Issue("warning", kind, message, move.index, source=source, details=details))


@functools.lru_cache(maxsize=256)
def merged_limits(a: MoveLimits, b: MoveLimits) -> MoveLimits:
    return MoveLimits(*(min(x, y) for x, y in zip(
        (a.tcp_speed, a.tcp_acceleration, a.orientation_speed, a.joint_velocity, a.joint_acceleration),
        (b.tcp_speed, b.tcp_acceleration, b.orientation_speed, b.joint_velocity, b.joint_acceleration))))


def blend(robot, a: MovePath, b: MovePath, corner: Corner, options, warnings: list) -> tuple[Corner, Piece] | None:
    """The blend piece (both end samples included), with the corner it used (perhaps shrunk);
    None if a joint-space blend does not fit into any zone (the robot stops at the corner)."""
    radius = corner.radius
    halves = samples = None  # the distances _corner_at needs: computed once if the zone shrinks
    for _ in range(SHRINK_TRIES):
        piece = _blend_piece(robot, a, b, corner, options)
        if corner.in_space or corner.radius is None:
            return corner, piece
        spread = row_norms(piece.tcp[:, :3, 3] - a.corner).max()
        if spread <= corner.radius + ZONE_SLACK:
            if corner.radius < radius:
                _warn(warnings, a, "zone_shrunk", f"zone shrunk from {1000 * radius:.1f} mm to "
                      f"{1000 * corner.radius:.1f} mm: the joint-space blend would leave it", radius=corner.radius)
            return corner, piece
        if halves is None:
            dist_a, dist_b = _distance(a, robot, a.corner), _distance(b, robot, a.corner)
            halves = float(dist_a(np.array([0.5]))[0]), float(dist_b(np.array([0.5]))[0])
            samples = row_norms(a.tcp[:, :3, 3] - a.corner), row_norms(b.tcp[:, :3, 3] - a.corner)
        corner = _corner_at(a, b, corner.radius * SHRINK, dist_a, dist_b, False, halves, samples)
    _warn(warnings, a, "zone_ignored", "no joint-space blend fits into the zone: the robot stops exactly")
    return None


def _blend_piece(robot, a: MovePath, b: MovePath, c: Corner, options) -> Piece:
    span_a = (1.0 - c.u_a) * (a.tcp.shape[0] - 1)
    span_b = c.u_b * (b.tcp.shape[0] - 1)
    tangents = (a.tangent_at(c.u_a, robot), b.tangent_at(c.u_b, robot))  # w' = 0: leaves and joins tangentially
    turn = np.degrees(np.arccos(min(max(float(tangents[0] @ tangents[1]), -1.0), 1.0)))
    m = int(max(16, 2 * np.ceil(span_a + span_b) + 1, np.ceil(turn) + 1))  # a sample per degree of turn
    sigma, w = _fade(m)
    ua, ub = c.u_a + sigma * (1.0 - c.u_a), sigma * c.u_b
    limits = merged_limits(a.limits, b.limits)
    cartesian = a.kind == "cartesian" or b.kind == "cartesian"
    if not c.in_space:
        q = (1 - w)[:, None] * a.q_at(ua) + w[:, None] * b.q_at(ub)
        return Piece(b.index, q, flange_poses(robot.chain, q) @ a.tool, limits, cartesian, True, tangents, a.tool)
    ta, tb = a.geometry.matrices(ua), b.geometry.matrices(ub)
    tcp = np.zeros_like(ta)
    tcp[:, :3, 3] = (1 - w)[:, None] * ta[:, :3, 3] + w[:, None] * tb[:, :3, 3]
    quats = matrix_to_quat(np.concatenate([ta[:, :3, :3], tb[:, :3, :3]]))  # both ends' in one call
    tcp[:, :3, :3] = quat_to_matrix(quat_slerp(quats[:m], quats[m:], w))
    tcp[:, 3, 3] = 1.0
    try:
        q = follow_path(robot, tcp, a.tool, a.q_at(c.u_a), sigma, checks=options.checks)
    except MotionError as error:
        error.message = f"in the blend into the next move: {error.message}"
        error.fraction = None
        raise
    return Piece(b.index, q, tcp, limits, cartesian, True, tangents, a.tool)


def trimmed(move: MovePath, u_in: float, u_out: float, robot) -> Piece | None:
    """The samples of a move strictly between its blends (its own ends included where it stops)."""
    gap = 0.3 * (move.u[1] - move.u[0])  # no sliver of an interval next to a blend's end sample
    keep = (move.u > u_in + gap) & (move.u < u_out - gap)
    keep[0] |= u_in == 0.0
    keep[-1] |= u_out == 1.0
    if not keep.any():
        return None
    ends = (move.tangent_at(0.0, robot) if u_in == 0.0 else None, move.tangent_at(1.0, robot) if u_out == 1.0 else None)
    return Piece(move.index, move.q[keep], move.tcp[keep], move.limits, move.kind == "cartesian", False, ends,
                 move.tool)


def chain_pieces(robot, moves: list[MovePath], options, warnings: list) -> list[list[Piece]]:
    """Pieces of blended chains: consecutive moves joined by their zones; a corner that cannot
    be blended splits the chain (the robot stops there)."""
    chains, current = [], []
    u_in = 0.0
    for k, move in enumerate(moves):
        nxt = moves[k + 1] if k + 1 < len(moves) else None
        corner = plan_corner(robot, move, nxt, warnings) if nxt is not None else None
        blended = None if corner is None else blend(robot, move, nxt, corner, options, warnings)
        if blended is None:
            piece = trimmed(move, u_in, 1.0, robot)
            current += [piece] if piece else []
            chains.append(current)
            current, u_in = [], 0.0
            continue
        corner, piece_blend = blended
        piece = trimmed(move, u_in, corner.u_a, robot)
        if piece is None and current and current[-1].is_blend:
            # two blends meet in the middle of this move: keep one sample there (the exact one)
            last = current[-1]
            current[-1] = Piece(last.index, last.q[:-1], last.tcp[:-1], last.limits, last.cartesian, True,
                                (last.tangents[0], None), last.tool)
        current += ([piece] if piece else []) + [piece_blend]
        u_in = corner.u_b
    return chains

