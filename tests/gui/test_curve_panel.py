"""Curve teaching in the real main window: hover and pick the weldment's seams in the 3D view,
extend a picked edge round the pipe with Shift+click, set the torch angles, create the
statements (one undo step). Screenshots: tests/_artifacts/gui/curves_*.png."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6 import QtCore, QtGui
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from tests.gui.conftest import settle

pytestmark = pytest.mark.gui


def world(doc, frame: str, point) -> np.ndarray:
    return doc.cell.frame_pose(frame).transform_point(point)


def pixel(view, point) -> QtCore.QPoint:
    px, front = view.project(np.asarray(point)[None])
    assert front[0]
    return QtCore.QPoint(int(round(px[0, 0])), int(round(px[0, 1])))


def hover(qtbot, view, point) -> None:
    QTest.mouseMove(view, pixel(view, point))
    settle(qtbot, 50)


def click(qtbot, view, point, shift: bool = False) -> None:
    modifier = Qt.KeyboardModifier.ShiftModifier if shift else Qt.KeyboardModifier.NoModifier
    QTest.mouseClick(view, Qt.MouseButton.LeftButton, modifier, pixel(view, point))
    settle(qtbot, 50)


def open_panel(make_window, cell_copy, qtbot):
    from olp.gui.curve_panel import CurvePanel

    window = make_window(cell_copy("kuka_arc_welding"), "weld_seams")
    panel = CurvePanel(window.holder, window.view, simulation=window.simulation)
    dock = window.add_dock("curves", "Curve Teaching", panel)
    dock.show()
    dock.raise_()
    centre = world(window.doc, "workpiece", [0.0, 0.0, 0.03])
    window.view.setCameraPosition(pos=QtGui.QVector3D(*centre), distance=0.55, elevation=38, azimuth=-125)
    settle(qtbot, 300)
    return window, panel


def test_pick_a_seam_extend_it_and_create_statements(make_window, cell_copy, shot, qtbot):
    window, panel = open_panel(make_window, cell_copy, qtbot)
    doc, view = window.doc, window.view
    panel.pick_button.setChecked(True)
    panel.pick_on("weldment")  # the weld beads (body "seams") cover the seams' root lines

    # hover an edge of the pipe seam, then click it: one edge; Shift+click: the whole loop
    angle = np.radians(-100.0)
    on_pipe = world(doc, "workpiece", [-0.06 + 0.035 * np.cos(angle), -0.06 + 0.035 * np.sin(angle), 0.010])
    hover(qtbot, view, on_pipe)
    assert panel.hovered is not None and panel.hovered[0] == "weldment"
    assert panel.hover_item.visible() and panel.extend_item.visible()  # and what Shift+click would add
    shot(window, "curves_01_hover_pipe_seam")
    click(qtbot, view, on_pipe)
    assert panel.curve is not None and len(panel.curve.points) == 2
    click(qtbot, view, on_pipe, shift=True)
    assert panel.curve.closed and len(panel.curve.points) == 33
    assert abs(panel.curve.length - 2 * np.pi * 0.035) < 0.002
    assert "CIRC" in panel.plan.counts()  # the loop is previewed as arcs
    assert panel.preview_item.visible() and panel.triads_item.visible()
    settle(qtbot, 100)
    shot(window, "curves_02_pipe_loop_preview")

    # the left fillet of the T-joint, torch pushing at 10 deg, 10 mm short of both plate ends
    on_fillet = world(doc, "workpiece", [0.05, 0.065, 0.010])
    click(qtbot, view, on_fillet)
    assert panel.body == "weldment" and abs(panel.curve.length - 0.3) < 1e-9
    panel.lead.setValue(10.0)
    panel.trim_start.setValue(10.0)
    panel.trim_end.setValue(10.0)
    panel.speed.setValue(8.0)
    qtbot.waitUntil(lambda: panel.plan is not None and abs(panel.plan.curve.length - 0.28) < 1e-9, timeout=3000)
    window.holder.select(3)  # after the first PTP home
    lines = len(doc.program.instructions)
    panel.create_button.click()
    qtbot.waitUntil(lambda: not panel.busy, timeout=20000)
    assert "Inserted at line 5" in panel.summary.text(), panel.summary.text()
    assert "from the planned joints of line 4" in panel.summary.text()  # the window's plan, not solved again
    inserted = doc.program.instructions[4:4 + 5]
    assert [type(i).__name__ for i in inserted] == ["Comment", "Ptp", "Lin", "Lin", "Lin"]
    assert len(doc.program.instructions) == lines + 5
    assert window.holder.selected == 4
    assert doc.undo_text.startswith("Curve teach")
    window.simulation.wait_for_plan()  # re-planned with the new lines
    QTest.mouseMove(view, QtCore.QPoint(20, 20))  # away from the seam: no hover highlight on it
    settle(qtbot, 300)
    assert not panel.hover_item.visible()
    shot(window, "curves_03_statements_created")
    window.actions["undo"].trigger()
    assert len(doc.program.instructions) == lines


def test_unreachable_curves_are_listed_not_inserted(make_window, cell_copy, shot, qtbot):
    window, panel = open_panel(make_window, cell_copy, qtbot)
    doc = window.doc
    body = panel.body_edges("welding_table")
    k, _ = body.edges.nearest_edge([0.4, 0.6, -0.43])  # a leg at the table's far corner
    panel.set_path("welding_table", body.edges.extend(k))
    lines = len(doc.program.instructions)
    panel.create_button.click()
    qtbot.waitUntil(lambda: not panel.busy, timeout=20000)
    assert len(doc.program.instructions) == lines
    assert panel.issues.isVisible() and panel.issues.count() > 0
    assert panel.insert_anyway.isVisible()
    window.view.standard_view("iso")
    settle(qtbot, 200)
    shot(window, "curves_04_unreachable")


def test_picking_and_teaching_on_the_turned_positioner(make_window, cell_copy, shot, qtbot):
    """The pipe on cells/positioner_welding's positioner, played to the end of a small program
    (E1 90 deg: tilted horizontal): its rim is picked where the view shows it, and the taught
    tool frames are drawn on it there (taught where the program has the axes after line 3)."""
    from olp.gui.curve_panel import CurvePanel
    from tests.session.external_programs import TURN_PIPE

    folder = cell_copy("positioner_welding")
    (folder / "programs" / "turn_pipe.xml").write_text(TURN_PIPE)
    window = make_window(folder, "turn_pipe")
    view, playback = window.view, window.simulation.playback
    panel = CurvePanel(window.holder, window.view, simulation=window.simulation)
    dock = window.add_dock("curves", "Curve Teaching", panel)
    dock.show()
    dock.raise_()
    playback.seek(playback.timeline.end)
    settle(qtbot, 100)
    shown = view.frame_positions()["pipe"]
    assert abs(shown[2, 2]) < 1e-6  # the pipe's axis horizontal
    on_rim = (shown @ [0.1, 0.0, 0.2, 1.0])[:3]  # a point of its upper rim, in world as shown
    outside = shown[:3, 0] + shown[:3, 2]  # from beyond the rim, along the pipe's axis and out from it
    outside /= np.linalg.norm(outside)
    view.setCameraPosition(pos=QtGui.QVector3D(*on_rim), distance=0.9, elevation=float(np.degrees(np.arcsin(outside[2]))),
                           azimuth=float(np.degrees(np.arctan2(outside[1], outside[0]))))
    settle(qtbot, 200)
    panel.pick_button.setChecked(True)
    panel.pick_on("pipe_body")
    click(qtbot, view, on_rim)
    assert panel.body == "pipe_body" and panel.curve is not None
    assert np.allclose(panel.body_edges("pipe_body").to_world, shown)
    assert np.allclose(panel.curve.points[:, 2], 0.2, atol=1e-6)  # the rim, in the pipe's frame
    window.holder.select(2)  # after the PTP to 'turned'
    panel.create_button.click()
    qtbot.waitUntil(lambda: not panel.busy, timeout=20000)
    assert "Inserted at line 4" in panel.summary.text(), panel.summary.text()
    assert "from the planned joints of line 3" in panel.summary.text()
    triads = panel.triads_item.pos.reshape(-1, 2, 3)[:, 0]  # the tool frames' origins, in world
    taught = [p for name, p in window.doc.program.points.items() if name.startswith("S1_")]
    assert len(taught) >= 3 and all(p.frame == "pipe" for p in taught)
    for point in taught:  # each drawn where the view has the pipe
        assert np.min(np.linalg.norm(triads - (shown @ point.pose.matrix)[:3, 3], axis=1)) < 1e-5
    shot(window, "curves_05_turned_positioner")
