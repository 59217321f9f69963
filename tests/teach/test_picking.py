"""Edge picking as geometry: the ray's first surface hides the edges behind it."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from olp.teach.picking import closest_to_ray, pick_segment, ray_hit


def test_ray_hits_the_nearest_face_of_a_box():
    box = trimesh.creation.box(extents=(0.2, 0.2, 0.2))
    assert ray_hit([0, 0, 1.0], [0, 0, -1.0], box.triangles) == pytest.approx(0.9)
    assert ray_hit([0.5, 0, 1.0], [0, 0, -1.0], box.triangles) == np.inf


def test_the_segment_point_nearest_to_a_ray():
    point = closest_to_ray(np.array([[0, -1, 0.0]]), np.array([[0, 1, 0.0]]), [1, 0.3, 1],
                           np.array([-1, 0, -1]) / np.sqrt(2))
    assert np.allclose(point, [[0, 0.3, 0]])


def test_an_edge_behind_a_surface_is_not_picked():
    # two parallel edges along x under the pixel: one at depth 1, one at depth 2 behind a face at 1.5
    a = np.array([[-1.0, 0, 0.0], [-1.0, 0, -1.0]])
    b = np.array([[1.0, 0, 0.0], [1.0, 0, -1.0]])
    pixels_a, pixels_b = np.array([[0.0, 100], [0.0, 101]]), np.array([[200.0, 100], [200.0, 101]])
    front = np.array([True, True])
    args = (pixels_a, pixels_b, front, a, b, [0, 0, 1.0], [0, 0, -1.0])
    assert pick_segment((100, 101), *args, hit_distance=np.inf, radius_px=5) == 1
    assert pick_segment((100, 101), *args, hit_distance=1.5, radius_px=5) == 0
    assert pick_segment((100, 140), *args, hit_distance=np.inf, radius_px=5) is None
