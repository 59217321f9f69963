"""Picking an edge under the mouse, as pure geometry so it can be tested without a window:
the view supplies the ray through the pixel and the edges' screen positions.

An edge counts only if no surface hides it: its nearest point along the ray must not lie behind
the first surface the ray hits (a little slack keeps edges on that surface pickable).
"""

from __future__ import annotations

import numpy as np

HIDDEN_SLACK = 0.002  # m behind the first hit surface an edge still counts as visible


class PickableBody:
    """A cell body's candidate edges (`edges`, in its frame) with their segments (E, 2, 3) and
    its triangles (T, 3, 3) in world, for picking in a view of the cell. Edges where the body
    rests on another body of the cell (a weld bead on its plate, a part on the table) get that
    body's face as one of the seam's two faces."""

    def __init__(self, cell, name: str, to_world=None) -> None:
        from olp.teach.bodies import bodies_in_frame, body_mesh
        from olp.teach.edges import MeshEdges

        mesh, self.frame = body_mesh(cell, name)
        self.name = name
        # the other bodies in its frame: a seam lies where this body rests on one of them
        contacts = list(bodies_in_frame(cell, self.frame, exclude=(name,)).values())
        self.edges = MeshEdges(mesh, contacts=contacts)
        self._segments, self._triangles = self.edges.segments(), np.asarray(mesh.triangles)
        self.to_world = None
        self.place(cell.frame_pose(self.frame).matrix if to_world is None else to_world)

    def place(self, to_world) -> None:
        """Put the body where its frame is shown (4x4 in world; on a positioner where its axes
        are): `world` and `triangles` follow, the edges (in the frame) stay."""
        to_world = np.array(to_world, dtype=float)
        if self.to_world is not None and np.array_equal(to_world, self.to_world):
            return
        self.to_world = to_world
        self.world = self._placed(self._segments)
        self.triangles = self._placed(self._triangles)

    def _placed(self, points: np.ndarray) -> np.ndarray:
        return points @ self.to_world[:3, :3].T + self.to_world[:3, 3]

    def world_points(self, vertex_path) -> np.ndarray:
        """World positions of mesh vertices (a vertex path)."""
        return self._placed(np.asarray(self.edges.mesh.vertices)[list(vertex_path)])


def ray_hit(origin, direction, triangles: np.ndarray) -> float:
    """Distance along the unit ray to the nearest triangle (T, 3, 3) it hits; inf if none
    (Moller-Trumbore, both faces count)."""
    o, d = np.asarray(origin, float), np.asarray(direction, float)
    tri = np.asarray(triangles, float).reshape(-1, 3, 3)
    if not len(tri):
        return np.inf
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-15
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = o - tri[:, 0]
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ d) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    return float(t[hit].min()) if np.any(hit) else np.inf


def pixel_distances(pixel, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(distance in px, fraction along the segment) of the pixel's foot on each 2D segment a-b."""
    x = np.asarray(pixel, float)
    ab = b - a
    length2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12)
    u = np.clip(np.einsum("ij,ij->i", x - a, ab) / length2, 0.0, 1.0)
    return np.linalg.norm(a + u[:, None] * ab - x, axis=1), u


def pick_segment(pixel, pixels_a, pixels_b, front, world_a, world_b, origin, direction, hit_distance,
                 radius_px: float) -> int | None:
    """Index of the visible segment nearest to the pixel within `radius_px`, or None.

    pixels_a/b (E, 2): the segments' end points on screen, `front` (E,) both in front of the
    camera; world_a/b (E, 3) the same in the world; origin/direction the ray through the pixel;
    hit_distance the distance to the first surface it hits."""
    if not len(pixels_a):
        return None
    distance, _ = pixel_distances(pixel, pixels_a, pixels_b)
    # the fraction on screen is not the fraction in space (perspective): take the segment's
    # point nearest to the ray in space for the depth
    depth = (closest_to_ray(world_a, world_b, origin, direction) - np.asarray(origin, float)) @ \
        np.asarray(direction, float)
    visible = front & (depth <= hit_distance + HIDDEN_SLACK)
    distance = np.where(visible, distance, np.inf)
    best = int(np.argmin(distance))
    return best if distance[best] <= radius_px else None


def closest_to_ray(a: np.ndarray, b: np.ndarray, origin, direction) -> np.ndarray:
    """The point of each segment a[k]-b[k] nearest to the line through `origin` along the unit
    `direction` (E, 3)."""
    d = np.asarray(direction, float)
    ab = b - a
    w = a - np.asarray(origin, float)
    ab_d = ab @ d
    denominator = np.einsum("ij,ij->i", ab, ab) - ab_d ** 2
    t = np.where(denominator > 1e-18, (ab_d * (w @ d) - np.einsum("ij,ij->i", ab, w)) / np.maximum(denominator, 1e-18),
                 0.0)
    t = np.clip(t, 0.0, 1.0)
    return a + t[:, None] * ab
