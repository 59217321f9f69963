"""Document: open, undoable edits, the dirty flag, batches, merged typing, atomic save, revert."""

from __future__ import annotations

import pytest

from olp.errors import OlpError
from olp.program.instructions import Lin, Ptp, Wait
from olp.program.io import load_program
from olp.session import Document, edits


def test_open_by_name_and_default_program(cell_copy):
    folder = cell_copy("abb_pick_and_place")
    doc = Document.open(folder)
    assert doc.path.name == "pick_and_place.xml"
    assert Document.open(folder / "cell.xml", "pick_and_place").program == doc.program
    assert not doc.dirty and not doc.can_undo
    assert doc.robot.name == "abb_irb120"


def test_unknown_program_says_what_exists(cell_copy):
    with pytest.raises(OlpError) as err:
        Document.open(cell_copy("abb_pick_and_place"), "nope")
    assert "pick_and_place" in err.value.hint


def test_edit_undo_redo_and_dirty_follows_history(weld_doc):
    doc = weld_doc
    changes = []
    doc.changed.connect(changes.append)
    old = doc.program.instructions[6]
    edits.set_speed(doc, 6, 0.2)
    assert doc.program.instructions[6].speed == pytest.approx(0.2)
    assert doc.dirty and doc.undo_text == "Speed of line 7"
    doc.undo()
    assert doc.program.instructions[6] == old and not doc.dirty
    doc.redo()
    assert doc.program.instructions[6].speed == pytest.approx(0.2) and doc.dirty
    assert [c.rows for c in changes] == [(6,), (6,), (6,)]


def test_typing_merges_into_one_undo_step_until_end_merge(weld_doc):
    doc = weld_doc
    for speed in (0.1, 0.12, 0.125):
        edits.set_speed(doc, 6, speed)
    doc.end_merge()
    edits.set_speed(doc, 6, 0.3)
    doc.undo()
    assert doc.program.instructions[6].speed == pytest.approx(0.125)
    doc.undo()
    assert doc.program.instructions[6].speed == pytest.approx(0.15)
    assert not doc.can_undo


def test_batch_is_one_step_and_rolls_back_on_error(weld_doc):
    doc = weld_doc
    n = len(doc.program.instructions)
    with doc.batch("two waits"):
        edits.insert(doc, 0, Wait(1.0))
        edits.insert(doc, 0, Wait(2.0))
    assert len(doc.program.instructions) == n + 2 and doc.undo_text == "two waits"
    doc.undo()
    assert len(doc.program.instructions) == n
    version = doc.version
    with pytest.raises(ValueError):
        with doc.batch("fails"):
            edits.insert(doc, 0, Wait(1.0))
            edits.set_speed(doc, 0, 0.1)  # line 1 is now a WAIT: not a move
    assert len(doc.program.instructions) == n and not doc.can_undo and doc.version == version


def test_delete_move_insert_and_undo(weld_doc):
    doc = weld_doc
    before = list(doc.program.instructions)
    edits.delete(doc, [3, 5])
    assert len(doc.program.instructions) == len(before) - 2
    doc.undo()
    assert doc.program.instructions == before
    assert edits.move(doc, 3, -1) == 2
    assert doc.program.instructions[2] == before[3]
    doc.undo()
    assert doc.program.instructions == before


def test_save_is_atomic_and_reloads_equal(weld_doc, tmp_path):
    doc = weld_doc
    edits.set_speed(doc, 6, 0.2)
    saved = doc.save()
    assert not doc.dirty and saved == doc.path
    assert load_program(saved, doc.cell) == doc.program
    assert not list(saved.parent.glob(".*.tmp"))  # no temporary file left behind
    doc.undo()
    assert doc.dirty  # the saved state is the one with the edit
    other = tmp_path / "copy.xml"
    doc.save(other)
    assert doc.path == other and not doc.dirty


def test_revert_drops_edits(weld_doc):
    doc = weld_doc
    original = load_program(doc.path, doc.cell)
    edits.delete(doc, [0])
    doc.revert()
    assert doc.program == original and not doc.dirty and not doc.can_undo


def test_new_document_needs_save_as(cell_copy, tmp_path):
    from olp.cell.io import load_cell

    folder = cell_copy("abb_pick_and_place")
    doc = Document.new(load_cell(folder), folder / "cell.xml")
    assert doc.dirty is True or doc.path is None
    with pytest.raises(OlpError):
        doc.save()
    doc.save(tmp_path / "new.xml")
    assert not doc.dirty


def test_teach_move_records_the_pose_and_undoes_in_one_step(weld_doc):
    doc = weld_doc
    q = doc.robot.home
    n_points = len(doc.program.points)
    index = edits.teach_move(doc, 6, "LIN", q)  # after PTP L_approach, a point in workpiece
    ins = doc.program.instructions[index]
    assert isinstance(ins, Lin) and ins.tool == "torch"
    point = doc.program.points[ins.target.name]
    assert point.frame == "workpiece" and point.joints_hint == pytest.approx(tuple(q))
    assert doc.robot.branch(q) == point.branch
    doc.undo()
    assert len(doc.program.points) == n_points and doc.program.instructions[6] != ins


def test_snapshot_is_independent_of_later_edits(weld_doc):
    from olp.session import snapshot

    snap = snapshot(weld_doc)
    edits.delete(weld_doc, [0])
    assert len(snap.program.instructions) == len(weld_doc.program.instructions) + 1
    assert snap.version < weld_doc.version
    assert isinstance(snap.program.instructions[3], Ptp)
