"""Collision geometry: meshes split into the solids they were built from; exact where it can be."""

from __future__ import annotations

import numpy as np
import trimesh

from olp.cell.shapes import Box, Cylinder, Sphere
from olp.sim.shapes import is_convex_solid, shape_pieces, split_solids


def _boxes_sharing_an_edge():
    a = trimesh.creation.box(extents=(1, 1, 1))
    b = trimesh.creation.box(extents=(1, 1, 1))
    b.apply_translation((1, 1, 0))  # touches a along the edge x = y = 0.5
    mesh = trimesh.util.concatenate([a, b])
    mesh.merge_vertices()
    return mesh


def test_solids_sharing_an_edge_are_split_and_each_is_convex():
    mesh = _boxes_sharing_an_edge()
    solids = split_solids(np.asarray(mesh.vertices), np.asarray(mesh.faces))
    assert len(solids) == 2
    assert all(is_convex_solid(v, f) for v, f in solids)


def test_a_face_written_twice_counts_once():
    box = trimesh.creation.box(extents=(1, 2, 3))
    faces = np.vstack([box.faces, box.faces])  # e.g. two identical fence posts
    solids = split_solids(np.asarray(box.vertices), faces)
    assert len(solids) == 1 and is_convex_solid(*solids[0])


def test_a_tube_is_not_convex():
    tube = trimesh.creation.annulus(r_min=0.03, r_max=0.035, height=0.05)
    assert not is_convex_solid(np.asarray(tube.vertices), np.asarray(tube.faces))


def test_primitives_are_enclosed_not_cut():
    (box,), _ = shape_pieces(Box((0.2, 0.4, 0.6)), moving=True)
    assert np.allclose(np.abs(box.vertices), (0.1, 0.2, 0.3))
    (cylinder,), _ = shape_pieces(Cylinder(0.1, 0.5), moving=True)
    radius = np.linalg.norm(cylinder.vertices[:, :2], axis=1)
    # the polygon's sides touch the circle: its corners lie a little outside
    assert np.all(radius >= 0.1) and np.all(radius < 0.1 * 1.003)
    (ball,), _ = shape_pieces(Sphere(0.05), moving=True)
    assert np.min(np.linalg.norm(ball.vertices, axis=1)) >= 0.05


def test_demo_meshes_become_mostly_convex_pieces():
    from olp.cell.shapes import Mesh
    from tests.conftest import REPO

    conveyor = REPO / "cells" / "abb_pick_and_place" / "meshes" / "conveyor.stl"
    pieces, concave = shape_pieces(Mesh("conveyor.stl"), conveyor, moving=False)
    assert len(pieces) > 5 and concave == 0
    torch = REPO / "cells" / "kuka_arc_welding" / "meshes" / "torch.stl"
    pieces, concave = shape_pieces(Mesh("torch.stl"), torch, moving=True)
    assert concave > 0 and all(p.convex for p in pieces)  # moving bodies: hulls only
