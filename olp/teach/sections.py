"""Plane sections: where a plane cuts a mesh, as curves whose normals are the cut faces' normals
(a path across a surface, e.g. a bead across a curved sheet or a grinding pass)."""

from __future__ import annotations

import numpy as np
import trimesh
from trimesh import intersections

from olp.teach.chains import chain_edges, weld_points
from olp.teach.polyline import Curve, unit

WELD_TOLERANCE = 1e-7  # m: section end points closer than this are one point


def section_curves(mesh: trimesh.Trimesh, origin, normal, tolerance: float = WELD_TOLERANCE) -> list[Curve]:
    """The curves where the plane through `origin` with `normal` cuts `mesh` (mesh coordinates)."""
    normal = unit(np.asarray(normal, dtype=float))
    if not np.any(normal):
        raise ValueError("the section plane needs a nonzero normal")
    segments, faces = intersections.mesh_plane(mesh, normal, np.asarray(origin, dtype=float), return_faces=True)
    segments = np.asarray(segments, dtype=float).reshape(-1, 2, 3)
    keep = np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1) > tolerance
    segments, faces = segments[keep], np.asarray(faces)[keep]
    if not len(segments):
        return []
    ids = weld_points(segments.reshape(-1, 3), tolerance).reshape(-1, 2)
    position = {}
    for (a, b), (pa, pb) in zip(ids, segments):
        position.setdefault(int(a), pa)
        position.setdefault(int(b), pb)
    face_normals = np.asarray(mesh.face_normals)
    curves = []
    for chain in chain_edges(ids):
        points = np.array([position[n] for n in chain.nodes])
        n = face_normals[faces[list(chain.edges)]]
        curves.append(Curve(points, np.stack([n, n], axis=1), chain.closed))
    return curves
