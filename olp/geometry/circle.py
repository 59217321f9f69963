"""The circle through three points, as CIRC motions use it (lecture 10.3.3).

Start p1, auxiliary p2 and target p3 define the circle; its centre is where the perpendicular
bisectors of the chords meet, in the plane of the three points. The arc runs from p1 through p2
to p3, and its path parameter is the swept angle.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

__all__ = ["Circle", "CollinearPointsError", "circle_through_points"]

# Triangle area / (longest side)^2 below this counts as collinear. Scale-free, so it judges
# the shape of the triangle, not its size (an equilateral triangle gives 0.433).
COLLINEAR_TOL = 1e-9


class CollinearPointsError(ValueError):
    """The three points do not define a circle (they are collinear or coincide)."""


def _point(p, name: str) -> np.ndarray:
    arr = np.asarray(p, dtype=float)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be 3 finite coordinates, got {p!r}")
    return arr


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.cross of two 3-vectors in floats (its products and differences, without its wrappers)."""
    a1, a2, a3 = a.tolist()
    b1, b2, b3 = b.tolist()
    return np.array([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1])


@dataclass(frozen=True)
class Circle:
    """A circular arc in 3D.

    Points are ``center + radius (cos(t) u + sin(t) v)``; t = 0 is p1, t = ``aux_angle`` is p2,
    t = ``sweep`` is p3, with 0 < aux_angle < sweep < 2 pi. ``normal`` is oriented so that
    p1 -> p2 -> p3 runs counter-clockwise about it, and ``v = normal x u``.
    """

    center: tuple[float, float, float]
    radius: float
    normal: tuple[float, float, float]
    u: tuple[float, float, float]
    v: tuple[float, float, float]
    sweep: float
    aux_angle: float

    def point_at(self, angle) -> np.ndarray:
        """Point at swept angle(s) (rad); shape (...) -> (..., 3)."""
        t = np.asarray(angle, dtype=float)[..., None]
        return np.asarray(self.center) + self.radius * (
            np.cos(t) * np.asarray(self.u) + np.sin(t) * np.asarray(self.v)
        )

    def tangent_at(self, angle) -> np.ndarray:
        """Unit tangent in the direction of increasing angle; shape (...) -> (..., 3)."""
        t = np.asarray(angle, dtype=float)[..., None]
        return -np.sin(t) * np.asarray(self.u) + np.cos(t) * np.asarray(self.v)

    def arc_length(self, angle):
        """Arc length (m) from p1 to the given swept angle(s)."""
        return self.radius * np.asarray(angle, dtype=float)

    def angle_of(self, point) -> float:
        """Swept angle in [0, 2 pi) of a point's projection onto the circle's plane."""
        d = _point(point, "point") - np.asarray(self.center)
        a = float(np.arctan2(d @ np.asarray(self.v), d @ np.asarray(self.u)))
        return a + 2 * np.pi if a < 0 else a


def circle_through_points(p1, p2, p3) -> Circle:
    """Circle from start p1 through auxiliary p2 to target p3.

    Raises CollinearPointsError if the triangle is degenerate (relative to ``COLLINEAR_TOL``).
    """
    p1, p2, p3 = _point(p1, "p1"), _point(p2, "p2"), _point(p3, "p3")
    a, b = p2 - p1, p3 - p1
    axb = _cross(a, b)
    longest = max(np.linalg.norm(a), np.linalg.norm(b), np.linalg.norm(p3 - p2))
    area = 0.5 * np.linalg.norm(axb)
    if longest == 0 or area / longest**2 < COLLINEAR_TOL:
        raise CollinearPointsError(
            f"no circle through {p1.tolist()}, {p2.tolist()}, {p3.tolist()}: the points are "
            "collinear or coincide; move the auxiliary point off the line from start to target"
        )
    # Circumcentre relative to p1: ((|a|^2 b - |b|^2 a) x (a x b)) / (2 |a x b|^2). It is
    # equidistant from 0, a and b and lies in their plane (it is perpendicular to a x b).
    center = p1 + _cross(a @ a * b - b @ b * a, axb) / (2 * (axb @ axb))
    normal = _unit(axb)  # (p2 - p1) x (p3 - p1): p1 -> p2 -> p3 is counter-clockwise about it
    r1 = p1 - center
    u = _unit(r1 - (r1 @ normal) * normal)  # drop the rounding-level out-of-plane part
    v = _cross(normal, u)
    circle = Circle(
        center=tuple(float(c) for c in center),
        radius=float(np.linalg.norm(r1)),
        normal=tuple(float(c) for c in normal),
        u=tuple(float(c) for c in u),
        v=tuple(float(c) for c in v),
        sweep=0.0,
        aux_angle=0.0,
    )
    # With the normal oriented this way p2 is met before p3 going counter-clockwise from p1,
    # so 0 < aux_angle < sweep < 2 pi.
    return replace(circle, sweep=circle.angle_of(p3), aux_angle=circle.angle_of(p2))
