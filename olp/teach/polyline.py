"""`Curve`: a polyline on a part with the surface normals along it, and what is done to one:
reverse, trim, join, split at corners, resample by chordal and angular tolerance.

Coordinates are metres in one frame (the frame the part's mesh was put in). Each segment carries
the outward normals of the two faces that meet along it (a seam or a sharp edge), or the same
normal twice where only one surface is known (a boundary or a plane section). A closed curve
repeats its first point at the end, so segment k always runs from point k to point k + 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

EPS = 1e-12


def unit(v: np.ndarray) -> np.ndarray:
    """Rows scaled to length 1 (zero rows stay zero)."""
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, n, out=np.zeros_like(v), where=n > EPS)


@dataclass(frozen=True, eq=False)
class Curve:
    """points (N, 3) m; normals (N - 1, 2, 3): per segment the outward normals (left, right) of the
    faces along it, left seen along the travel with the averaged normal up; `closed`: the last
    point equals the first. `vertices` (N,) are mesh vertex ids where the curve came from a mesh
    (-1 for points that are not vertices)."""

    points: np.ndarray
    normals: np.ndarray
    closed: bool = False
    vertices: np.ndarray | None = field(default=None)

    def __post_init__(self) -> None:
        points = np.asarray(self.points, dtype=float).reshape(-1, 3)
        normals = np.asarray(self.normals, dtype=float).reshape(-1, 2, 3)
        if len(points) < 2:
            raise ValueError(f"a curve needs at least 2 points, got {len(points)}")
        if len(normals) != len(points) - 1:
            raise ValueError(f"{len(points)} points need {len(points) - 1} segment normals, got {len(normals)}")
        if not np.all(np.isfinite(points)):
            raise ValueError("curve points must be finite")
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "normals", normals)
        if self.vertices is not None:
            object.__setattr__(self, "vertices", np.asarray(self.vertices, dtype=int).reshape(-1))

    # -- measures ---------------------------------------------------------------------------

    def __len__(self) -> int:
        return len(self.points)

    @property
    def segments(self) -> np.ndarray:
        return np.diff(self.points, axis=0)

    @property
    def directions(self) -> np.ndarray:
        """Unit direction of every segment (S, 3)."""
        return unit(self.segments)

    @property
    def arc_lengths(self) -> np.ndarray:
        """Cumulative length at every point (N,), from 0."""
        return np.concatenate([[0.0], np.cumsum(np.linalg.norm(self.segments, axis=1))])

    @property
    def length(self) -> float:
        return float(self.arc_lengths[-1])

    @property
    def bisectors(self) -> np.ndarray:
        """Per segment the averaged outward normal of its two faces (S, 3)."""
        return unit(self.normals.sum(axis=1))

    def turning_angles(self) -> np.ndarray:
        """Angle (rad) the path turns at every point (N,); 0 at the ends of an open curve."""
        d = self.directions
        angles = np.zeros(len(self.points))
        if len(d) > 1:
            angles[1:-1] = _angles(d[:-1], d[1:])
        if self.closed and len(d) > 1:
            angles[0] = angles[-1] = _angle(d[-1], d[0])
        return angles

    def normal_jumps(self) -> np.ndarray:
        """Angle (rad) the averaged normal jumps at every point (N,), as for `turning_angles`."""
        m = self.bisectors
        jumps = np.zeros(len(self.points))
        if len(m) > 1:
            jumps[1:-1] = _angles(m[:-1], m[1:])
        if self.closed and len(m) > 1:
            jumps[0] = jumps[-1] = _angle(m[-1], m[0])
        return jumps

    # -- editing ----------------------------------------------------------------------------

    def reversed(self) -> Curve:
        # travelling the other way swaps left and right
        return Curve(self.points[::-1], self.normals[::-1, ::-1], self.closed,
                     None if self.vertices is None else self.vertices[::-1])

    def piece(self, first: int, last: int) -> Curve:
        """Points first..last (inclusive) as an open curve."""
        if not 0 <= first < last < len(self.points):
            raise ValueError(f"no piece {first}..{last} in a curve of {len(self.points)} points")
        return Curve(self.points[first:last + 1], self.normals[first:last], False,
                     None if self.vertices is None else self.vertices[first:last + 1])

    def starting_at(self, index: int) -> Curve:
        """A closed curve re-started at point `index`."""
        if not self.closed or index % (len(self.points) - 1) == 0:
            return self
        n = len(self.points) - 1
        order = np.r_[np.arange(index, n), np.arange(0, index), index]
        seg = np.r_[np.arange(index, n), np.arange(0, index)]
        vertices = None if self.vertices is None else self.vertices[order]
        return Curve(self.points[order], self.normals[seg], True, vertices)

    def at_length(self, s: float) -> tuple[int, np.ndarray]:
        """(segment index, point) at arc length s (clamped to the curve)."""
        lengths = self.arc_lengths
        s = min(max(float(s), 0.0), lengths[-1])
        k = int(min(np.searchsorted(lengths, s, side="right") - 1, len(lengths) - 2))
        span = lengths[k + 1] - lengths[k]
        f = 0.0 if span <= EPS else (s - lengths[k]) / span
        return k, self.points[k] + f * (self.points[k + 1] - self.points[k])

    def trimmed(self, start: float = 0.0, end: float = 0.0) -> Curve:
        """The curve shortened by `start` m at its beginning and `end` m at its end."""
        if start <= 0.0 and end <= 0.0:
            return self
        total = self.length
        if start + end >= total - 1e-9:
            raise ValueError(f"trimming {1000 * start:g} + {1000 * end:g} mm leaves nothing of a "
                             f"{1000 * total:.1f} mm curve")
        return self.between(max(start, 0.0), total - max(end, 0.0))

    def between(self, s0: float, s1: float) -> Curve:
        """The open piece from arc length s0 to s1 (new end points on the segments they cut)."""
        k0, p0 = self.at_length(s0)
        k1, p1 = self.at_length(s1)
        lengths = self.arc_lengths
        inner = [i for i in range(k0 + 1, k1 + 1) if lengths[i] > s0 + 1e-12 and lengths[i] < s1 - 1e-12]
        points = np.vstack([p0] + [self.points[i] for i in inner] + [p1])
        normals = np.array([self.normals[k0]] + [self.normals[i] for i in inner])
        vertices = None
        if self.vertices is not None:
            vertices = np.array([-1] + [int(self.vertices[i]) for i in inner] + [-1])
        return Curve(points, normals, False, vertices)

    def join(self, other: Curve, tolerance: float = 1e-6) -> Curve | None:
        """The two curves as one path if an end of one meets an end of the other (None if not);
        this curve's direction is kept where possible."""
        if self.closed or other.closed:
            return None
        for a, b in ((self, other), (self, other.reversed()), (other, self), (other.reversed(), self)):
            if np.linalg.norm(a.points[-1] - b.points[0]) <= tolerance:
                points = np.vstack([a.points, b.points[1:]])
                closed = np.linalg.norm(points[-1] - points[0]) <= tolerance and len(points) > 3
                if closed:
                    points[-1] = points[0]
                vertices = None
                if a.vertices is not None and b.vertices is not None:
                    vertices = np.r_[a.vertices, b.vertices[1:]]
                return Curve(points, np.vstack([a.normals, b.normals]), bool(closed), vertices)
        return None


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.arccos(np.clip(np.dot(a, b), -1.0, 1.0)))


def _angles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0))


# -- corners ------------------------------------------------------------------------------------


def corner_indices(curve: Curve, corner_angle: float) -> list[int]:
    """Points where the path turns, or the surface normal jumps, by more than `corner_angle`."""
    sharp = (curve.turning_angles() > corner_angle) | (curve.normal_jumps() > corner_angle)
    last = len(curve.points) - 1
    return [i for i in range(last + 1) if sharp[i] and (0 < i < last or curve.closed)]


def split_at_corners(curve: Curve, corner_angle: float) -> list[Curve]:
    """Corner-free pieces in path order; a closed curve with corners starts at its first corner."""
    corners = corner_indices(curve, corner_angle)
    if curve.closed and corners:
        curve = curve.starting_at(corners[0])
        corners = corner_indices(curve, corner_angle)
    cuts = sorted({0, len(curve.points) - 1, *[c for c in corners if 0 < c < len(curve.points) - 1]})
    if len(cuts) == 2:
        return [curve]
    return [curve.piece(a, b) for a, b in zip(cuts[:-1], cuts[1:])]


# -- resampling ---------------------------------------------------------------------------------


def resample_indices(points: np.ndarray, chordal: float, angular: float,
                     directions: np.ndarray | None = None, max_step: float | None = None) -> np.ndarray:
    """Indices of the points to keep so that between two kept points (a) every dropped point lies
    within `chordal` m of the chord, (b) the path direction (and the optional per-point
    `directions`, e.g. tool axes) turns by at most `angular` rad and (c) no chord is longer
    than `max_step`. Straight parts keep their ends only; curved parts keep more points."""
    points = np.asarray(points, dtype=float)
    n = len(points)
    if n <= 2:
        return np.arange(n)
    seg_dir = unit(np.diff(points, axis=0))
    keep = [0]
    i = 0
    while i < n - 1:
        j = i + 1
        while j + 1 < n and _fits(points, seg_dir, directions, i, j + 1, chordal, angular, max_step):
            j += 1
        keep.append(j)
        i = j
    return np.array(keep, dtype=int)


def _fits(points, seg_dir, directions, i, j, chordal, angular, max_step) -> bool:
    chord = points[j] - points[i]
    length = float(np.linalg.norm(chord))
    if max_step is not None and length > max_step:
        return False
    if length <= EPS:
        return False
    inner = points[i + 1:j] - points[i]
    axis = chord / length
    along = inner @ axis
    off = np.linalg.norm(inner - along[:, None] * axis, axis=1)
    if np.any(off > chordal) or np.any(along < -chordal) or np.any(along > length + chordal):
        return False
    if _angle(seg_dir[i], seg_dir[j - 1]) > angular:
        return False
    if directions is not None:
        d = directions[i:j + 1]
        if np.any(_angles(np.repeat(d[:1], len(d), 0), d) > angular):
            return False
    return True


def resample(curve: Curve, chordal: float = 5e-5, angular: float = math.radians(5.0),
             max_step: float | None = None) -> Curve:
    """The curve through fewer of its points: see `resample_indices`. Kept points are points of
    the curve, so they lie on it exactly; the normals of merged segments are length-weighted means."""
    keep = resample_indices(curve.points, chordal, angular, point_normals(curve), max_step)
    lengths = np.linalg.norm(curve.segments, axis=1)
    normals = []
    for a, b in zip(keep[:-1], keep[1:]):
        w = lengths[a:b, None, None]
        normals.append((curve.normals[a:b] * w).sum(axis=0) / max(float(w.sum()), EPS))
    normals = unit(np.array(normals))
    vertices = None if curve.vertices is None else curve.vertices[keep]
    return Curve(curve.points[keep], normals, curve.closed, vertices)


def point_normals(curve: Curve) -> np.ndarray:
    """Averaged outward normal at every point (N, 3): the mean of the neighbouring segments'."""
    m = curve.bisectors
    out = np.empty((len(curve.points), 3))
    out[0], out[-1] = m[0], m[-1]
    if len(m) > 1:
        out[1:-1] = m[:-1] + m[1:]
    if curve.closed and len(m) > 1:
        out[0] = out[-1] = m[-1] + m[0]
    return unit(out)


def point_side_normals(curve: Curve) -> np.ndarray:
    """The (left, right) face normals at every point (N, 2, 3), averaged like `point_normals`."""
    s = curve.normals
    out = np.empty((len(curve.points), 2, 3))
    out[0], out[-1] = s[0], s[-1]
    if len(s) > 1:
        out[1:-1] = s[:-1] + s[1:]
    if curve.closed and len(s) > 1:
        out[0] = out[-1] = s[-1] + s[0]
    return unit(out)


def point_tangents(curve: Curve) -> np.ndarray:
    """Unit travel direction at every point (N, 3): the mean of the neighbouring segments'."""
    d = curve.directions
    out = np.empty((len(curve.points), 3))
    out[0], out[-1] = d[0], d[-1]
    if len(d) > 1:
        out[1:-1] = d[:-1] + d[1:]
    if curve.closed and len(d) > 1:
        out[0] = out[-1] = d[-1] + d[0]
    return unit(out)
