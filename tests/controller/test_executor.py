"""Program execution: T1 speed on every sample, programmed speed in T2 / AUT, BCO, step forward and
backward (retracing the path), hold-to-run, stop and resume."""

from __future__ import annotations

import numpy as np
import pytest

from olp.controller import T1_SPEED_LIMIT, Mode
from olp.motion import plan
from olp.program import SetOutput
from tests.controller.conftest import READY, Recorder, cycles, fast_program, hold


def enabled(ctl, mode=Mode.T1, run_mode="go"):
    ctl.set_mode(mode)
    if mode is Mode.AUT:
        ctl.switch_drives_on()
    else:
        ctl.set_enabling("released")
        ctl.set_enabling("middle")
    ctl.set_run_mode(run_mode)


def run(ctl) -> float:
    """Press start (and keep holding it) until the robot stands; returns the time it took."""
    assert ctl.start(), ctl.messages.texts[:1]
    return ctl.run_until_idle()


def distance_to_polyline(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    a, b = line[:-1], line[1:]
    ab = b - a
    length = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18)
    out = []
    for p in points:
        u = np.clip(np.einsum("ij,ij->i", p - a, ab) / length, 0.0, 1.0)
        out.append(np.min(np.linalg.norm(a + u[:, None] * ab - p, axis=1)))
    return np.array(out)


@pytest.mark.parametrize("run_mode", ["go", "step"])
def test_t1_speed_cap_holds_on_every_sample_of_a_program_run(weld_cell, make, run_mode):
    ctl = make(weld_cell, joints_deg=(20, -80, 95, 0, 35, 0))
    fast_program(ctl)  # LINs at 2 m/s and PTPs at 100 %
    enabled(ctl, Mode.T1, run_mode)
    rec = Recorder(ctl)
    run(ctl)
    assert ctl.messages.texts[0] == "BCO reached" and ctl.pointer == 0
    for _ in range(4 if run_mode == "step" else 1):
        run(ctl)
    assert ctl.pointer == len(ctl.program.instructions) - 1
    assert ctl.messages.texts[0] == "Program end reached"
    speeds = rec.speeds()
    assert speeds.max() <= T1_SPEED_LIMIT * 1.0001, f"{speeds.max() * 1000:.1f} mm/s"
    assert speeds.max() > 0.9 * T1_SPEED_LIMIT
    assert ctl.messages.find("speed") is None


def test_t2_and_aut_run_at_programmed_speed_times_override(weld_cell, make):
    ctl = make(weld_cell)
    prog = fast_program(ctl)
    programmed = plan(prog, weld_cell, start=np.radians(READY)).duration
    enabled(ctl, Mode.T2)
    run(ctl)  # BCO (already there)
    rec = Recorder(ctl)
    t2 = run(ctl)
    assert rec.speeds().max() > 1.5  # the 2 m/s LINs, far above T1
    assert t2 == pytest.approx(programmed, rel=0.03, abs=0.05)
    enabled(ctl, Mode.AUT)
    ctl.set_pointer(0)
    run(ctl)  # BCO
    full = run(ctl)
    ctl.set_program_override(0.5)
    ctl.set_pointer(0)
    run(ctl)
    half = run(ctl)
    assert full == pytest.approx(programmed, rel=0.03, abs=0.05)
    assert half == pytest.approx(2 * full, rel=0.03)


def test_backward_stepping_retraces_the_path(weld_cell, make):
    ctl = make(weld_cell)
    fast_program(ctl)
    enabled(ctl, Mode.T1, "step")
    run(ctl)  # BCO at line 1 (home)
    forward = Recorder(ctl)
    for _ in range(3):  # LIN A, LIN B, LIN C
        run(ctl)
    assert ctl.pointer == 3
    at_line = {}
    backward = Recorder(ctl)
    for expected in (2, 1, 0):
        assert ctl.start(backward=True), ctl.messages.texts[:1]
        ctl.run_until_idle()
        assert ctl.pointer == expected
        at_line[expected] = ctl.joints
    ahead = forward.tcp()
    back = backward.tcp()
    assert len(back) > 50
    assert distance_to_polyline(back, ahead).max() < 2e-4  # on the forward path, within 0.2 mm
    assert np.allclose(at_line[0], np.radians(READY), atol=1e-6)  # back at home
    assert np.allclose(np.array(forward.q)[0], at_line[0], atol=1e-6)
    assert not ctl.start(backward=True)  # the BCO run before is not retraced
    assert ctl.messages.texts[0].startswith("Backward motion not possible")


def test_bco_after_moving_the_pointer_then_the_next_line(weld_cell, make):
    ctl = make(weld_cell)
    fast_program(ctl)
    enabled(ctl, Mode.T2, "step")
    ctl.set_pointer(3)  # LIN C
    rec = Recorder(ctl)
    run(ctl)
    assert ctl.messages.texts[0] == "BCO reached" and ctl.pointer == 3
    assert rec.speeds().max() <= T1_SPEED_LIMIT * 1.0001  # BCO at reduced speed, even in T2
    target = ctl.program.points["C"].pose
    assert ctl.tcp_world.isclose(target, tol_pos=1e-6, tol_ang=1e-5)
    run(ctl)
    assert ctl.pointer == 4 and np.allclose(ctl.joints, np.radians(READY), atol=1e-6)


def test_releasing_start_in_t1_stops_on_the_path_and_start_resumes(weld_cell, make):
    ctl = make(weld_cell)
    fast_program(ctl)
    enabled(ctl, Mode.T1, "go")
    run(ctl)
    rec = Recorder(ctl)
    ctl.start()
    cycles(ctl, 1.0)
    ctl.release_start()
    ramp = Recorder(ctl)
    ctl.run_until_idle()
    slowing = ramp.speeds()
    assert 3 < len(slowing) < 60 and slowing[-1] < slowing[0]  # a ramp, not a jolt
    assert ctl.pointer is not None and ctl.executor.plan.tau < ctl.executor.plan.end
    run(ctl)  # resumes where it stopped: no BCO
    assert ctl.messages.texts[0] == "Program end reached"
    assert "BCO reached" not in ctl.messages.texts[:1]
    assert rec.speeds().max() <= T1_SPEED_LIMIT * 1.0001


def test_stop_key_ramps_down_and_override_changes_are_smooth(weld_cell, make):
    ctl = make(weld_cell)
    fast_program(ctl)
    enabled(ctl, Mode.AUT)
    run(ctl)
    ctl.start()
    cycles(ctl, 0.6)
    rec = Recorder(ctl)
    ctl.set_program_override(0.2)
    cycles(ctl, 0.5)
    speeds = rec.speeds()
    assert np.abs(np.diff(speeds)).max() / 0.012 < 40.0  # m/s^2: no jump in speed
    ctl.stop()
    ctl.run_until_idle()
    assert not ctl.moving and ctl.executor.plan.tau < ctl.executor.plan.end
    run(ctl)
    assert ctl.messages.texts[0] == "Program end reached"


def test_jogging_off_the_path_needs_a_bco_again(weld_cell, make):
    ctl = make(weld_cell)
    fast_program(ctl)
    enabled(ctl, Mode.T1, "step")
    run(ctl)
    run(ctl)  # LIN A
    hold(ctl, 2, -1, 0.3)  # jog A3 away
    assert ctl.pointer == 1
    run(ctl)
    assert ctl.messages.texts[0] == "BCO reached" and ctl.pointer == 1
    assert ctl.tcp_world.isclose(ctl.program.points["A"].pose, tol_pos=1e-6, tol_ang=1e-5)


def test_outputs_are_set_as_the_program_passes_them(weld_cell, make):
    ctl = make(weld_cell)
    prog = fast_program(ctl)
    prog.instructions.insert(2, SetOutput("torch_on", True))
    ctl.document.replace_program(prog, "with output")
    enabled(ctl, Mode.AUT)
    run(ctl)
    run(ctl)
    assert ctl.executor.outputs == {"torch_on": True}


def test_backward_through_a_blend_stops_on_the_path(weld_cell, make):
    ctl = make(weld_cell)
    fast_program(ctl)  # LIN B blends into LIN C
    enabled(ctl, Mode.T2, "go")
    run(ctl)
    forward = Recorder(ctl)
    run(ctl)  # GO, start held: windows [LIN A], [LIN B ~ LIN C], [PTP home] one after the other
    assert ctl.messages.texts[0] == "Program end reached"
    backward = Recorder(ctl)
    for expected in (3, 2, 1, 0):
        assert ctl.start(backward=True), ctl.messages.texts[:1]
        assert ctl.run_until_idle(timeout=20.0) < 20.0
        assert ctl.pointer == expected
    speeds = backward.speeds()
    assert distance_to_polyline(backward.tcp(), forward.tcp()).max() < 2e-4
    assert speeds.max() > 0.5  # T2: backward at programmed speed ...
    assert np.allclose(ctl.joints, np.radians(READY), atol=1e-6)  # ... all the way back home
