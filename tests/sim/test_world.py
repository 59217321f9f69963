"""The PyBullet world of a cell: exact distances, the pairs it checks, tools and gripped parts."""

from __future__ import annotations

import numpy as np
import pytest

from olp.cell.model import AllowedCollision, Cell, Part, RobotPlacement
from olp.cell.shapes import Box, Cylinder
from olp.geometry import Pose
from olp.sim.world import World
from tests.sim.conftest import demo


def _two_boxes(gap: float, allowed=()):
    parts = (
        Part("a", Box((0.1, 0.1, 0.1)), Pose.from_translation(1.0, 1.0, 0.05), kind="part"),
        Part("b", Box((0.1, 0.1, 0.1)), Pose.from_translation(1.1 + gap, 1.0, 0.05), kind="fixture"),
        Part("c", Cylinder(0.05, 0.1), Pose.from_translation(1.0, 1.3, 0.05), kind="fixture"),
    )
    return Cell("boxes", robots=(RobotPlacement("r1", "abb_irb120"),), parts=parts,
                allowed_collisions=tuple(AllowedCollision(*p) for p in allowed))


@pytest.mark.parametrize("gap", [0.05, 0.001, 0.0, -0.002, -0.02])
def test_distances_are_exact_margin_taken_off(gap):
    with World(_two_boxes(gap)) as world:
        world.set_joints(world.robot.home)
        world.grip("a")  # a part only moves when gripped; grip it to pair it with the fixtures
        pair = next(p for p in world.pairs() if p.bodies == ("a", "b"))
        prox = world.closest_points(pair, 0.1)
    assert prox.distance == pytest.approx(gap, abs=1e-6)


def test_a_cylinder_is_measured_to_its_round_surface():
    with World(_two_boxes(0.05)) as world:
        world.grip("a")
        pair = next(p for p in world.pairs() if p.bodies == ("a", "c"))
        prox = world.closest_points(pair, 1.0)
    assert prox.distance == pytest.approx(0.3 - 0.05 - 0.05, abs=2e-4)  # polygon vs circle: < 0.1 mm


def test_each_world_has_its_own_client_and_closes_it():
    cell = _two_boxes(0.05)
    with World(cell) as one, World(cell) as two:
        assert one.client != two.client
    assert one.client is None and two.client is None


def test_adjacent_links_and_allowed_pairs_are_not_checked():
    cell, program = demo("kuka_arc_welding")
    with World(cell) as world:
        pairs = world.pairs()
        labels = {(p.a.label, p.b.label) for p in pairs}
    assert ("r1/link_2", "r1/link_1") not in labels  # adjacent
    assert ("r1/link_3", "r1/link_1") in labels  # self-collision two links apart
    assert not any("pedestal" in p.bodies and "r1" in p.bodies for p in pairs)  # allowed in cell.xml
    assert not any(set(p.bodies) == {"torch", "seams"} for p in pairs)
    assert ("torch", "r1/link_4") in labels and ("torch", "weldment") in labels
    assert not any(p.a.body == "torch" and p.b.link == "link_6" for p in pairs)  # it sits on link_6


def test_the_tool_follows_the_flange_and_its_tcp_is_where_the_cell_says():
    cell, _ = demo("kuka_arc_welding")
    with World(cell) as world:
        q = np.radians([10, -80, 100, 20, 30, 40])
        world.set_joints(q)
        expected = cell.robot().base @ world.robot.fk(q) @ cell.tool("torch").tcp
        assert np.allclose(world.tcp_position("torch"), expected.position, atol=1e-6)
        tool_pose = world.p.getBasePositionAndOrientation(world.uid("torch"), physicsClientId=world.client)
        assert np.allclose(tool_pose[0], (cell.robot().base @ world.robot.fk(q)).position, atol=1e-6)


def test_a_gripped_part_moves_with_the_flange_and_stays_where_released():
    cell, _ = demo("abb_pick_and_place")
    with World(cell) as world:
        q0 = world.robot.home
        world.set_joints(q0)
        before = world.part_pose("box_1")
        world.grip("box_1")
        q1 = q0 + np.radians([30, 0, 0, 0, 0, 0])
        world.set_joints(q1)
        moved = world.part_pose("box_1")
        expected = world.flange_pose() @ world.gripped["box_1"]
        assert moved.isclose(expected, 1e-9, 1e-9) and not moved.isclose(before, 1e-3, 1e-3)
        assert any(p.a.body == "box_1" and p.category == "part-cell" for p in world.pairs())
        world.release("box_1")
        world.set_joints(q0)
        assert world.part_pose("box_1").isclose(moved, 1e-9, 1e-9)
        assert not any(p.a.body == "box_1" for p in world.pairs())  # lying still again
        world.reset()
        assert world.part_pose("box_1").isclose(before, 1e-9, 1e-9)


def test_reset_puts_back_a_part_still_gripped():
    """A part gripped until the reset (a check ending with it on the gripper) lies where the cell
    puts it again, in PyBullet too: the next check's distances to it are from there."""
    cell, _ = demo("abb_pick_and_place")
    with World(cell) as world:
        uid = world.uid("box_1")
        world.set_joints(world.robot.home)
        made = world.p.getBasePositionAndOrientation(uid, physicsClientId=world.client)
        world.grip("box_1")
        world.set_joints(world.robot.home + np.radians([30, 0, 0, 0, 0, 0]))
        carried = world.p.getBasePositionAndOrientation(uid, physicsClientId=world.client)
        assert not np.allclose(carried[0], made[0], atol=1e-3)
        world.reset()
        back = world.p.getBasePositionAndOrientation(uid, physicsClientId=world.client)
        assert np.allclose(back[0], made[0], atol=1e-9) and np.allclose(back[1], made[1], atol=1e-9)
        assert "box_1" not in world.gripped


def test_closest_names_bodies_and_links():
    cell, _ = demo("collision_demo")
    with World(cell) as world:
        world.set_joints(np.radians([-90, 30, 0, 0, 30, 0]))  # reaching into the pillar (the base is turned 90 deg)
        hits = [p for p in world.closest(0.0) if p.distance < 0]
    assert any(p.pair.bodies == ("r1", "pillar") and p.pair.links[0].startswith("link_") for p in hits)


def test_set_state_carries_a_part_at_a_given_grip():
    cell, _ = demo("abb_pick_and_place")
    with World(cell) as world:
        offset = Pose.from_translation(0.0, 0.0, 0.125)
        world.set_state(world.robot.home, gripped={"box_2": offset})
        assert world.part_pose("box_2").isclose(world.flange_pose() @ offset, 1e-9, 1e-9)
        world.set_state(world.robot.home, gripped={})
        assert "box_2" not in world.gripped
