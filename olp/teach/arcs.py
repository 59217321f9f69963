"""Which moves follow a run of points: straight stretches as LIN, circular ones as CIRC (circles
fitted within the tolerance), the rest as SPLINE, each checked against the points it replaces.

A tessellated circle (a pipe's rim, a round cut-out) has its vertices on the circle and its
chords inside it; it is recognised as an arc when the vertices lie within the tolerance of one
circle, and the CIRC then follows the true round edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.geometry import CollinearPointsError, circle_through_points
from olp.motion.curves import CubicCurve
from olp.teach.edges import segment_distances
from olp.teach.polyline import resample_indices

MOTIONS = ("auto", "lin", "spline")
MAX_SWEEP = math.radians(120.0)  # per CIRC: slerp turns the tool with the arc well below 180 deg
MIN_ARC_POINTS = 5  # fewer points give no evidence of a circle
MIN_ARC_SWEEP = math.radians(10.0)
WEAK_LINE_CHORDS = 3
WEAK_ARC_SWEEP = math.radians(30.0)


@dataclass(frozen=True)
class MoveSpec:
    """A move over a run: `kind` LIN, CIRC or SPLINE and the run point indices it goes to
    (CIRC: auxiliary point, end point); it starts where the move before ended."""

    kind: str
    targets: tuple[int, ...]


@dataclass(frozen=True)
class FitSettings:
    tolerance: float = 5e-5  # m: largest distance of the path from the points it replaces
    angular: float = math.radians(5.0)  # rad: largest orientation change between kept points
    motion: str = "auto"  # 'auto' (LIN, CIRC, SPLINE), 'lin' (LIN only), 'spline'
    circles: bool = True  # 'auto' may use CIRC
    splines: bool = True  # 'auto' may use SPLINE
    max_sweep: float = MAX_SWEEP

    def __post_init__(self) -> None:
        if self.motion not in MOTIONS:
            raise ValueError(f"motion must be one of {MOTIONS}, not {self.motion!r}")
        if not (self.tolerance > 0 and self.angular > 0):
            raise ValueError("tolerances must be positive")


def fit_moves(points: np.ndarray, rotations: np.ndarray, closed: bool, settings: FitSettings) -> list[MoveSpec]:
    """Moves from points[0] through the run (points (N, 3), tool rotations (N, 3, 3))."""
    points = np.asarray(points, dtype=float)
    z = np.asarray(rotations)[:, :, 2]
    if settings.motion == "lin":
        return [MoveSpec("LIN", (int(k),)) for k in _keep(points, z, 0, len(points) - 1, settings)[1:]]
    if settings.motion == "spline":
        return _spline_or_lines(points, rotations, 0, len(points) - 1, settings)
    if closed and settings.circles:
        whole = _whole_circle(points, settings)
        if whole is not None:
            return _arc_moves(points, rotations, whole, settings)
    moves: list[MoveSpec] = []
    pieces = _segment(points, settings)
    k = 0
    while k < len(pieces):
        kind, i, j = pieces[k]
        last = k
        while settings.splines and last + 1 < len(pieces) and _weak(points, pieces[last]) and \
                _weak(points, pieces[last + 1]):
            last += 1
        if last > k:  # short chords and slight arcs in a row: a free curve
            moves += _spline_or_lines(points, rotations, i, pieces[last][2], settings)
            k = last + 1
            continue
        if kind == "arc":
            moves += _arc_moves(points, rotations, (i, j), settings)
        else:
            moves += [MoveSpec("LIN", (int(t),)) for t in _keep(points, z, i, j, settings)[1:]]
        k += 1
    return moves


def _weak(points, piece) -> bool:
    """A piece that is no evidence of a line or a circle by itself: a few chords, or an arc of
    a small sweep (a tessellated free curve falls apart into such pieces)."""
    kind, i, j = piece
    if kind == "line":
        return j - i <= WEAK_LINE_CHORDS
    return _sweep(points, i, j) < WEAK_ARC_SWEEP


# -- segmentation ---------------------------------------------------------------------------------


def _segment(points: np.ndarray, settings: FitSettings) -> list[tuple[str, int, int]]:
    """Greedy split into ('line' | 'arc', first, last) pieces, each as long as it fits."""
    n = len(points) - 1
    out = []
    i = 0
    while i < n:
        j_line = i + 1
        while j_line + 1 <= n and _line_fits(points, i, j_line + 1, settings.tolerance):
            j_line += 1
        j_arc = i
        if settings.circles:
            j = i + MIN_ARC_POINTS - 1
            while j <= n and _arc_fits(points, i, j, settings.tolerance) is not None:
                j_arc = j
                j += 1
        if j_arc > j_line and _sweep(points, i, j_arc) >= MIN_ARC_SWEEP:
            out.append(("arc", i, j_arc))
            i = j_arc
        else:
            out.append(("line", i, j_line))
            i = j_line
    return out


def _line_fits(points, i: int, j: int, tolerance: float) -> bool:
    chord = points[j] - points[i]
    length = float(np.linalg.norm(chord))
    if length <= 1e-12:
        return False
    axis = chord / length
    rel = points[i:j + 1] - points[i]
    along = rel @ axis
    off = np.linalg.norm(rel - along[:, None] * axis, axis=1)
    return bool(np.all(off <= tolerance) and np.all(np.diff(along) > -tolerance))


def _arc_fits(points, i: int, j: int, tolerance: float):
    """The circle through points i, middle and j if every point i..j lies within `tolerance`
    of it and they go round it in order; else None."""
    m = _middle(points, i, j)
    try:
        circle = circle_through_points(points[i], points[m], points[j])
    except CollinearPointsError:
        return None
    centre, normal = np.asarray(circle.center), np.asarray(circle.normal)
    rel = points[i:j + 1] - centre
    height = rel @ normal
    radial = np.linalg.norm(rel - height[:, None] * normal, axis=1) - circle.radius
    if np.any(np.abs(height) > tolerance) or np.any(np.abs(radial) > tolerance):
        return None
    angles = np.array([circle.angle_of(p) for p in points[i:j + 1]])
    angles[0], angles[-1] = 0.0, circle.sweep  # the ends exactly, whatever the rounding
    if np.any(np.diff(angles) <= 0):
        return None
    return circle


def _middle(points, i: int, j: int) -> int:
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points[i:j + 1], axis=0), axis=1))])
    m = i + int(np.argmin(np.abs(s - s[-1] / 2)))
    return min(max(m, i + 1), j - 1)


def _sweep(points, i: int, j: int) -> float:
    circle = _arc_fits(points, i, j, np.inf)
    return 0.0 if circle is None else circle.sweep


def _whole_circle(points: np.ndarray, settings: FitSettings):
    """(0, n) if a closed run is one circle within the tolerance."""
    n = len(points) - 1
    if n < 6:
        return None
    a, b, c = points[0], points[n // 3], points[2 * n // 3]
    try:
        circle = circle_through_points(a, b, c)
    except CollinearPointsError:
        return None
    rel = points - np.asarray(circle.center)
    normal = np.asarray(circle.normal)
    height = rel @ normal
    radial = np.linalg.norm(rel - height[:, None] * normal, axis=1) - circle.radius
    if np.all(np.abs(height) <= settings.tolerance) and np.all(np.abs(radial) <= settings.tolerance):
        return (0, n)
    return None


# -- moves ------------------------------------------------------------------------------------


def _keep(points, z, i: int, j: int, settings: FitSettings) -> np.ndarray:
    """Indices i..j to stop at: the chord stays within the tolerance, the tool axis turns less
    than the angular tolerance between them."""
    local = resample_indices(points[i:j + 1], settings.tolerance, settings.angular, z[i:j + 1])
    return local + i


def _arc_moves(points, rotations, span: tuple[int, int], settings: FitSettings) -> list[MoveSpec]:
    i, j = span
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points[i:j + 1], axis=0), axis=1))])
    total = s[-1]
    # sweep of the whole span from the arc length (the chords are within tolerance of the circle)
    closed = np.linalg.norm(points[j] - points[i]) < 1e-9
    circle = _arc_fits(points, i, j, settings.tolerance) if not closed else None
    radius = circle.radius if circle is not None else _radius_of_loop(points[i:j + 1])
    sweep = total / max(radius, 1e-12)
    parts = max(1, math.ceil(sweep / settings.max_sweep - 1e-9), 2 if closed else 1)
    bounds = [i + int(np.argmin(np.abs(s - total * k / parts))) for k in range(parts + 1)]
    moves: list[MoveSpec] = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        moves += _arc_piece(points, rotations, a, b, settings)
    return moves


def _radius_of_loop(points) -> float:
    centre = points[:-1].mean(axis=0)
    return float(np.mean(np.linalg.norm(points[:-1] - centre, axis=1)))


def _arc_piece(points, rotations, a: int, b: int, settings: FitSettings) -> list[MoveSpec]:
    """CIRC from a to b, split while the slerped orientation strays from the points' own."""
    if b - a < 2:
        return [MoveSpec("LIN", (b,))]
    m = _middle(points, a, b)
    if _slerp_error(points, rotations, a, b) > settings.angular and b - a >= 4:
        return _arc_piece(points, rotations, a, m, settings) + _arc_piece(points, rotations, m, b, settings)
    return [MoveSpec("CIRC", (m, b))]


def _slerp_error(points, rotations, a: int, b: int) -> float:
    """Largest angle between the tool axis slerped from a to b and the points' own tool axis."""
    from olp.geometry import matrix_to_quat, quat_slerp, quat_to_matrix

    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points[a:b + 1], axis=0), axis=1))])
    u = s / max(s[-1], 1e-12)
    q = quat_slerp(matrix_to_quat(rotations[a]), matrix_to_quat(rotations[b]), u)
    z = quat_to_matrix(q)[:, :, 2]
    own = rotations[a:b + 1, :, 2]
    return float(np.max(np.arccos(np.clip(np.einsum("ij,ij->i", z, own), -1.0, 1.0))))


def _spline_or_lines(points, rotations, i: int, j: int, settings: FitSettings) -> list[MoveSpec]:
    """A SPLINE through the kept points of i..j if it stays within the tolerance of the
    polyline; else through every point; else LINs."""
    z = np.asarray(rotations)[:, :, 2]
    if j - i < 2:
        return [MoveSpec("LIN", (j,))]
    for keep in (_keep(points, z, i, j, settings), np.arange(i, j + 1)):
        if len(keep) >= 3 and spline_deviation(points[keep], points[i:j + 1]) <= settings.tolerance:
            return [MoveSpec("SPLINE", tuple(int(k) for k in keep[1:]))]
    return [MoveSpec("LIN", (int(t),)) for t in _keep(points, z, i, j, settings)[1:]]


def spline_deviation(nodes: np.ndarray, polyline: np.ndarray, per_segment: int = 16) -> float:
    """Largest distance of the planner's natural cubic spline through `nodes` from `polyline`."""
    curve = CubicCurve(nodes, "natural")
    t = np.linspace(0.0, curve.t_end, per_segment * (len(nodes) - 1) + 1)
    samples = curve(t)
    a, b = polyline[:-1], polyline[1:]
    return float(max(np.min(segment_distances(p, a, b)) for p in samples))
