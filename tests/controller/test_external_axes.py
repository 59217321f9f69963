"""External axes on the pendant (issue 21): the KUKA KR 16-2 with its two-axis positioner
(cells/positioner_welding, E1 tilt, E2 turn) and the ABB IRB 2600 on a linear track
(cells/track_handling, its additional axis): jogging them axis by axis within their limits and
speeds, the collision guard, teaching and touching up points with their values, the readout in mm
and degrees, points on the positioner's frame that stay on the part when it turns, and programs
taught so that run with the external axes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from olp.cell.io import load_cell
from olp.controller import T1_SPEED_LIMIT, Increment
from olp.program.targets import CartesianTarget, JointTarget
from tests.conftest import REPO
from tests.controller.conftest import Recorder, cycles, hold

WELD = (-70.0, -90.0, 90.0, 0.0, 45.0, 0.0)  # deg, the KR 16-2 beside the positioner
REACH_OUT = (90.0, 50.0, 0.0, 0.0, 40.0, 0.0)  # deg, the IRB 2600 reaching towards the stations, low


@pytest.fixture(scope="module")
def positioner():
    return load_cell(REPO / "cells" / "positioner_welding")


@pytest.fixture(scope="module")
def track():
    return load_cell(REPO / "cells" / "track_handling")


def external(ctl, override=1.0):
    ctl.set_enabling("middle")
    ctl.set_jog_override(override)
    ctl.set_jog_group("external")
    return Recorder(ctl)


def test_kuka_jogs_e1_e2_of_its_positioner(positioner, make):
    ctl = make(positioner, joints_deg=WELD)
    assert [label for _, label in ctl.jog_groups()] == ["Robot axes", "External axes E1–E6"]
    external(ctl)
    assert ctl.jog_labels() == ["E1", "E2"]
    q = ctl.joints
    tcp = np.asarray(ctl.tcp_world.position)
    ticks = []
    ctl.cycled.connect(lambda clock, _q: ticks.append(ctl.ext.copy()))
    hold(ctl, 1, +1, 0.5)  # E2: the turn
    assert ctl.ext[1] > math.radians(5.0) and ctl.ext[0] == 0.0
    assert np.array_equal(ctl.joints, q) and np.asarray(ctl.tcp_world.position) == pytest.approx(tcp)
    speed = np.abs(np.diff(np.array(ticks)[:, 1])) / ctl.dt
    e2 = ctl.external_axes[1]
    assert speed.max() <= ctl.settings.jog.axis_velocity * e2.velocity * 1.0001  # the jog share of its speed
    readout = ctl.readout()
    assert readout.ext_names == ("E1", "E2") and readout.ext_units == ("deg", "deg")
    assert readout.ext[1] == pytest.approx(math.degrees(ctl.ext[1]))
    ctl.set_increment(Increment.mm_deg(1))
    before = ctl.ext[0]
    hold(ctl, 0, -1, 0.05)
    assert math.degrees(ctl.ext[0] - before) == pytest.approx(-1.0, abs=1e-9)


def test_an_external_axis_stops_before_its_software_limit(positioner, make):
    ctl = make(positioner, joints_deg=WELD)
    upper = ctl.external_axes[0].upper
    ctl = make(positioner, joints_deg=WELD, ext=(upper - math.radians(3.0), 0.0))
    external(ctl)
    hold(ctl, 0, +1, 1.0)
    assert ctl.messages.texts[0] == "Software limit switch E1 +"
    assert 0.0 < upper - ctl.ext[0] < math.radians(1.0)
    hold(ctl, 0, -1, 0.1)  # and back out of it
    assert upper - ctl.ext[0] > math.radians(0.5)


def test_abb_jogs_its_track_carrying_the_tcp_under_the_t1_cap(track, make):
    ctl = make(track, joints_deg=REACH_OUT, ext=(2.0,))
    assert [label for _, label in ctl.jog_groups()] == ["Robot", "Additional axes"]
    external(ctl)
    assert ctl.jog_labels() == ["track1 1"]
    tcp = np.asarray(ctl.tcp_world.position)
    path = []
    ctl.cycled.connect(lambda clock, _q: path.append(np.asarray(ctl.tcp_world.position)))
    hold(ctl, 0, +1, 0.6)
    moved = np.asarray(ctl.tcp_world.position) - tcp
    assert moved[0] == pytest.approx(ctl.ext[0] - 2.0) and moved[0] > 0.05  # the robot rides on the track
    speeds = np.linalg.norm(np.diff(np.array(path), axis=0), axis=1) / ctl.dt
    assert speeds.max() <= T1_SPEED_LIMIT * 1.0001
    assert ctl.readout().ext == pytest.approx((ctl.ext[0] * 1000.0,)) and ctl.readout().ext_units == ("mm",)
    assert not hold(ctl, 3, +1, 0.05)  # one additional axis: the other rows move none
    assert "1 external axes" in ctl.messages.texts[0]


def test_the_track_stops_before_the_arm_hits_a_station(track, make):
    ctl = make(track, joints_deg=REACH_OUT, ext=(1.05,), collisions=True)
    external(ctl)
    hold(ctl, 0, -1, 2.0)  # towards station A's table
    assert ctl.messages.texts[0].startswith("Collision ahead: robot r1 link_4 - fixture table_a")
    assert 0.8 < ctl.ext[0] < 1.1
    stopped = ctl.ext[0]
    hold(ctl, 0, +1, 0.2)  # away from it is allowed
    assert ctl.ext[0] > stopped


def test_teaching_on_the_positioner_records_e1_e2_and_touch_up_updates_them(positioner, make):
    ctl = make(positioner, joints_deg=WELD, ext=(math.radians(30.0), math.radians(-45.0)))
    ctl.set_base("pipe")
    line = ctl.record("PTP")
    target = ctl.program.points[ctl.program.instructions[line].target.name]
    assert isinstance(target, CartesianTarget) and target.frame == "pipe"
    assert target.ext.units == ("deg", "deg") and target.ext.display == pytest.approx((30.0, -45.0))
    # the point is on the part: in the pipe frame where the positioner stood when it was taught
    assert np.asarray(ctl.tcp_in("pipe").position) == pytest.approx(target.pose.position, abs=1e-9)
    external(ctl)
    ctl.set_increment(Increment.mm_deg(10))
    hold(ctl, 1, +1, 0.05)  # E2 + 10 deg: the part turns under the standing torch
    world_point = ctl.frame_pose("pipe") @ target.pose  # where the taught point is now
    part = ctl.cell.part("pipe_body")
    part_now = ctl.frame_pose(part.frame) @ part.pose
    assert np.asarray((part_now.inv() @ world_point).position) == pytest.approx(
        np.asarray(part.pose.inv().transform_points(np.asarray(target.pose.position)[None])[0]), abs=1e-9)
    assert np.linalg.norm(np.asarray(world_point.position) - ctl.tcp_world.position) > 0.01  # it went with the part
    assert ctl.touch_up(line) is not None
    touched = ctl.program.points[target and ctl.program.instructions[line].target.name]
    assert touched.ext.display == pytest.approx((30.0, -35.0))
    assert np.asarray(touched.pose.position) == pytest.approx(ctl.tcp_in("pipe").position, abs=1e-9)


def test_touch_up_of_a_joint_target_records_the_track(track, make):
    ctl = make(track, joints_deg=REACH_OUT, ext=(0.5,))
    line = ctl.record("PTP")
    name = ctl.program.instructions[line].target.name
    ctl.program.points[name] = JointTarget(tuple(ctl.joints))  # a joint target, as taught elsewhere
    ctl.document.replace_program(ctl.program, "joint target")
    external(ctl)
    ctl.set_increment(Increment.mm_deg(10))
    hold(ctl, 0, +1, 0.05)
    ctl.touch_up(line)
    touched = ctl.program.points[name]
    assert isinstance(touched, JointTarget) and touched.ext.display == pytest.approx((510.0,))


def test_cartesian_jogging_follows_the_base_where_the_track_put_it(track, make):
    ctl = make(track, joints_deg=REACH_OUT, ext=(1.8,))
    ctl.set_enabling("middle")
    ctl.set_coordinates("world")
    ctl.set_increment(Increment.mm_deg(10))
    before = np.asarray(ctl.tcp_world.position)
    hold(ctl, 2, +1, 0.05)  # Z + 10 mm
    assert np.asarray(ctl.tcp_world.position) - before == pytest.approx([0.0, 0.0, 0.01], abs=1e-6)
    cycles(ctl, 0.05)
    # the readout in the robot base: the arm's own forward kinematics, wherever the track has it
    tcp = ctl.robot.fk_matrix(ctl.q) @ track.tool(ctl.tool).tcp.matrix
    assert np.allclose(ctl.tcp_in("robot").matrix, tcp, atol=1e-9)


def test_a_program_taught_along_the_track_runs_with_it(track, make):
    ctl = make(track, joints_deg=REACH_OUT, ext=(0.0,))
    ctl.record("PTP")  # at the track's home
    first = ctl.tcp_world
    external(ctl)
    ctl.set_increment(Increment.mm_deg(10))
    for _ in range(3):
        hold(ctl, 0, +1, 0.05)
    ctl.record("PTP")  # 30 mm along the track
    second = ctl.tcp_world
    ctl.set_pointer(0)
    ctl.set_enabling("released")
    ctl.set_enabling("middle")
    assert ctl.start(), ctl.messages.texts[:1]
    ctl.run_until_idle()  # BCO: back to the first point, the track home
    assert ctl.messages.texts[0] == "BCO reached" and ctl.ext[0] == pytest.approx(0.0, abs=1e-9)
    assert ctl.tcp_world.isclose(first, tol_pos=1e-6, tol_ang=1e-5)
    assert ctl.start(), ctl.messages.texts[:1]
    ctl.run_until_idle()
    assert ctl.ext[0] == pytest.approx(0.03, abs=1e-9) and ctl.pointer == 1
    assert ctl.tcp_world.isclose(second, tol_pos=1e-6, tol_ang=1e-5)


def test_a_program_on_the_turning_pipe_runs_with_the_positioner(positioner, make):
    ctl = make(positioner, joints_deg=WELD)
    ctl.set_base("pipe")
    ctl.record("PTP")
    external(ctl)
    ctl.set_increment(Increment.mm_deg(10))
    hold(ctl, 1, +1, 0.05)  # E2 + 10 deg: the part turns under the torch
    ctl.set_jog_group("robot")
    ctl.set_coordinates("base")
    hold(ctl, 2, +1, 0.05)  # 10 mm along the pipe frame's z
    ctl.record("LIN")
    taught = ctl.tcp_in("pipe")
    ctl.set_pointer(0)
    ctl.set_enabling("released")
    ctl.set_enabling("middle")
    ctl.start()
    ctl.run_until_idle()  # BCO: E2 back to 0
    assert ctl.ext == pytest.approx([0.0, 0.0], abs=1e-9)
    assert ctl.start(), ctl.messages.texts[:1]
    ctl.run_until_idle()
    assert ctl.pointer == 1 and math.degrees(ctl.ext[1]) == pytest.approx(10.0, abs=1e-6)
    assert ctl.tcp_in("pipe").isclose(taught, tol_pos=1e-6, tol_ang=1e-5)  # on the part where it was taught
