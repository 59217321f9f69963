"""The main window's cell tree, reachability colours, right-click menus and live collision
highlighting (issue 19). Screenshots: tests/_artifacts/gui/g1_*.png."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt

from olp.gui.reach_colours import GRADE_RGBA
from olp.session.cell_tree import pose_of
from tests.gui.conftest import settle

pytestmark = pytest.mark.gui


def _graded(window, qtbot) -> dict:
    qtbot.waitUntil(lambda: not window.reach_colours.busy and bool(window.reach_colours.grades), timeout=30000)
    settle(qtbot)
    return window.reach_colours.grades


def _actions(menu) -> dict:
    return {a.text(): a for a in menu.actions() if not a.isSeparator()}


def test_tree_lists_the_cell_hides_and_renames(make_window, cell_copy, shot, qtbot):
    window = make_window(cell_copy("kuka_arc_welding"), "weld_seams")
    window.cell_dock.show()
    window.cell_dock.raise_()
    settle(qtbot)
    tree = window.cell_tree
    assert tree.item("robot", window.doc.placement.name) is not None
    assert tree.item("tool", "torch") is not None and tree.item("frame", "table") is not None
    part = window.doc.cell.parts[0].name
    # untick: hidden in 3D
    tree.set_visible("part", part, False)
    settle(qtbot)
    assert ("part", part) in window.view.hidden
    hidden_body = window.view.bodies.parts.get(part)
    if hidden_body is not None:
        assert not hidden_body.item.visible()
    else:  # an opaque fixture: left out of the fixtures' mesh
        assert part in window.view.bodies.fixtures._hidden
    tree.set_visible("part", part, True)
    tree.set_visible("frame", "table", False)
    settle(qtbot)
    assert "table" not in [label for _p, label, _c in window.view._frame_labels]
    # a point hidden: its markers go
    point = next(n for n in window.doc.program.points if window.doc.program.users_of(n))
    shown = len(window.view._markers)
    tree.set_visible("point", point, False)
    settle(qtbot)
    assert len(window.view._markers) < shown
    tree.set_visible("point", point, True)
    # rename in place: the lines follow, one undo step
    item = tree.item("point", point)
    item.setText(0, "seam_start")
    settle(qtbot)
    assert "seam_start" in window.doc.program.points and point not in window.doc.program.points
    assert tree.item("point", "seam_start") is not None
    assert window.doc.undo_text == f"Rename point {point} to seam_start"
    window.undo()
    settle(qtbot)
    assert point in window.doc.program.points
    # a refused rename says why and keeps the name
    other = next(n for n in window.doc.program.points if n != point)
    assert not window.rename_item("point", point, other)
    assert "already has" in window.statusBar().currentMessage()
    # selecting a tool highlights it
    tree.select("tool", "torch")
    settle(qtbot)
    assert window.view.bodies.is_highlighted("torch")
    # a contact refresh with no contact now (a plan sweep ending late, a seek) keeps the pick lit
    window._show_contacts(window.simulation.playback.time)
    assert window.view.bodies.is_highlighted("torch")
    shot(window, "g1_cell_tree")
    tree.select("frame", "table")  # a frame picked: the tool goes out
    settle(qtbot)
    assert not window.view.bodies.is_highlighted("torch")


def test_edit_pose_of_a_frame_moves_its_points(make_window, cell_copy, qtbot):
    window = make_window(cell_copy("kuka_arc_welding"), "weld_seams")
    doc = window.doc
    x, y, z, a, b, c = pose_of(doc, "frame", "workpiece")
    before = [m.position.copy() for m in window.view._markers]
    assert window.edit_pose("frame", "workpiece", (x + 40.0, y, z, a, b, c))
    settle(qtbot)
    assert pose_of(doc, "frame", "workpiece")[0] == pytest.approx(x + 40.0)
    after = [m.position for m in window.view._markers]
    moved = [np.linalg.norm(p - q) for p, q in zip(before, after)]
    assert max(moved) == pytest.approx(0.04, abs=1e-6)  # the points in the frame go with it
    window.undo()
    settle(qtbot)
    assert pose_of(doc, "frame", "workpiece")[0] == pytest.approx(x)
    # the dialog path: answered by the test
    window.ask_pose = lambda dialog: (dialog.boxes[2].setValue(dialog.boxes[2].value() + 5.0), True)[1]
    assert window.edit_pose("frame", "workpiece")
    assert pose_of(doc, "frame", "workpiece")[2] == pytest.approx(z + 5.0)


def test_target_markers_are_coloured_by_reachability(make_window, cell_copy, shot, qtbot):
    window = make_window(cell_copy("abb_pick_and_place"), "pick_and_place")
    grades = _graded(window, qtbot)
    kinds = {g.grade for g in grades.values()}
    assert "marginal" in kinds and "reachable" in kinds
    marginal = next(k for k, g in grades.items() if g.grade == "marginal")
    assert window.view.marker_colours[marginal] == GRADE_RGBA["marginal"]
    # a point moved out of reach turns red, in the tree too
    doc = window.doc
    name = next(n for n, t in doc.program.points.items() if hasattr(t, "pose") and doc.program.users_of(n))
    x, y, z, a, b, c = pose_of(doc, "point", name)
    assert window.edit_pose("point", name, (x + 3000.0, y, z, a, b, c))
    qtbot.waitUntil(lambda: not window.reach_colours.busy and any(
        g.point == name and g.grade == "unreachable" for g in window.reach_colours.grades.values()), timeout=30000)
    settle(qtbot)
    line = doc.program.users_of(name)[0]
    assert window.view.marker_colours[(line, 0)] == GRADE_RGBA["unreachable"]
    assert "unreachable" in window.cell_tree.item("point", name).toolTip(1)
    window.holder.select(None)
    window.view.fit_all()
    settle(qtbot)
    shot(window, "g1_reach_colours")


def test_context_menus_on_lines_targets_and_items(make_window, cell_copy, qtbot):
    window = make_window(cell_copy("kuka_arc_welding"), "weld_seams")
    doc = window.doc
    from olp.program.instructions import MOVES

    line = [i for i, ins in enumerate(doc.program.instructions) if isinstance(ins, MOVES)][3]
    menu = window.line_menu(line)
    assert {"Teach PTP Here (after this line)", "Move Here", "Touch Up", "Go to Line", "Edit…", "Delete"} <= set(
        _actions(menu))
    n = len(doc.program.instructions)
    _actions(menu)["Delete"].trigger()
    assert len(doc.program.instructions) == n - 1
    window.undo()
    # a target's menu: Move here animates there, then the robot stands at the point
    menu = window.target_menu(line)
    _actions(menu)["Move Here (PTP)"].trigger()
    qtbot.waitUntil(lambda: not window.previewing, timeout=20000)
    target = doc.program.resolve(doc.program.instructions[line].target)
    assert np.allclose(window.manual.q, target.joints_hint, atol=1e-3)
    menu = window.target_menu(line)
    _actions(menu)["Edit…"].trigger()
    assert window.holder.selected == line and not window.properties_dock.visibleRegion().isEmpty()
    # a part's menu hides it; a frame's menu offers Edit Pose and Rename
    part = doc.cell.parts[0].name
    menu = window.item_menu("part", part)
    actions = _actions(menu)
    assert "Edit Pose…" in actions
    actions["Hide"].trigger()
    assert ("part", part) in window.view.hidden
    menu = window.item_menu("frame", "table")
    assert {"Edit Pose…", "Rename…", "Hide"} <= set(_actions(menu))
    # a right click in 3D asks for the menu of what is under the mouse
    marker = window.view._markers[0]
    pixels, _front = window.view.project(marker.position[None])
    hit = window.view.pick_item(*pixels[0])
    assert hit == ("target", (marker.instruction, marker.slot))
    window._view_context(hit, window.mapToGlobal(window.rect().center()))
    assert window._menu.title() == f"Line {marker.instruction + 1}"
    window._menu.close()


def test_collisions_light_up_while_playing_and_an_issue_is_framed(make_window, cell_copy, shot, qtbot):
    window = make_window(cell_copy("collision_demo"), "deburr_naive")
    window.run_checks()
    qtbot.waitUntil(lambda: window.checks.outcome is not None and not window.checks.running, timeout=180000)
    collisions = [i for i in window.checks.outcome.issues if i.kind == "collision"]
    assert collisions and collisions[0].start is not None
    issue = collisions[0]
    playback = window.simulation.playback
    playback.seek((issue.start + issue.end) / 2)
    settle(qtbot)
    bodies = window.view.bodies
    lit = [b for b in issue.bodies if b != window.doc.placement.name]
    assert lit and all(bodies.is_highlighted(b) for b in lit), (issue.bodies, window._lit)
    shot(window, "g1_collision_live")
    playback.seek(max(0.0, issue.start - 0.5) if issue.start > 0.6 else issue.end + 0.5)
    settle(qtbot)
    assert not any(bodies.is_highlighted(b) for b in lit)
    # selecting the issue in Checks frames it in the camera
    distance = window.view.opts["distance"]
    row = window.checks.outcome.issues.index(issue)
    window.checks.select_issue(row)
    settle(qtbot)
    assert window.view.opts["distance"] < distance
    c = window.view.opts["center"]
    centre = np.array([c.x(), c.y(), c.z()])
    assert issue.point is None or np.linalg.norm(centre - np.array(issue.point)) < 0.6
    shot(window, "g1_collision_framed")
