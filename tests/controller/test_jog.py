"""Jogging: T1 speed on every cycle, smooth ramps, increments, coordinate systems, and stopping
before limits, singularities and collisions without ever passing them."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.controller import CYCLE, T1_SPEED_LIMIT, Increment
from olp.robot.batch import singularity_measures
from tests.controller.conftest import Recorder, hold

JOGS = [("axis", row) for row in range(6)] + [("world", row) for row in range(6)] + [
    ("tool", row) for row in range(3, 6)]


def ready(ctl, coordinates="axis", override=1.0):
    ctl.set_enabling("middle")
    ctl.set_jog_override(override)
    ctl.set_coordinates(coordinates)
    return Recorder(ctl)


@pytest.mark.parametrize("coordinates,row", JOGS)
def test_t1_speed_cap_holds_on_every_jog_cycle(weld_cell, make, coordinates, row):
    ctl = make(weld_cell)
    rec = ready(ctl, coordinates)
    hold(ctl, row, +1, 0.8)
    speeds = rec.speeds()
    assert len(speeds) > 40
    assert speeds.max() <= T1_SPEED_LIMIT * 1.0001, f"{speeds.max() * 1000:.1f} mm/s"
    assert ctl.messages.find("speed") is None
    if coordinates == "world" and row < 3:
        assert speeds.max() > 0.9 * T1_SPEED_LIMIT  # translations do use the full T1 speed


def test_jogging_ramps_smoothly_under_the_acceleration_limit(weld_cell, make):
    ctl = make(weld_cell)
    rec = ready(ctl)
    hold(ctl, 0, +1, 0.6)
    q = np.array(rec.q)[:, 0]
    velocity = np.diff(q) / CYCLE
    acceleration = np.diff(velocity) / CYCLE
    limit = ctl.settings.jog.axis_acceleration * ctl.robot.acceleration_limits[0]
    assert np.abs(acceleration).max() <= limit * 1.01
    assert abs(velocity[0]) < 0.1 * abs(velocity).max()  # starts gently ...
    assert abs(velocity[-1]) < 0.1 * abs(velocity).max()  # ... and stops gently
    jerk = np.diff(acceleration) / CYCLE
    assert np.abs(jerk).max() <= ctl.settings.jog.axis_jerk * ctl.robot.jerk_limits[0] * 1.05


def test_increments_move_exactly_one_step(weld_cell, make):
    ctl = make(weld_cell)
    ready(ctl, "world")
    ctl.set_increment(Increment.mm_deg(10))
    before = ctl.tcp_world
    hold(ctl, 2, -1, 0.05)  # a short press: the increment completes by itself
    moved = np.asarray(ctl.tcp_world.position) - before.position
    assert moved == pytest.approx([0.0, 0.0, -0.010], abs=1e-7)
    assert ctl.tcp_world.distance(before)[1] < 1e-7

    ctl.set_coordinates("axis")
    ctl.set_increment(Increment.mm_deg(1))
    a1 = ctl.axes_deg[0]
    hold(ctl, 0, +1, 0.05)
    assert ctl.axes_deg[0] - a1 == pytest.approx(1.0, abs=1e-9)

    ctl.set_coordinates("tool")
    ctl.set_increment(Increment.mm_deg(0.1))
    before = ctl.tcp_world
    hold(ctl, 2, +1, 0.05)
    step = before.inv() @ ctl.tcp_world  # in the tool's own frame
    assert step.position == pytest.approx((0.0, 0.0, 0.0001), abs=1e-9)


def test_kuka_a_b_c_keys_turn_about_z_y_x_around_the_tcp(weld_cell, make):
    ctl = make(weld_cell)
    ready(ctl, "world")
    assert ctl.jog_labels() == ["X", "Y", "Z", "A", "B", "C"]
    ctl.set_increment(Increment.mm_deg(1))
    before = ctl.tcp_world
    hold(ctl, 3, +1, 0.05)  # A
    turn = ctl.tcp_world.rotation @ before.rotation.T
    assert np.asarray(ctl.tcp_world.position) == pytest.approx(before.position, abs=1e-9)
    axis = np.array([turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0], turn[1, 0] - turn[0, 1]])
    assert axis / np.linalg.norm(axis) == pytest.approx([0, 0, 1], abs=1e-6)
    assert math.degrees(ctl.tcp_world.distance(before)[1]) == pytest.approx(1.0, abs=1e-6)


def test_axis_jog_stops_before_the_software_limit_switch(weld_cell, make):
    ctl = make(weld_cell)
    rec = ready(ctl)
    upper = ctl.robot.upper[2]
    hold(ctl, 2, +1, 12.0)
    assert ctl.messages.texts[0] == "Software limit switch A3 +"
    q3 = np.array(rec.q)[:, 2]
    assert q3.max() < upper  # never past it ...
    assert upper - ctl.joints[2] < math.radians(1.0)  # ... and stopped close to it
    stopped = ctl.joints
    hold(ctl, 2, +1, 0.5)  # pressing on does not creep past
    assert ctl.joints[2] < upper and ctl.joints[2] - stopped[2] < math.radians(0.2)
    hold(ctl, 2, -1, 0.3)  # away from the limit is fine
    assert ctl.joints[2] < stopped[2] - math.radians(3)


def test_cartesian_jog_stops_before_the_wrist_singularity(weld_cell, make):
    ctl = make(weld_cell)
    rec = ready(ctl, "world")
    hold(ctl, 4, -1, 5.0)  # B-: bends the wrist straight
    assert ctl.messages.texts[0] == "Singularity A5 (wrist)"
    wrist = singularity_measures(ctl.robot, np.array(rec.q))["wrist"]
    assert wrist.min() >= ctl.settings.guard.wrist  # never inside the 5 deg zone
    assert math.degrees(wrist[-1]) < 6.0
    hold(ctl, 4, +1, 0.3)  # back out of it is allowed
    assert singularity_measures(ctl.robot, ctl.joints[None])["wrist"][0] > wrist[-1]


def test_cartesian_jog_in_a_singularity_only_moves_out_of_it(weld_cell, make):
    ctl = make(weld_cell, joints_deg=(0, -90, 90, 0, 0, 0))  # KUKA's home: A5 = 0
    ready(ctl, "world")
    before = ctl.joints
    hold(ctl, 0, +1, 0.3)
    assert np.allclose(ctl.joints, before, atol=1e-6)
    assert ctl.messages.texts[0] == "Singularity A5 (wrist)"
    ctl.set_coordinates("axis")
    hold(ctl, 4, +1, 0.5)  # A5 by axis, then Cartesian works
    ctl.set_coordinates("world")
    x = ctl.tcp_world.position[0]
    hold(ctl, 0, +1, 0.2)
    assert ctl.tcp_world.position[0] - x > 0.05


def test_jog_stops_before_a_collision_and_never_touches(pillar_cell, make):
    ctl = make(pillar_cell, joints_deg=(-50, 0, 0, 0, 60, 0), collisions=True)
    rec = ready(ctl, "world")
    hold(ctl, 1, +1, 6.0)  # +Y: towards the pillar
    assert ctl.messages.texts[0] == "Collision ahead: tool spindle - fixture pillar"
    world = ctl._world
    nearest = []
    for q in rec.q[::5] + [rec.q[-1]]:
        world.set_joints(q)
        hits = [p for p in world.closest(0.02) if "pillar" in p.pair.bodies]
        nearest.append(min((p.distance for p in hits), default=0.02))
    assert min(nearest) > 0.0  # never touched the pillar
    assert nearest[-1] < ctl.settings.guard.clearance + 0.003  # stopped just outside the margin
    stopped = ctl.joints
    hold(ctl, 1, -1, 0.3)  # backing away is allowed
    assert ctl.joints[0] != stopped[0]


def test_a_key_pressed_while_the_previous_jog_brakes_starts_when_the_robot_stands(weld_cell, make):
    """A5+ held, released, and A2+ pressed at once while A5 still brakes: A2+ is not lost. The
    message window says it waits, and A2 moves once the robot stands, while the key is held."""
    from tests.controller.conftest import cycles

    ctl = make(weld_cell)
    ready(ctl)
    assert ctl.jog_press(4, +1)
    cycles(ctl, 0.9)
    ctl.jog_release(4)
    before = ctl.q.copy()
    assert not ctl.jog_press(1, +1)  # A5 still brakes
    assert "waits until the previous jog has stopped" in ctl.messages.find("queued").text
    cycles(ctl, 1.0)
    assert ctl.q[1] - before[1] > math.radians(1.0)  # A2 moved after the brake
    ctl.jog_release(1)
    ctl.run_until_idle()


def test_a_queued_key_let_go_before_the_brake_ends_does_nothing(weld_cell, make):
    from tests.controller.conftest import cycles

    ctl = make(weld_cell)
    ready(ctl)
    assert ctl.jog_press(4, +1)
    cycles(ctl, 0.9)
    ctl.jog_release(4)
    assert not ctl.jog_press(1, +1)
    ctl.jog_release(1)
    q = ctl.q.copy()
    ctl.run_until_idle()
    assert abs(ctl.q[1] - q[1]) < 1e-9



_angles = st.tuples(*[st.floats(-180.0, 180.0)] * 3)
_mm = st.tuples(*[st.floats(-800.0, 800.0)] * 3)


@settings(max_examples=15, deadline=None)
@given(base_xyz=_mm, base_abc=_angles, tool_xyz=_mm, tool_abc=_angles, frame_abc=_angles,
       s=st.tuples(*[st.floats(-0.5, 0.5)] * 6))
def test_cartesian_map_flange_is_base_inverse_tcp_tool_inverse(base_xyz, base_abc, tool_xyz, tool_abc, frame_abc, s):
    """The jog's flange for a step s: base^-1 @ TCP(s) @ tool^-1, TCP(s) the TCP at the key press
    moved by s[:3] along and turned by s[3:] about the jog frame's axes (about the TCP)."""
    from olp.controller.jog_maps import CartesianMap
    from olp.geometry import Pose
    from olp.robot.library import load_robot

    robot = load_robot("kuka_kr6_r900_sixx")  # the library caches it
    q0 = np.radians((0.0, -90.0, 90.0, 0.0, 30.0, 0.0))
    base, tool = Pose.from_kuka_abc(*base_xyz, *base_abc), Pose.from_kuka_abc(*tool_xyz, *tool_abc)
    frame = Pose.from_kuka_abc(0, 0, 0, *frame_abc).rotation
    tcp0 = base @ robot.fk(q0) @ tool
    turn = Pose.from_rotvec((0.0, 0.0, 0.0), frame @ np.asarray(s[3:])).rotation
    tcp = Pose.from_rotation(turn @ tcp0.rotation, np.asarray(tcp0.position) + frame @ np.asarray(s[:3]))
    expected = base.inv() @ tcp @ tool.inv()
    got = CartesianMap(robot, base.matrix, tool.matrix, q0, frame).flange(np.asarray(s))
    assert got == pytest.approx(expected.matrix, abs=1e-9)
