"""What the editor shows and edits of a robot's external axes (issue 21), headless: the cell at
given axis values (olp.session.external), the timeline's axes, the manual pose's E1.., teaching
and the properties with ext, the cell tree's mechanisms."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from olp.session import Document, edits, properties
from olp.session.cell_tree import cell_tree
from olp.session.external import CellMechanisms, axes_words
from olp.session.manual import ManualPose
from olp.session.timeline import Timeline
from tests.session.external_programs import SHUTTLE


@pytest.fixture
def positioner_doc(cell_copy):
    return Document.open(cell_copy("positioner_welding"))


@pytest.fixture
def track_doc(cell_copy):
    return Document.open(cell_copy("track_handling"))


def test_the_part_and_frames_on_a_positioner_turn_with_its_axes(positioner_doc):
    doc = positioner_doc
    mech = CellMechanisms(doc.cell, doc.placement)
    home, tilted = mech.at(), mech.at([math.pi / 2, 0.0])
    assert np.allclose(home.frames["pipe"], doc.cell.frame_pose("pipe").matrix)
    # E1 tilts the pipe's axis from vertical to horizontal; the pipe body and the frame move alike
    assert home.frames["pipe"][2, 2] == pytest.approx(1.0) and abs(tilted.frames["pipe"][2, 2]) < 1e-9
    part = doc.cell.part("pipe_body").pose.matrix
    assert np.allclose(tilted.parts["pipe_body"], tilted.frames["pipe"] @ part)
    assert np.allclose(tilted.robot_base, doc.placement.base.matrix)  # the arm stands where it stands
    # the positioner's links move with its joints
    visuals = mech.visual_matrices("positioner1", tilted.mechanisms["positioner1"])
    assert not np.allclose(visuals, mech.visual_matrices("positioner1", home.mechanisms["positioner1"]))
    assert np.allclose(mech.clamp([10.0, -10.0]), [mech.axes[0].upper, mech.axes[1].lower])


def test_timeline_gives_the_axes_and_the_base_on_a_track(track_doc):
    doc = track_doc
    t = np.array([0.0, 1.0, 2.0])
    q = np.tile(doc.robot.home, (3, 1))
    trajectory = SimpleNamespace(t=t, q=q, instruction=np.array([0, 1, 1]), ext=np.array([[0.5], [2.0], [3.5]]))
    timeline = Timeline(trajectory, doc)
    assert timeline.ext_at(1.5) == pytest.approx([2.75])
    assert timeline.base_at(1.5)[0, 3] == pytest.approx(2.75)
    flange = timeline.flange_at(1.5)
    assert np.allclose(flange, timeline.base_at(1.5) @ doc.robot.fk_matrix(doc.robot.home))


def test_manual_pose_moves_the_track_within_its_limits_and_teaches_there(track_doc):
    doc = track_doc
    pose = ManualPose(doc)
    (slider,) = pose.external_sliders()
    assert (slider.name, slider.unit, slider.lower, slider.upper) == ("E1", "mm", 0.0, 4000.0)
    before = pose.tcp_world()
    assert pose.set_axis(doc.robot.dof, 1.25) is None
    assert pose.tcp_world()[0, 3] - before[0, 3] == pytest.approx(1.25 - slider.value / 1000.0)
    assert pose.set_external(0, 4.5) == "Software limit switch E1 +" and pose.ext == pytest.approx([1.25])
    line = edits.teach_move(doc, 1, "PTP", pose.q, ext=pose.ext)
    point = doc.program.points[doc.program.instructions[line].target.name]
    assert point.ext.text() == "1250mm"
    world = (doc.cell.frame_pose(point.frame) @ point.pose).matrix
    assert np.allclose(world, pose.tcp_world(), atol=1e-9)  # the TCP where the track had the robot


def test_teaching_on_a_turned_positioner_puts_the_point_on_the_part_where_it_is(positioner_doc):
    doc = positioner_doc
    q = np.radians([-70, -90, 90, 0, 45, 0])
    ext = np.radians([60.0, 30.0])
    line = edits.teach_move(doc, 4, "PTP", q, frame="pipe", ext=ext)
    name = doc.program.instructions[line].target.name
    point = doc.program.points[name]
    assert point.frame == "pipe" and np.allclose(point.ext.values, ext)
    tree = doc.cell.kinematics()
    axes = tree.axes_of("r1", ext)
    tcp = doc.placement.base.matrix @ doc.robot.fk_matrix(q) @ doc.cell.tool("torch").tcp.matrix
    assert np.allclose(tree.frame_matrix("pipe", axes) @ point.pose.matrix, tcp, atol=1e-9)
    q, ext = np.radians([-60, -85, 95, 10, 40, 5]), np.radians([-20.0, 110.0])
    edits.touch_up(doc, line, q, ext=ext)  # touched up with the positioner turned elsewhere
    moved = doc.program.points[name]
    tcp = doc.placement.base.matrix @ doc.robot.fk_matrix(q) @ doc.cell.tool("torch").tcp.matrix
    assert np.allclose(moved.ext.values, ext)
    assert np.allclose(tree.frame_matrix("pipe", tree.axes_of("r1", ext)) @ moved.pose.matrix, tcp, atol=1e-9)


def test_properties_program_and_edit_a_targets_external_axes(track_doc):
    doc = track_doc
    index = next(i for i, ins in enumerate(doc.program.instructions)
                 if hasattr(ins, "target") and getattr(doc.program.resolve(ins.target), "ext", 1) is None)
    keys = {f.key: f for f in properties.fields(doc, index)}
    assert keys["t0.ext"].value is False and "t0.e0" not in keys
    properties.apply(doc, index, "t0.ext", True)
    target = doc.program.resolve(doc.program.instructions[index].target)
    assert target.ext is not None and target.ext.units == ("mm",)
    field = {f.key: f for f in properties.fields(doc, index)}["t0.e0"]
    assert (field.label, field.unit, field.minimum, field.maximum) == ("eax_a", "mm", 0.0, 4000.0)
    properties.apply(doc, index, "t0.e0", 1200.0)
    properties.apply(doc, index, "t0.e0", 1300.0)
    doc.end_merge()
    assert doc.program.resolve(doc.program.instructions[index].target).ext.text() == "1300mm"
    doc.undo()  # the typing was one step
    assert doc.program.resolve(doc.program.instructions[index].target).ext == target.ext
    with pytest.raises(ValueError, match="outside its limits"):
        properties.apply(doc, index, "t0.e0", 4200.0)


def test_cell_tree_lists_mechanisms_with_their_axes(positioner_doc, track_doc):
    groups = {g.kind: g for g in cell_tree(positioner_doc)}
    (item,) = groups["mechanism"].items
    assert item.name == "positioner1" and [a for a, _ in item.axes] == ["E1", "E2"]
    (track,) = {g.kind: g for g in cell_tree(track_doc)}["mechanism"].items
    assert track.axes[0][0] == "eax_a" and "slides 0 .. 4000 mm" in track.axes[0][1]
    assert axes_words("FANUC")[0] == "Extended axes"


def test_a_cell_without_mechanisms_has_no_mechanism_group(weld_doc):
    assert "mechanism" not in {g.kind for g in cell_tree(weld_doc)}
    assert ManualPose(weld_doc).external_sliders() == []


def test_move_to_a_target_without_values_takes_the_axes_the_program_has_there(cell_copy):
    folder = cell_copy("track_handling")
    (folder / "programs" / "shuttle.xml").write_text(SHUTTLE)
    doc = Document.open(folder, "shuttle")
    pose = ManualPose(doc)
    assert pose.ext == pytest.approx([0.0])
    preview = pose.move_to(2, kind="PTP")  # above_b has no E1: the 3500 mm line 2 left
    assert preview.ext[-1] == pytest.approx([3.5])
    pose.finish(preview)
    assert pose.ext == pytest.approx([3.5])
    target = (doc.cell.frame_pose("station_b") @ doc.program.points["above_b"].pose).matrix
    assert np.allclose(pose.tcp_world()[:3, 3], target[:3, 3], atol=1e-6)


def test_properties_name_the_rule_and_show_the_values_it_gives(positioner_doc, track_doc):
    from olp.session.external import rule_values

    for doc, kind in ((positioner_doc, "seam_flat"), (track_doc, "follow_tcp")):
        schedule_moves = [i for i, ins in enumerate(doc.program.instructions) if hasattr(ins, "target")
                          and getattr(doc.program.resolve(ins.target), "ext", 1) is None
                          and hasattr(doc.program.resolve(ins.target), "pose")]
        index = schedule_moves[-1]
        keys = {f.key: f for f in properties.fields(doc, index)}
        assert keys["t0.ext"].value is False and keys["t0.ext"].special == f"programmed|from the rule {kind}"
        ruled = rule_values(doc, index, 0)
        mech_axes = doc.cell.kinematics().external_axes(doc.placement.name)
        for k in ruled.axes:  # read only, in the axis' display unit, the rule's value
            field = keys[f"t0.r{k}"]
            assert field.kind == "info" and field.unit == mech_axes[k].unit
            assert float(field.value) == pytest.approx(mech_axes[k].to_display(ruled.values[k]), abs=0.01)
        # a target that gives its own values is "programmed" and has no rule fields
        own = next(i for i, ins in enumerate(doc.program.instructions) if hasattr(ins, "target")
                   and getattr(doc.program.resolve(ins.target), "ext", None) is not None)
        own_keys = {f.key for f in properties.fields(doc, own)}
        assert "t0.e0" in own_keys and not any(".r" in k for k in own_keys)
    # seam_flat on weld_pipe: the torch-down values are the positioner tilted (E1 90 deg)
    welding = {f.key: f for f in properties.fields(positioner_doc, 4)}
    assert float(welding["t0.r0"].value) == pytest.approx(90.0, abs=0.01)


def test_a_program_without_rules_keeps_the_axes(track_doc):
    doc = track_doc
    doc.program.external_rules = []
    index = next(i for i, ins in enumerate(doc.program.instructions) if hasattr(ins, "target")
                 and getattr(doc.program.resolve(ins.target), "ext", 1) is None)
    keys = {f.key: f for f in properties.fields(doc, index)}
    assert keys["t0.ext"].special == "programmed|kept" and not any(".r" in k for k in keys)


def test_move_to_previews_keep_the_programs_external_rules(cell_copy, monkeypatch):
    import olp.motion.external as external

    folder = cell_copy("track_handling")
    (folder / "programs" / "shuttle.xml").write_text(
        SHUTTLE.replace("  <instructions>", '  <external_rule kind="follow_tcp" offset_mm="0"/>\n  <instructions>'))
    doc = Document.open(folder, "shuttle")
    assert [r.kind for r in doc.program.external_rules] == ["follow_tcp"]
    planned = []
    real = external.plan_external
    monkeypatch.setattr(external, "plan_external", lambda program, *a, **k: planned.append(program) or
                        real(program, *a, **k))
    pose = ManualPose(doc)
    preview = pose.move_to(2, kind="PTP")  # above_b has no E1: the rule puts the robot under it
    assert planned[-1].external_rules == doc.program.external_rules
    ruled = {f.key: f for f in properties.fields(doc, 2)}["t0.r0"]
    assert preview.ext[-1][0] * 1000.0 == pytest.approx(float(ruled.value), abs=0.01)
