"""Which moves follow a run of points: straight stretches as LIN, circular ones as CIRC (circles
fitted within the tolerance), the rest as SPLINE, each checked against the points it replaces.

A tessellated circle (a pipe's rim, a round cut-out) has its vertices on the circle and its
chords inside it; it is recognised as an arc when the vertices lie within the tolerance of one
circle, and the CIRC then follows the true round edge.

Every move returned keeps every point it covers (from the point it starts at to the one it
ends at) within the position tolerance of the path the planner makes of it, measured as the
lead-through simplifier measures (`olp.teach.tolerance`: LIN and CIRC in closed form, SPLINE on
the planner's natural cubic through its nodes): a LIN that does not hold is split at its worst
point, a CIRC gets another auxiliary point or is split in two (LINs where too few points are
left), a SPLINE gets the points it misses as nodes. A SPLINE also stays within the tolerance of
the points' polyline (it may not swing out between them); a CIRC is only taken on a circle the
planner accepts (radius at least `olp.motion.circ.MIN_RADIUS`) and round the short way. The
orientation keeps its own rule (`FitSettings.angular`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.geometry import CollinearPointsError, circle_through_points
from olp.motion.circ import MIN_RADIUS
from olp.motion.curves import CubicCurve
from olp.teach.edges import segment_distances
from olp.teach.polyline import resample_indices
from olp.teach.tolerance import arc_deviations, circle_of, line_deviations, spline_deviations, spline_path

MOTIONS = ("auto", "lin", "spline")
MAX_SWEEP = math.radians(120.0)  # per CIRC: slerp turns the tool with the arc well below 180 deg
MIN_ARC_POINTS = 5  # fewer points give no evidence of a circle
MIN_ARC_SWEEP = math.radians(10.0)
WEAK_LINE_CHORDS = 3
WEAK_ARC_SWEEP = math.radians(30.0)
VIAS = (0.5, 0.375, 0.625, 0.25, 0.75)  # a CIRC's auxiliary point: this far along (arc length), tried in turn
SPLINE_ROUNDS = 8  # a SPLINE's nodes refined this often (the points it misses added) before all become nodes


@dataclass(frozen=True)
class MoveSpec:
    """A move over a run: `kind` LIN, CIRC or SPLINE and the run point indices it goes to
    (CIRC: auxiliary point, end point); it starts where the move before ended."""

    kind: str
    targets: tuple[int, ...]


@dataclass(frozen=True)
class FitSettings:
    tolerance: float = 5e-5  # m: largest distance of a point from the path of the move covering it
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
    return _Fitter(points, rotations, settings).moves(closed)


class _Fitter:
    """One run's points, tool rotations and poses, and the moves over them (each checked)."""

    def __init__(self, points, rotations, settings: FitSettings) -> None:
        self.points = np.asarray(points, dtype=float)
        self.rotations = np.asarray(rotations, dtype=float)
        self.z = self.rotations[:, :, 2]
        self.poses = np.broadcast_to(np.eye(4), (len(self.points), 4, 4)).copy()
        self.poses[:, :3, :3], self.poses[:, :3, 3] = self.rotations, self.points
        self.settings = settings
        self.tol = settings.tolerance

    def moves(self, closed: bool) -> list[MoveSpec]:
        points, settings = self.points, self.settings
        last_point = len(points) - 1
        if settings.motion == "lin":
            return self.lines(0, last_point)
        if settings.motion == "spline":
            return self.spline_or_lines(0, last_point)
        if closed and settings.circles:
            whole = _whole_circle(points, settings)
            if whole is not None:
                return self.arc_moves(whole)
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
                moves += self.spline_or_lines(i, pieces[last][2])
                k = last + 1
                continue
            moves += self.arc_moves((i, j)) if kind == "arc" else self.lines(i, j)
            k += 1
        return moves

    # -- LIN ----------------------------------------------------------------------------------

    def lines(self, i: int, j: int) -> list[MoveSpec]:
        """LINs from i to j: through the points `_keep` stops at, each chord that misses a point
        it covers split at its worst one."""
        kept = _keep(self.points, self.z, i, j, self.settings)
        moves: list[MoveSpec] = []
        for a, b in zip(kept[:-1], kept[1:]):
            moves += self._chords(int(a), int(b))
        return moves

    def _chords(self, a: int, b: int) -> list[MoveSpec]:
        """LINs from a to b: the chord, split at its worst point while it misses one."""
        ends, todo = [], [b]
        while todo:  # the ends still to reach, the next one last
            b = todo[-1]
            if b - a >= 2:
                distance = line_deviations(self.poses[a], self.poses[b], self.points[a:b + 1], self.z[a:b + 1],
                                           self.tol, give_up=self.tol)[0]
                if np.max(distance) > self.tol:
                    todo.append(a + 1 + int(np.argmax(distance[1:-1])))
                    continue
            ends.append(todo.pop())
            a = b
        return [MoveSpec("LIN", (int(e),)) for e in ends]

    # -- CIRC ---------------------------------------------------------------------------------

    def arc_moves(self, span: tuple[int, int]) -> list[MoveSpec]:
        points, settings = self.points, self.settings
        i, j = span
        s = _lengths(points, i, j)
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
            moves += self.arc_piece(a, b)
        return moves

    def arc_piece(self, a: int, b: int) -> list[MoveSpec]:
        """CIRC from a to b, split while the slerped orientation strays from the points' own;
        through another auxiliary point, or split in two, where the planner's arc misses a point
        (LINs where too few points are left for two arcs)."""
        if b - a < 2:
            return [MoveSpec("LIN", (b,))]
        m = _middle(self.points, a, b)
        if _slerp_error(self.points, self.rotations, a, b) > self.settings.angular and b - a >= 4:
            return self.arc_piece(a, m) + self.arc_piece(m, b)
        for via in self._vias(a, b, m):
            if self._circ_holds(a, via, b):
                return [MoveSpec("CIRC", (via, b))]
        if b - a >= 2 * (MIN_ARC_POINTS - 1):
            return self.arc_piece(a, m) + self.arc_piece(m, b)
        return self.lines(a, b)

    def _vias(self, a: int, b: int, middle: int) -> list[int]:
        s = _lengths(self.points, a, b)
        out = [middle]
        for f in VIAS[1:]:
            via = a + int(np.argmin(np.abs(s - f * s[-1])))
            if a < via < b and via not in out:
                out.append(via)
        return out

    def _circ_holds(self, a: int, via: int, b: int) -> bool:
        """The planner's CIRC a -> via -> b keeps the points a..b within the tolerance: a circle
        it accepts (radius >= MIN_RADIUS), round the short way (at most half a turn, or
        1.25 max_sweep where that is more: a circle through three points that runs the long way
        round leaves the points' path)."""
        circle = circle_of(self.points[a], self.points[via], self.points[b])
        if circle is None or circle.radius < MIN_RADIUS or \
                circle.sweep > max(math.pi, 1.25 * self.settings.max_sweep):
            return False
        distance = arc_deviations(self.poses[a], self.poses[via], self.poses[b], self.points[a:b + 1],
                                  self.z[a:b + 1], self.tol, circle, give_up=self.tol)[0]
        return bool(np.max(distance) <= self.tol)

    # -- SPLINE -------------------------------------------------------------------------------

    def spline_or_lines(self, i: int, j: int) -> list[MoveSpec]:
        """A SPLINE through the kept points of i..j if it stays within the tolerance of the
        polyline and of every point (the points it misses added as nodes, a few rounds); else
        through every point; else LINs."""
        if j - i < 2:
            return [MoveSpec("LIN", (j,))]
        kept = _keep(self.points, self.z, i, j, self.settings)
        for nodes in (kept, np.arange(i, j + 1)):
            for _ in range(SPLINE_ROUNDS if len(nodes) < j - i + 1 else 1):
                if len(nodes) < 3 or spline_deviation(self.points[nodes], self.points[i:j + 1]) > self.tol:
                    break
                missed = self._missed(nodes)
                if not len(missed):
                    return [MoveSpec("SPLINE", tuple(int(k) for k in nodes[1:]))]
                nodes = np.union1d(nodes, missed)
        return self.lines(i, j)

    def _missed(self, nodes: np.ndarray) -> np.ndarray:
        """Per span between two nodes, the point furthest from the planner's SPLINE through
        `nodes`, where it is further than the tolerance."""
        i, j = int(nodes[0]), int(nodes[-1])
        distance = spline_deviations(spline_path(self.poses[nodes]), self.points[i:j + 1], self.z[i:j + 1],
                                     self.tol, give_up=self.tol)[0]
        distance[nodes - i] = 0.0  # on the curve (the measure's own error aside)
        if np.max(distance) <= self.tol:
            return np.array([], dtype=int)
        span = np.searchsorted(nodes, np.arange(i, j + 1), side="right") - 1
        worst = {}
        for k in np.flatnonzero(distance > self.tol):
            if span[k] not in worst or distance[k] > distance[worst[span[k]]]:
                worst[span[k]] = k
        return np.array(sorted(worst.values()), dtype=int) + i


def _lengths(points, i: int, j: int) -> np.ndarray:
    """Cumulative polyline length from point i at points i..j."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points[i:j + 1], axis=0), axis=1))])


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
    if np.any(_off_circle(points[i:j + 1], circle) > tolerance):
        return None
    angles = np.array([circle.angle_of(p) for p in points[i:j + 1]])
    angles[0], angles[-1] = 0.0, circle.sweep  # the ends exactly, whatever the rounding
    if np.any(np.diff(angles) <= 0):
        return None
    return circle


def _middle(points, i: int, j: int) -> int:
    s = _lengths(points, i, j)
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
    if np.all(_off_circle(points, circle) <= settings.tolerance):
        return (0, n)
    return None


def _off_circle(points, circle) -> np.ndarray:
    """Distance of every point from the whole circle (its height over the circle's plane and its
    radial error together)."""
    rel = points - np.asarray(circle.center)
    normal = np.asarray(circle.normal)
    height = rel @ normal
    radial = np.linalg.norm(rel - height[:, None] * normal, axis=1) - circle.radius
    return np.hypot(height, radial)


# -- moves ------------------------------------------------------------------------------------


def _keep(points, z, i: int, j: int, settings: FitSettings) -> np.ndarray:
    """Indices i..j to stop at: the chord stays within the tolerance, the tool axis turns less
    than the angular tolerance between them."""
    local = resample_indices(points[i:j + 1], settings.tolerance, settings.angular, z[i:j + 1])
    return local + i


def _radius_of_loop(points) -> float:
    centre = points[:-1].mean(axis=0)
    return float(np.mean(np.linalg.norm(points[:-1] - centre, axis=1)))


def _slerp_error(points, rotations, a: int, b: int) -> float:
    """Largest angle between the tool axis slerped from a to b and the points' own tool axis."""
    from olp.geometry import matrix_to_quat, quat_slerp, quat_to_matrix

    s = _lengths(points, a, b)
    u = s / max(s[-1], 1e-12)
    q = quat_slerp(matrix_to_quat(rotations[a]), matrix_to_quat(rotations[b]), u)
    z = quat_to_matrix(q)[:, :, 2]
    own = rotations[a:b + 1, :, 2]
    return float(np.max(np.arccos(np.clip(np.einsum("ij,ij->i", z, own), -1.0, 1.0))))


def spline_deviation(nodes: np.ndarray, polyline: np.ndarray, per_segment: int = 16) -> float:
    """Largest distance of the planner's natural cubic spline through `nodes` from `polyline`."""
    curve = CubicCurve(nodes, "natural")
    t = np.linspace(0.0, curve.t_end, per_segment * (len(nodes) - 1) + 1)
    samples = curve(t)
    a, b = polyline[:-1], polyline[1:]
    return float(max(np.min(segment_distances(p, a, b)) for p in samples))
