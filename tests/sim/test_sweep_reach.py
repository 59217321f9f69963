"""How far a pair is measured beyond its last clearance changes the cost of a query, not what the
sweep finds: a near miss of a concave fixture (an L-shaped plate, checked as its exact triangle
mesh) is the same clearance warning, at the same nearest distance, with the short reach against
triangle meshes (SweepOptions.min_reach_concave) as with the 5 mm of other pairs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from olp.cell.model import Cell, Part, RobotPlacement
from olp.cell.shapes import Mesh
from olp.geometry import Pose
from olp.sim.sweep import Phase, SweepOptions, sweep
from olp.sim.world import World
from tests.sim.conftest import SWING, two_sample_path


def l_plate(path, thickness: float = 0.005) -> None:
    """An upright L: 600 x 600 mm with a 200 x 200 mm notch at one lower corner, `thickness` thick
    (y), as an STL in m (the plate of plate_cell with a corner cut away: concave)."""
    import trimesh

    outline = [(-0.3, -0.3), (0.1, -0.3), (0.1, -0.1), (0.3, -0.1), (0.3, 0.3), (-0.3, 0.3)]  # (x, z)
    n = len(outline)
    vertices = [(x, y, z) for y in (-thickness / 2, thickness / 2) for x, z in outline]
    fan = [(2, 3, 4), (2, 4, 5), (2, 5, 0), (2, 0, 1)]  # from the inner corner: the L in four triangles
    faces = [tuple(reversed(f)) for f in fan] + [tuple(v + n for v in f) for f in fan]
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, j, j + n), (i, j + n, i + n)]
    mesh = trimesh.Trimesh(np.array(vertices), np.array(faces), process=True)
    trimesh.repair.fix_normals(mesh)
    mesh.export(path)


@pytest.fixture(scope="module")
def l_cell(tmp_path_factory):
    file = tmp_path_factory.mktemp("l_plate") / "l_plate.stl"
    l_plate(file)
    angle = math.radians(45.0)
    plate = Part("plate", Mesh(str(file), unit="m"),
                 Pose.from_xyz_rpy(0.45 * math.cos(angle), 0.45 * math.sin(angle), 0.6, 0.0, 0.0, angle),
                 kind="fixture")
    return Cell("l_plate_test", robots=(RobotPlacement("r1", "kuka_kr6_r900_sixx"),), parts=(plate,))


def test_a_near_miss_of_a_concave_fixture_is_found_alike_with_the_short_reach(l_cell):
    q0, q1 = SWING[0].copy(), SWING[1].copy()
    q0[1] = q1[1] = np.radians(-112)  # arm raised: the wrist passes just above the plate
    path = two_sample_path(q0, q1)
    with World(l_cell) as world:
        assert [m.body for m in world.members if m.concave] == ["plate"]
        nearest = np.inf
        for time in np.linspace(0.0, 1.0, 201):
            world.set_joints(path.at(time))
            nearest = min([nearest] + [p.distance for p in world.closest(0.2) if "plate" in p.pair.bodies])
        assert 0.0 < nearest < 0.05
        for clearance, kinds in ((nearest + 0.001, ["clearance"]), (nearest - 0.001, [])):
            found = {}
            for reach in (0.001, 0.005):
                options = SweepOptions(clearance=clearance, min_reach_concave=reach)
                found[reach] = sweep(world, path, [Phase(0.0, 1.0)], options).episodes
                assert [e.kind for e in found[reach]] == kinds
            for episode in found[0.001] + found[0.005]:
                assert abs(episode.distance - nearest) < 0.001
