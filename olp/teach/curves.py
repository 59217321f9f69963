"""Curve-teaching from meshes (lecture 14.3.2): find the curves a tool can follow on a part and
get them as `Curve`s, ready for `olp.teach.statements.teach_curve`.

    edges = MeshEdges(mesh)                     # sharp edges (dihedral angle) and boundaries
    curves = feature_curves(mesh)               # chained into polylines, closed or open
    seam = edges.curve(edges.extend(k))         # a picked edge grown along tangent-continuous ones
    cut = section_curves(mesh, origin, normal)  # where a plane cuts the surface
    fewer = resample(seam, chordal=5e-5, angular=radians(5))

Meshes are trimesh meshes in metres; `olp.teach.bodies.body_mesh(cell, name)` gives a cell
body's surface in its frame.
"""

from __future__ import annotations

import math

import trimesh

from olp.teach.edges import SHARP_ANGLE, TANGENT_ANGLE, MeshEdges
from olp.teach.polyline import Curve, corner_indices, resample, resample_indices, split_at_corners
from olp.teach.sections import section_curves


def feature_curves(mesh: trimesh.Trimesh, sharp_angle: float = SHARP_ANGLE) -> list[Curve]:
    """Sharp edges (faces meeting at more than `sharp_angle`) chained into curves."""
    return MeshEdges(mesh, sharp_angle).sharp_chains()


def boundary_loops(mesh: trimesh.Trimesh) -> list[Curve]:
    """The open borders of a surface (edges with one face), chained."""
    return MeshEdges(mesh, math.pi).boundary_loops()


def extend_edge(mesh_or_edges, edge: int, tangent_angle: float = TANGENT_ANGLE) -> Curve:
    """The curve through candidate edge `edge`, grown along tangent-continuous candidate edges."""
    edges = mesh_or_edges if isinstance(mesh_or_edges, MeshEdges) else MeshEdges(mesh_or_edges)
    return edges.curve(edges.extend(edge, tangent_angle))


__all__ = [
    "Curve", "MeshEdges", "boundary_loops", "corner_indices", "extend_edge", "feature_curves", "resample",
    "resample_indices", "section_curves", "split_at_corners",
]
