"""How far recorded poses are from a move the planner will make: a LIN, CIRC or SPLINE from a
start pose through target poses (4x4, m), the orientation slerped as `olp.motion` does.

For every recorded pose two numbers: its distance (m) from the move's path, and the angle (rad)
between its tool axis and the nearest tool axis the move has where it passes within the position
tolerance of the pose (where the path comes that close; else at the path's nearest point). Both
within the tolerances: the move passes the recorded pose within them. LIN and CIRC are measured
exactly (the distance in closed form, the tool axis along a slerp as a sinusoid of the slerp
angle); a SPLINE on its planner curve sampled every tolerance / 4, the distance refined by a
golden-section search next to the nearest sample.
"""

from __future__ import annotations

import math

import numpy as np

from olp.geometry import CollinearPointsError, circle_through_points, matrix_to_rotvec

TWO_PI = 2.0 * math.pi


class Slerp:
    """The tool axis along a slerp from rotation r0 to r1 by the fraction u (the planner's LIN
    and CIRC 'slerp' orientation): z(u) = a + sin(u T) b + (1 - cos(u T)) c."""

    def __init__(self, r0: np.ndarray, r1: np.ndarray) -> None:
        m = r0.T @ r1
        skew = np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 2  # sin(angle) axis
        self.total = math.atan2(math.sqrt(float(skew @ skew)), (m[0, 0] + m[1, 1] + m[2, 2] - 1.0) / 2)
        if self.total > 3.0:  # near a half turn the axis is better found another way
            skew = matrix_to_rotvec(m)
            self.total = float(np.linalg.norm(skew))
        x, y, z = skew / np.linalg.norm(skew) if self.total > 1e-12 else (0.0, 0.0, 1.0)
        k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
        self.a, self.b, self.c = r0[:, 2], r0 @ k[:, 2], r0 @ (k @ k)[:, 2]

    def axes(self, u) -> np.ndarray:
        phi = np.asarray(u, dtype=float)[..., None] * self.total
        return self.a + np.sin(phi) * self.b + (1.0 - np.cos(phi)) * self.c

    def nearest_angle(self, axes: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Per tool axis (N, 3) the smallest angle to z(u) over u in [lo, hi] (N,)."""
        if self.total <= 1e-12:
            return _angle(axes @ self.a)
        alpha, beta, gamma = axes @ self.a, axes @ self.b, axes @ self.c
        # z(u) . axis = alpha + gamma + beta sin(phi) - gamma cos(phi): largest at an end of the
        # range or where the sinusoid peaks, phi = atan2(beta, -gamma)
        p_lo, p_hi = lo * self.total, hi * self.total
        peak = np.arctan2(beta, -gamma)
        inside = (peak >= p_lo) & (peak <= p_hi)
        best = np.maximum(_dot(alpha, beta, gamma, p_lo), _dot(alpha, beta, gamma, p_hi))
        best = np.where(inside, np.maximum(best, _dot(alpha, beta, gamma, peak)), best)
        return _angle(best)


def _dot(alpha, beta, gamma, phi):
    return alpha + gamma + beta * np.sin(phi) - gamma * np.cos(phi)


def _angle(cosine) -> np.ndarray:
    return np.arccos(np.clip(cosine, -1.0, 1.0))


def line_deviations(start: np.ndarray, end: np.ndarray, points: np.ndarray, axes: np.ndarray,
                    tolerance: float, give_up: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """(distance (N,), angle (N,)) of poses (points, tool axes) from the LIN start -> end; the
    angles infinite where a distance is over `give_up` (not worth measuring them)."""
    p0, p1 = start[:3, 3], end[:3, 3]
    d = p1 - p0
    length2 = float(d @ d)
    rel = points - p0
    if length2 <= 1e-24:  # turning on the spot: every point of the move is the start
        dist = np.linalg.norm(rel, axis=1)
        if np.max(dist) > give_up:
            return dist, np.full(len(points), np.inf)
        lo, hi = np.zeros(len(points)), np.ones(len(points))
        return dist, Slerp(start[:3, :3], end[:3, :3]).nearest_angle(axes, lo, np.where(dist <= tolerance, hi, lo))
    u = rel @ d / length2
    nearest = np.clip(u, 0.0, 1.0)
    dist = np.linalg.norm(rel - nearest[:, None] * d, axis=1)
    if np.max(dist) > give_up:
        return dist, np.full(len(points), np.inf)
    slerp = Slerp(start[:3, :3], end[:3, :3])
    across2 = np.maximum(np.einsum("ij,ij->i", rel, rel) - u * u * length2, 0.0)
    half = np.sqrt(np.maximum(tolerance * tolerance - across2, 0.0) / length2)
    lo, hi = np.clip(u - half, 0.0, 1.0), np.clip(u + half, 0.0, 1.0)
    near = dist <= tolerance
    return dist, slerp.nearest_angle(axes, np.where(near, lo, nearest), np.where(near, hi, nearest))


def circle_of(start: np.ndarray, via: np.ndarray, end: np.ndarray):
    """The planner's circle from the start through the auxiliary point to the end (positions),
    or None where the three define none."""
    try:
        return circle_through_points(start, via, end)
    except CollinearPointsError:
        return None


def arc_deviations(start: np.ndarray, via: np.ndarray, end: np.ndarray, points: np.ndarray, axes: np.ndarray,
                   tolerance: float, circle=None, give_up: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """(distance, angle) of poses from the CIRC start -> via -> end (4x4 each) on `circle`
    (default: the one through their positions); the slerp's fraction is the swept angle's, as
    the planner's ArcPath has it. Angles infinite where a distance is over `give_up`."""
    circle = circle or circle_of(start[:3, 3], via[:3, 3], end[:3, 3])
    if circle is None:
        inf = np.full(len(points), np.inf)
        return inf, inf
    centre, normal = np.asarray(circle.center), np.asarray(circle.normal)
    e_u, e_v, radius, sweep = np.asarray(circle.u), np.asarray(circle.v), circle.radius, circle.sweep
    rel = points - centre
    height = rel @ normal
    x, y = rel @ e_u, rel @ e_v
    rho = np.hypot(x, y)
    theta = np.arctan2(y, x) % TWO_PI
    on = theta <= sweep
    to_start = np.sqrt(height ** 2 + (x - radius) ** 2 + y ** 2)
    to_end = np.linalg.norm(points - end[:3, 3], axis=1)
    dist = np.where(on, np.sqrt(height ** 2 + (rho - radius) ** 2), np.minimum(to_start, to_end))
    nearest = np.where(on, theta, np.where(to_start <= to_end, 0.0, sweep))
    if np.max(dist) > give_up:
        return dist, np.full(len(points), np.inf)
    # where the arc is within the tolerance: |phi - theta| <= delta (mod 2 pi)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = (height ** 2 + rho ** 2 + radius ** 2 - tolerance ** 2) / (2.0 * radius * rho)
    delta = np.arccos(np.clip(np.nan_to_num(k, nan=-1.0, posinf=2.0, neginf=-1.0), -1.0, 1.0))
    slerp = Slerp(start[:3, :3], end[:3, :3])
    best = slerp.nearest_angle(axes, nearest / sweep, nearest / sweep)
    near = dist <= tolerance
    for shift in (-TWO_PI, 0.0, TWO_PI) if np.any(near) else ():
        lo, hi = theta + shift - delta, theta + shift + delta
        some = near & (hi >= 0.0) & (lo <= sweep)
        if np.any(some):
            lo, hi = np.clip(lo[some], 0.0, sweep), np.clip(hi[some], 0.0, sweep)
            best[some] = np.minimum(best[some], slerp.nearest_angle(axes[some], lo / sweep, hi / sweep))
    return dist, best


def spline_path(poses: np.ndarray):
    """The planner's SPLINE through the poses (4x4), natural cubic, orientation slerp-splined."""
    from olp.motion.spline import SplinePath

    return SplinePath(poses)


def spline_deviations(path, points: np.ndarray, axes: np.ndarray, tolerance: float,
                      give_up: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """(distance, angle) of poses from a SPLINE (`spline_path`): the curve sampled every
    tolerance / 4 (at most 20,000 samples), the distance refined by a golden-section search on
    the curve next to the nearest sample, the tool axis the nearest among the curve's samples
    within the tolerance (an upper bound of the nearest on the curve). Where a pose is sure to
    be further than `give_up` from the curve, the distances are returned unrefined (upper
    bounds) and the angles as infinite."""
    from scipy.spatial import cKDTree

    n = int(min(max(math.ceil(path.length / (tolerance / 4.0)), 16), 20_000)) + 1
    u = np.linspace(0.0, 1.0, n)
    line = path.positions(u)
    tree = cKDTree(line)
    gap, k = tree.query(points)
    step = float(np.max(np.linalg.norm(np.diff(line, axis=0), axis=1)))
    if np.max(gap) - step / 2 > give_up:  # every point of the curve is within step / 2 of a sample
        return gap, np.full(len(points), np.inf)
    lo, hi = u[np.maximum(k - 1, 0)], u[np.minimum(k + 1, n - 1)]
    dist = np.minimum(_golden(lambda v: np.linalg.norm(path.positions(v) - points, axis=1), lo, hi), gap)
    z = path.rotations(u)[:, :, 2]
    cos = np.einsum("ij,ij->i", axes, z[k])
    pairs = cKDTree(points).sparse_distance_matrix(tree, tolerance, output_type="ndarray")
    if len(pairs):
        i, j = pairs["i"], pairs["j"]
        np.maximum.at(cos, i, np.einsum("ij,ij->i", axes[i], z[j]))
    return dist, _angle(cos)


def _golden(f, lo: np.ndarray, hi: np.ndarray, steps: int = 24) -> np.ndarray:
    """Smallest values of f (vectorised) on the brackets [lo, hi] by golden-section search."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = lo.copy(), hi.copy()
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(steps):
        left = fc < fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        c, d = b - g * (b - a), a + g * (b - a)
        fc, fd = f(c), f(d)
    return np.minimum(fc, fd)


def curve_from_polyline(path, polyline: np.ndarray, tolerance: float) -> float:
    """Largest distance of a SPLINE (`spline_path`) from a recorded polyline (N, 3), where
    the curve could swing out between recorded samples: the curve sampled every tolerance / 2,
    each sample measured to the polyline's segments at its four nearest vertices (over rather
    than under the true distance)."""
    from scipy.spatial import cKDTree

    n = int(min(max(math.ceil(path.length / (tolerance / 2.0)), 16), 20_000)) + 1
    curve = path.positions(np.linspace(0.0, 1.0, n))
    m = len(polyline)
    _, near = cKDTree(polyline).query(curve, k=min(4, m))
    near = near.reshape(len(curve), -1)
    best = np.full(len(curve), np.inf)
    for j in range(near.shape[1]):
        for seg in (near[:, j] - 1, near[:, j]):
            seg = np.clip(seg, 0, m - 2)
            a, b = polyline[seg], polyline[seg + 1]
            ab = b - a
            t = np.clip(np.einsum("ij,ij->i", curve - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300),
                        0.0, 1.0)
            best = np.minimum(best, np.linalg.norm(a + t[:, None] * ab - curve, axis=1))
    return float(np.max(best))
