"""Lead-through in the main window: in T1 with the enabling switch held, drag the TCP with the mouse
in the 3D view (the camera stays), record a rough square in the plane mode, make a program of it
and undo that in one step; keys push too, and without the enabling switch nothing moves.
Screenshots: tests/_artifacts/gui/leadthrough_*.png."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6 import QtCore, QtGui
from PySide6.QtCore import QPointF, Qt

from olp.controller import Mode
from olp.program.instructions import MOVES, Ptp
from tests.controller.conftest import READY
from tests.gui.conftest import WINDOW_SIZE, settle

pytestmark = pytest.mark.gui
LEFT = Qt.MouseButton.LeftButton
SIDE = 0.09  # m: half the square's side


@pytest.fixture
def guide_window(qapp, qtbot, config_dir, cell_copy, monkeypatch):
    from olp.cell.io import cell_file, load_cell
    from olp.gui import style
    from olp.gui.app import main_window
    from olp.gui.main_window import MainWindow
    from olp.gui.pendant import attach_pendant, leadthrough_dock
    from olp.session import Document

    style.apply(qapp)
    monkeypatch.setattr(MainWindow, "ask_unsaved", lambda self: "discard")
    path = cell_file(cell_copy("kuka_arc_welding"))
    doc = Document.new(load_cell(path), path, "guided")
    doc.save(path.parent / "programs" / "guided.xml")  # a saved, clean document: edits make it dirty
    window = main_window(doc, size=WINDOW_SIZE)
    qtbot.addWidget(window)
    qtbot.waitExposed(window)
    pendant = attach_pendant(window, joints=np.radians(READY)).widget()  # the wrist bent: no singularity
    guide = leadthrough_dock(window).widget()
    settle(qtbot, 300)
    yield window, pendant, guide
    guide.shutdown()
    pendant.shutdown()
    pendant.controller.close()
    window.simulation.playback.pause()


def mouse(view, kind, pixel, buttons=LEFT, button=Qt.MouseButton.NoButton, shift=True) -> None:
    """A mouse event on the 3D view's window, Shift held (the enabling switch on the keyboard)."""
    local = QPointF(float(pixel[0]), float(pixel[1]))
    modifiers = Qt.KeyboardModifier.ShiftModifier if shift else Qt.KeyboardModifier.NoModifier
    event = QtGui.QMouseEvent(kind, local, view.mapToGlobal(local), button, buttons, modifiers)
    QtCore.QCoreApplication.sendEvent(view, event)


def tcp(ctl) -> np.ndarray:
    return np.asarray(ctl.tcp_world.position, dtype=float)


def pixel_of(view, point) -> np.ndarray:
    pixels, front = view.project(np.asarray(point, dtype=float)[None])
    assert front[0]
    return pixels[0]


def camera(view) -> tuple:
    o = view.opts
    c = o["center"]
    return o["distance"], o["elevation"], o["azimuth"], (c.x(), c.y(), c.z())


def drag_along(qtbot, view, ctl, corners, steps=8, dwell_ms=450, at_corner=None) -> list[np.ndarray]:
    """Press on the TCP, pull the mouse through the world points `corners` (where they appear on
    the screen now), let go. Returns the TCP after each corner; `at_corner(k)` runs at each."""
    start = pixel_of(view, tcp(ctl))
    mouse(view, QtCore.QEvent.Type.MouseButtonPress, start, button=LEFT)
    settle(qtbot, 30)
    reached, at = [], start
    for corner in corners:
        goal = pixel_of(view, corner)
        for k in range(1, steps + 1):
            mouse(view, QtCore.QEvent.Type.MouseMove, at + (goal - at) * k / steps)
            qtbot.wait(25)
        at = goal
        qtbot.wait(dwell_ms)
        reached.append(tcp(ctl))
        if at_corner is not None:
            at_corner(len(reached))
    mouse(view, QtCore.QEvent.Type.MouseButtonRelease, at, buttons=Qt.MouseButton.NoButton, button=LEFT)
    settle(qtbot, 50)
    return reached


def test_drag_the_tcp_record_a_square_and_make_a_program(guide_window, qtbot, shot):
    window, pendant, guide = guide_window
    ctl, view, doc = pendant.controller, window.view, window.doc
    qtbot.mouseClick(pendant.modes.buttons[Mode.T1], LEFT)
    guide.set_mode("plane", "Z", "world")
    assert guide.lt.mode == "plane" and np.allclose(guide.lt.normal, (0, 0, 1))
    assert guide.axis.isEnabled() and not guide.stiffness[0].isEnabled()

    # close in on the TCP, as one would to guide it
    start = tcp(ctl)
    view.setCameraPosition(pos=QtGui.QVector3D(*(start + (0.05, 0.05, -0.1))), distance=1.3)
    view.camera_touched = True  # as if the user had zoomed in: planning must not fit the view again
    settle(qtbot, 100)

    # without the enabling switch the TCP does not follow, and the panel says why
    before = camera(view)
    drag_along(qtbot, view, ctl, [start + (0.06, 0.0, 0.0)], dwell_ms=250)
    assert np.allclose(tcp(ctl), start)
    assert "Enabling switch not pressed" in guide.state.text()
    assert "Enabling switch not pressed" in guide.stop_reason.text()
    assert camera(view) == before  # the press on the TCP never turned the camera
    ctl.acknowledge_all()

    # hold the enabling switch (Shift with the panel focused) and record a rough square
    guide.setFocus()
    qtbot.keyPress(guide, Qt.Key.Key_Shift)
    settle(qtbot, 60)
    assert ctl.safety.enabled and "Guiding possible" in guide.state.text()
    qtbot.mouseClick(guide.record, LEFT)
    assert guide.recorder.recording
    corners = [start + (SIDE, 0, 0), start + (SIDE, SIDE, 0), start + (0, SIDE, 0), start]
    def halfway(k):
        if k == 2:
            mouse(view, QtCore.QEvent.Type.MouseMove, pixel_of(view, corners[2]) + (-25, 20))  # pull ahead
            qtbot.wait(60)
            assert guide.drag.spring_item.visible() and "holding the TCP" in guide.state.text()
            shot(window, "leadthrough_01_dragging")

    reached = drag_along(qtbot, view, ctl, corners, at_corner=halfway)
    assert camera(view) == before
    furthest = max(np.linalg.norm(p - start) for p in reached)
    assert furthest > 0.06, reached  # the TCP followed the mouse round the square
    assert np.abs(np.array(reached)[:, 2] - start[2]).max() < 1e-4  # and stayed in the plane
    qtbot.waitUntil(lambda: guide.lt.at_rest, timeout=5000)  # let go: it coasts out through the damping
    q = ctl.joints
    settle(qtbot, 500)
    assert np.array_equal(ctl.joints, q)  # and then stays where it is
    settle(qtbot, 120)
    shot(window, "leadthrough_02_recording_square")
    assert guide.drag.recorded_item.visible()

    # keys push while the panel has the focus (here +X with the right arrow)
    here = tcp(ctl)
    qtbot.keyPress(guide, Qt.Key.Key_Right)
    qtbot.wait(300)
    qtbot.keyRelease(guide, Qt.Key.Key_Right)
    qtbot.waitUntil(lambda: guide.lt.at_rest, timeout=5000)
    moved = tcp(ctl) - here
    assert moved[0] > 0.01 and abs(moved[2]) < 1e-4
    assert window.simulation.playback.time == 0.0  # the window's arrow shortcut (step) did not fire

    qtbot.mouseClick(guide.record, LEFT)  # stop: the recording is simplified within the tolerance
    assert not guide.recorder.recording and guide.path is not None
    samples = len(guide.recorder.samples)
    assert samples > 50
    kinds = guide.path.kinds()
    assert len(kinds) >= 3, kinds
    # every recorded sample within the tolerances of its move, however the drag went
    assert guide.path.deviation <= guide.tolerance.value() / 1000.0
    assert guide.path.angular_deviation <= math.radians(guide.angular.value())
    assert "max deviation" in guide.summary.text() and guide.readout.count() == len(kinds) + 1
    settle(qtbot, 150)
    assert guide.drag.fitted_item.visible()
    shot(guide, "leadthrough_03_panel_simplified")
    shot(view, "leadthrough_04_recorded_and_fitted_3d")

    # make a program: one undo step, the document dirty
    assert doc.program.instructions == [] and not doc.dirty
    qtbot.mouseClick(guide.make, LEFT)
    settle(qtbot, 200)
    lines = doc.program.instructions
    assert len(lines) == len(kinds) + 1 and isinstance(lines[0], Ptp)
    assert [type(m).__name__.upper() for m in lines[1:]] == kinds
    assert all(isinstance(m, MOVES) for m in lines) and doc.dirty
    assert window.actions["undo"].text().startswith("&Undo Lead-through")
    assert "Inserted as lines 1" in guide.summary.text()
    window.simulation.wait_for_plan()
    settle(qtbot, 300)
    assert camera(view)[0] == pytest.approx(1.3)  # the close-up the user chose is kept
    shot(window, "leadthrough_05_program_made")
    window.actions["undo"].trigger()
    settle(qtbot, 200)
    assert doc.program.instructions == [] and doc.program.points == {} and not doc.dirty
    assert "Inserted as" not in guide.summary.text()
    window.actions["redo"].trigger()
    assert len(doc.program.instructions) == len(kinds) + 1
    qtbot.keyRelease(guide, Qt.Key.Key_Shift)
    assert not ctl.safety.enabled
