"""The pendant on a FANUC robot (the LR Mate 200iD of cells/fanuc_conveyor): the jog tests of the
KUKA/ABB controller repeated (T1 speed on every cycle, increments, W P R keys, stopping before a
limit), FANUC's COORD cycling and labels, its override steps and alarm style, and the readout
(W P R, CONFIG, J3 against the horizon)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from olp.cell.io import load_cell
from olp.controller import T1_SPEED_LIMIT, Increment
from olp.controller import conventions
from olp.controller.messages import MessageList
from olp.controller.state import Mode
from tests.conftest import REPO
from tests.controller.conftest import Recorder, cycles, hold, run_through

READY = (0.0, 10.0, 0.0, 0.0, -60.0, 0.0)  # deg (URDF): forearm level-ish, wrist bent out of its singularity


@pytest.fixture(scope="module")
def conveyor():
    return load_cell(REPO / "cells" / "fanuc_conveyor")


def ready(ctl, coordinates="axis", override=1.0):
    ctl.set_enabling("middle")
    ctl.set_shift(True)  # FANUC: SHIFT + jog key
    ctl.set_jog_override(override)
    ctl.set_coordinates(coordinates)
    return Recorder(ctl)


def test_coord_cycles_joint_jgfrm_world_tool_user(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    assert [label for _, label in ctl.coordinate_systems()] == ["JOINT", "JGFRM", "WORLD", "TOOL", "USER"]
    order = ["axis"]
    for _ in range(5):
        order.append(conventions.next_coordinates("FANUC", order[-1]))
    assert order == ["axis", "robot", "world", "tool", "base", "axis"]
    ctl.set_coordinates("axis")
    assert ctl.jog_labels() == ["J1", "J2", "J3", "J4", "J5", "J6"]
    ctl.set_coordinates("world")
    assert ctl.jog_labels() == ["X", "Y", "Z", "W", "P", "R"]


@pytest.mark.parametrize("coordinates,row", [("axis", 0), ("axis", 2), ("world", 0), ("world", 2), ("tool", 4)])
def test_t1_speed_cap_holds_on_every_jog_cycle(conveyor, make, coordinates, row):
    ctl = make(conveyor, joints_deg=READY)
    rec = ready(ctl, coordinates)
    hold(ctl, row, +1, 0.6)
    speeds = rec.speeds()
    assert len(speeds) > 20
    assert speeds.max() <= T1_SPEED_LIMIT * 1.0001, f"{speeds.max() * 1000:.1f} mm/s"


def test_w_p_r_keys_turn_about_x_y_z_around_the_tcp(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ready(ctl, "world")
    ctl.set_increment(Increment.mm_deg(1))
    for row, axis in ((3, [1, 0, 0]), (4, [0, 1, 0]), (5, [0, 0, 1])):
        before = ctl.tcp_world
        hold(ctl, row, +1, 0.05)
        turn = ctl.tcp_world.rotation @ before.rotation.T
        assert np.asarray(ctl.tcp_world.position) == pytest.approx(before.position, abs=1e-8)
        vector = np.array([turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0], turn[1, 0] - turn[0, 1]])
        assert vector / np.linalg.norm(vector) == pytest.approx(axis, abs=1e-6)
        assert math.degrees(ctl.tcp_world.distance(before)[1]) == pytest.approx(1.0, abs=1e-6)


def test_increments_move_one_step_and_j3_reads_against_the_horizon(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ready(ctl, "axis")
    ctl.set_increment(Increment.mm_deg(1))
    j2, j3 = ctl.axes_deg[1], ctl.axes_deg[2]
    assert j3 == pytest.approx(READY[2] - READY[1])  # FANUC's J3 = URDF J3 - J2
    hold(ctl, 1, +1, 0.05)  # J2 key
    assert ctl.axes_deg[1] - j2 == pytest.approx(1.0, abs=1e-9)
    readout = ctl.readout()
    assert readout.config == "N U T, 0, 0, 0"
    a, b, c = readout.abc_deg
    assert readout.wpr_deg == (c, b, a)


def test_axis_jog_stops_before_the_software_limit_switch(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    rec = ready(ctl)
    upper = ctl.robot.upper[0]
    ctl.set_jog_override(1.0)
    hold(ctl, 0, +1, 14.0)
    assert ctl.messages.texts[0] == "MOTN-017 Limit error (G:1^A:1^): Software limit switch J1 +"
    assert next(iter(ctl.messages)).plain == "Software limit switch J1 +"
    q1 = np.array(rec.q)[:, 0]
    assert q1.max() < upper and upper - ctl.joints[0] < math.radians(1.0)


def test_jogging_is_allowed_in_t1_and_t2():
    assert conventions.jog_modes("FANUC") == (Mode.T1, Mode.T2)


def test_override_steps_vfine_fine_1_percent_steps_to_5_then_5_percent_steps():
    steps = conventions.override_steps("FANUC")
    assert [s.label for s in steps[:9]] == ["VFINE", "FINE", "1%", "2%", "3%", "4%", "5%", "10%", "15%"]
    assert [s.percent for s in steps[2:]] == [1.0, 2.0, 3.0, 4.0] + [float(p) for p in range(5, 101, 5)]
    assert steps[-1].label == "100%" and steps[-1].percent == 100.0
    assert steps[0].percent is None and steps[1].percent is None  # incremental jogging
    assert conventions.step_override("FANUC", "FINE", up=True).label == "1%"
    assert conventions.step_override("FANUC", "VFINE", up=False).label == "VFINE"
    assert conventions.step_override("FANUC", "100%", up=True).label == "100%"
    assert conventions.step_override("KUKA", "50%", up=True) is None


def test_alarm_style():
    assert conventions.alarm_text("FANUC", "limit", "Software limit switch J3 +", axis=3) == \
        "MOTN-017 Limit error (G:1^A:3^): Software limit switch J3 +"
    assert conventions.alarm_text("FANUC", "estop", "E-stop pressed").startswith("SRVO-001 Operator panel E-stop")
    assert conventions.alarm_text("KUKA", "limit", "Software limit switch A3 +") == "Software limit switch A3 +"


def test_the_message_window_shows_fanuc_alarms_and_the_others_olp_words(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ctl.safety.press_estop()
    message = ctl.messages.find("estop")
    assert message.text == "SRVO-001 Operator panel E-stop: E-stop pressed" and message.plain == "E-stop pressed"
    assert message.blocking and not ctl.messages.acknowledge(message.id)  # still pressed
    ctl.safety.release_estop()
    assert ctl.messages.acknowledge(message.id)
    messages = MessageList(style=conventions.alarm_style("KUKA"))
    assert conventions.alarm_style("KUKA") is None
    assert messages.post("estop", "E-stop pressed", "error").text == "E-stop pressed"
    fanuc = MessageList(style=conventions.alarm_style("FANUC"))
    assert fanuc.post("limit", "Software limit switch J5 -").text == \
        "MOTN-017 Limit error (G:1^A:5^): Software limit switch J5 -"
    assert fanuc.post("bco", "BCO reached").text == "BCO reached"  # no FANUC alarm for it
    # a refusal that repeats a blocking alarm's words keeps the alarm on top
    blocking = fanuc.post("estop", "E-stop pressed", "error", blocking=True)
    fanuc.post("bco", "x")
    assert fanuc.post("refused", "E-stop pressed", "warning") is blocking


# -- the R-30iB's keys: COORD, SHIFT + jog key, +% / -%, T1 / T2 / AUTO ------------------------


def test_the_coord_key_cycles_through_fanucs_coordinate_systems(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    labels = dict(ctl.coordinate_systems())
    seen = [labels[ctl.coordinates]]
    for _ in range(5):
        seen.append(labels[ctl.coord_key()])
    assert seen == ["JOINT", "JGFRM", "WORLD", "TOOL", "USER", "JOINT"]


def test_no_motion_without_shift_and_the_deadman(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ctl.set_enabling("middle")
    assert not hold(ctl, 0, +1, 0.1)  # deadman held, SHIFT not
    assert ctl.messages.texts[0] == "Hold SHIFT with the jog key"
    assert ctl.axes_deg == pytest.approx(np.array(READY) - [0, 0, READY[1], 0, 0, 0])
    ctl.set_enabling("released")
    ctl.set_shift(True)
    assert not hold(ctl, 0, +1, 0.1)  # SHIFT held, deadman not
    assert ctl.messages.texts[0] == "SRVO-003 Deadman switch released: Enabling switch not pressed"
    ctl.set_enabling("middle")
    start = ctl.joints
    assert hold(ctl, 0, +1, 0.1)
    assert ctl.joints[0] > start[0]


def test_letting_go_of_shift_stops_the_jog_like_the_jog_key(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ready(ctl)
    assert ctl.jog_press(0, +1)
    cycles(ctl, 0.4)
    assert ctl.moving
    ctl.set_shift(False)  # the jog key still held
    ctl.run_until_idle()
    assert not ctl.moving and ctl.last_stop.text == "SHIFT released"
    q = ctl.joints
    cycles(ctl, 0.2)
    assert np.array_equal(ctl.joints, q)  # the held jog key alone does not move it again
    ctl.jog_release(0)


def test_override_keys_step_down_to_fine_and_vfine_and_back(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ready(ctl, override=1.0)
    assert ctl.override_label == "100%"
    labels = [ctl.override_key(up=False) for _ in range(len(conventions.override_steps("FANUC")))]
    assert labels[:3] == ["95%", "90%", "85%"]
    assert labels[-9:] == ["10%", "5%", "4%", "3%", "2%", "1%", "FINE", "VFINE", "VFINE"]
    assert ctl.override_label == "VFINE" and ctl.override_key(up=False) == "VFINE"  # the bottom
    for label, step_deg in (("VFINE", 0.001), ("FINE", 0.01)):
        if ctl.override_label != label:
            assert ctl.override_key(up=True) == label
        before = ctl.axes_deg[0]
        hold(ctl, 0, +1, 0.5)  # held: still one step per press
        assert ctl.axes_deg[0] - before == pytest.approx(step_deg, abs=1e-9)
    assert ctl.override_key(up=True) == "1%"
    assert ctl.increment is None and ctl.safety.jog_override == pytest.approx(0.01)
    before = ctl.axes_deg[0]
    hold(ctl, 0, +1, 0.5)
    assert ctl.axes_deg[0] - before > 0.01  # continuous again, at 1 %
    assert [ctl.override_key(up=True) for _ in range(6)] == ["2%", "3%", "4%", "5%", "10%", "15%"]
    assert ctl.safety.jog_override == pytest.approx(0.15)


def test_override_keys_do_nothing_on_a_kuka(weld_cell, make):
    ctl = make(weld_cell)
    ctl.set_jog_override(0.3)
    assert ctl.override_key(up=True) is None and ctl.override_label == "30 %"


def test_modes_are_named_t1_t2_auto_and_auto_refuses_jogging(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ready(ctl)
    ctl.set_mode(Mode.AUT)
    assert ctl.messages.texts[0] == "Operating mode AUTO"
    assert conventions.mode_name("FANUC", Mode.AUT) == "AUTO" and conventions.mode_name("KUKA", Mode.AUT) == "AUT"
    assert not ctl.jog_press(0, +1)
    assert ctl.messages.texts[0] == "TPIF-104 Teach Pendant is disabled: Jogging not possible in AUTO"
    ctl.set_mode(Mode.T2)
    ctl.set_enabling("released")
    ctl.set_enabling("middle")
    assert hold(ctl, 0, +1, 0.1)  # FANUC jogs in T2 as well


# -- the J2/J3 coupling: a J2 jog keeps the controller's J3 ------------------------------------


def test_a_j2_jog_keeps_the_controllers_j3_and_moves_urdf_j3(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    rec = ready(ctl)
    before_axes, before_q = ctl.axes_deg, ctl.joints
    hold(ctl, 1, +1, 0.6)
    moved = ctl.axes_deg - before_axes
    assert moved[1] > 2.0
    assert moved[[0, 2, 3, 4, 5]] == pytest.approx(np.zeros(5), abs=1e-9)  # controller J3 kept
    urdf = np.degrees(ctl.joints - before_q)
    assert urdf[2] == pytest.approx(urdf[1], abs=1e-9)  # URDF J3 follows J2
    speeds = rec.speeds()
    assert speeds.max() <= T1_SPEED_LIMIT * 1.0001  # both joints moving: still under the T1 cap
    ctl.set_increment(Increment.mm_deg(1))
    j2 = ctl.axes_deg[1]
    hold(ctl, 1, -1, 0.05)
    assert ctl.axes_deg[1] - j2 == pytest.approx(-1.0, abs=1e-9)
    before = ctl.axes_deg[2]
    hold(ctl, 2, +1, 0.05)  # J3 alone: URDF J2 stays
    assert ctl.axes_deg[2] - before == pytest.approx(1.0, abs=1e-9) and ctl.axes_deg[1] == pytest.approx(j2 - 1)


def test_axis_ranges_in_controller_degrees_move_with_j2(conveyor, make):
    ctl = make(conveyor, joints_deg=(0, 0, -60, 0, -60, 0))  # URDF; controller J3 = -60
    lower, upper = ctl.axis_ranges_deg()
    urdf_lower, urdf_upper = np.degrees(ctl.robot.lower), np.degrees(ctl.robot.upper)
    assert lower[2] == pytest.approx(urdf_lower[2]) and upper[2] == pytest.approx(urdf_upper[2])  # J2 at 0
    # J2 takes URDF J3 along: it can go down only until URDF J3 meets its lower limit
    assert lower[1] == pytest.approx(max(urdf_lower[1], urdf_lower[2] + 60))
    ready(ctl)
    ctl.set_increment(Increment.mm_deg(10))
    hold(ctl, 1, +1, 0.05)  # J2 + 10
    lower, upper = ctl.axis_ranges_deg()
    assert lower[2] == pytest.approx(urdf_lower[2] - 10) and upper[2] == pytest.approx(urdf_upper[2] - 10)


def test_a_j2_jog_stops_before_urdf_j3s_limit(conveyor, make):
    ctl = make(conveyor, joints_deg=(0, 0, -50, 0, -60, 0))  # URDF J3 20 deg above its lower limit
    ready(ctl)
    hold(ctl, 1, -1, 3.0)
    assert ctl.messages.texts[0] == "MOTN-017 Limit error (G:1^A:3^): Software limit switch J3 -"
    slack = math.degrees(ctl.joints[2] - ctl.robot.lower[2])
    assert 0.0 < slack < 1.0 and ctl.axes_deg[2] == pytest.approx(-50.0)


# -- teaching, running and stopping on the LR Mate, as on the KUKA and the ABB ------------------


def test_a_program_taught_with_shift_and_jog_keys_runs_through_its_points(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ready(ctl, "world")
    ctl.set_increment(Increment.mm_deg(10))
    poses = []
    for kind, (row, direction) in (("PTP", (2, -1)), ("LIN", (0, +1))):
        hold(ctl, row, direction, 0.05)
        ctl.record(kind)
        poses.append(ctl.tcp_world)
    ctl.set_pointer(0)
    ctl.set_enabling("released")
    ctl.set_enabling("middle")
    ctl.set_shift(False)
    assert not ctl.start()  # in T1 and T2 a program runs with SHIFT + FWD
    assert ctl.messages.texts[0] == "Hold SHIFT with the start key (SHIFT + FWD)"
    ctl.set_shift(True)
    run_through(ctl, poses[1:])


def test_letting_go_of_the_deadman_ramps_the_jog_down_with_srvo_003(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ready(ctl)
    ctl.jog_press(0, +1)
    cycles(ctl, 0.4)
    ctl.set_enabling("released")
    ctl.run_until_idle()
    assert not ctl.moving and not ctl.drives_on
    assert ctl.messages.find("enabling").text == "SRVO-003 Deadman switch released: Enabling switch released"
    assert ctl.last_stop.reason == "enabling"


def test_letting_go_of_shift_stops_a_program_in_t1(conveyor, make):
    ctl = make(conveyor, joints_deg=READY)
    ready(ctl, "world")
    ctl.set_increment(Increment.mm_deg(10))
    ctl.record("PTP")
    hold(ctl, 0, +1, 0.05)
    hold(ctl, 0, +1, 0.05)
    ctl.record("LIN")
    ctl.set_pointer(0)
    ctl.start()
    ctl.run_until_idle()  # BCO
    assert ctl.start()
    cycles(ctl, 0.05)
    assert ctl.moving
    ctl.set_shift(False)
    ctl.run_until_idle()
    assert not ctl.moving and ctl.last_stop.text == "SHIFT released" and ctl.program_state == "stopped"


@pytest.mark.parametrize("d", [0.01, -0.3, 0.7])
def test_a_coupled_j2_jogs_flange_without_fk_is_the_fk(d):
    """Speed monitoring takes a J2 jog's flange from the turns of J2 and J3 (no FK per cycle)."""
    from olp.controller.jog_maps import AxisTurn
    from olp.robot.library import load_robot

    robot = load_robot("fanuc_lrmate200id")
    q0 = np.radians([10, 20, -30, 40, -50, 60])
    q = q0 + np.array([0, d, d, 0, 0, 0])
    assert AxisTurn(robot, q0, 1, [1, 2]).flange(q) == pytest.approx(robot.fk_matrix(q), abs=1e-12)
