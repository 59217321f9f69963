"""Edits as a robot programmer asks for them, turned into undoable commands on a Document.

Values arrive in SI units (m, rad, s, fractions); `olp.session.properties` converts from what a
form shows (mm, deg, mm/s, %). Invalid values raise ValueError before anything changes.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from olp.cell.model import FLANGE, WORLD
from olp.controller import teach
from olp.controller.teach import DEFAULT_PATH_SPEED, DEFAULT_PTP_SPEED, frame_of, with_slot
from olp.geometry import Pose
from olp.program.instructions import MOVES, Circ, Comment, Lin, Ptp, SetOutput, Wait, targets_of
from olp.program.targets import CartesianTarget, JointTarget, PointRef, Target
from olp.session.commands import (
    DeleteInstructions, InsertInstruction, MoveInstruction, MoveInstructions, RenamePoint, ReplaceInstruction,
    SetPoint,
)
from olp.session.document import Document
from olp.session.external import taught_at, with_external
from olp.session.scene import flange_in_base, tcp_world
from olp.teach.edit import new_point_name

MOTION_TYPES = ("PTP", "LIN", "CIRC")
AUX_BULGE = 0.25  # a new CIRC's auxiliary point sits this fraction of the chord off the line


# -- lines --------------------------------------------------------------------------------------


def insert(doc: Document, index: int, instruction, text: str | None = None) -> int:
    """Insert `instruction` at `index` (clamped to the list); returns its index."""
    index = max(0, min(index, len(doc.program.instructions)))
    doc.execute(InsertInstruction(index, instruction, text or f"Insert line {index + 1}"))
    return index


def delete(doc: Document, indices) -> None:
    indices = tuple(sorted({int(i) for i in indices}))
    if not indices:
        return
    n = len(doc.program.instructions)
    if indices[0] < 0 or indices[-1] >= n:
        raise ValueError(f"line {indices[-1] + 1} does not exist (the program has {n} lines)")
    what = f"line {indices[0] + 1}" if len(indices) == 1 else f"{len(indices)} lines"
    doc.execute(DeleteInstructions(indices, f"Delete {what}"))


def move(doc: Document, index: int, offset: int) -> int:
    """Move a line up (offset < 0) or down; returns its new index (unchanged at the ends)."""
    target = max(0, min(index + offset, len(doc.program.instructions) - 1))
    if target != index:
        doc.execute(MoveInstruction(index, target, f"Move line {index + 1} {'up' if offset < 0 else 'down'}"))
    return target


def moved_rows(indices, to: int) -> list[int]:
    """Where lines `indices` end up when moved as one block before line `to` (see
    `move_instructions`); equal to the sorted indices when the move changes nothing."""
    indices = sorted({int(i) for i in indices})
    start = to - sum(1 for i in indices if i < to)
    return list(range(start, start + len(indices)))


def can_move(doc: Document, indices, to: int) -> bool:
    """True if moving `indices` before line `to` changes the order (a drop onto itself or next to
    itself does not), and every index is a line."""
    indices = sorted({int(i) for i in indices})
    n = len(doc.program.instructions)
    if not indices or indices[0] < 0 or indices[-1] >= n or not 0 <= to <= n:
        return False
    return moved_rows(indices, to) != indices


def move_instructions(doc: Document, indices, to: int) -> list[int]:
    """Move the lines `indices` (a block or any selection, kept in order) so that they stand
    together before the line now at `to` (0..len; len = after the last line), as one undo step.
    Returns their new indices; a move that changes nothing does nothing and returns them as they
    are."""
    indices = sorted({int(i) for i in indices})
    n = len(doc.program.instructions)
    if not indices:
        return []
    if indices[0] < 0 or indices[-1] >= n:
        bad = indices[0] if indices[0] < 0 else indices[-1]
        raise ValueError(f"line {bad + 1} does not exist (the program has {n} lines)")
    if not 0 <= to <= n:
        raise ValueError(f"cannot move lines to line {to + 1}: the program has {n} lines")
    new = moved_rows(indices, to)
    if new == indices:
        return new
    what = f"line {indices[0] + 1}" if len(indices) == 1 else f"{len(indices)} lines"
    where = f"line {new[0] + 1}" if len(new) == 1 else f"lines {new[0] + 1}-{new[-1] + 1}"
    doc.execute(MoveInstructions(tuple(indices), to, f"Move {what} to {where}"))
    return new


def replace_line(doc: Document, index: int, instruction, text: str, merge_key: str | None = None) -> None:
    doc.execute(ReplaceInstruction(index, instruction, text, merge_key), mergeable=merge_key is not None)


def _move_at(doc: Document, index: int):
    ins = doc.program.instructions[index]
    if not isinstance(ins, MOVES):
        raise ValueError(f"line {index + 1} is not a motion instruction")
    return ins


# -- motion parameters --------------------------------------------------------------------------


def set_speed(doc: Document, index: int, speed: float) -> None:
    """PTP: fraction of the axes' maximum (0..1]; LIN/CIRC/SPLINE: TCP speed in m/s."""
    ins = _move_at(doc, index)
    replace_line(doc, index, replace(ins, speed=speed), f"Speed of line {index + 1}", f"{index}:speed")


def set_zone(doc: Document, index: int, zone: float | None) -> None:
    """Blending distance in m; None (or 0) = exact stop."""
    ins = _move_at(doc, index)
    zone = None if zone is None or zone <= 0.0 else zone
    changes = {"zone": zone}
    if isinstance(ins, Ptp):
        changes["zone_fraction"] = None
    replace_line(doc, index, replace(ins, **changes), f"Zone of line {index + 1}", f"{index}:zone")


def set_tool(doc: Document, index: int, tool: str) -> None:
    ins = _move_at(doc, index)
    if not doc.cell.has_tool(tool):
        raise ValueError(f"cell {doc.cell.name!r} has no tool {tool!r}")
    replace_line(doc, index, replace(ins, tool=tool), f"Tool of line {index + 1}: {tool}")


def set_orientation(doc: Document, index: int, orientation: str) -> None:
    ins = _move_at(doc, index)
    if isinstance(ins, Ptp):
        raise ValueError("a PTP move has no orientation mode")
    replace_line(doc, index, replace(ins, orientation=orientation), f"Orientation of line {index + 1}")


def set_motion_type(doc: Document, index: int, kind: str) -> None:
    """Change a move to PTP, LIN or CIRC, keeping its end point, tool and zone. A new CIRC gets
    an auxiliary point off the straight line, to be touched up."""
    ins = _move_at(doc, index)
    kind = kind.upper()
    if kind not in MOTION_TYPES:
        raise ValueError(f"motion type must be one of {', '.join(MOTION_TYPES)}, not {kind!r}")
    current = type(ins).__name__.upper()
    if kind == current:
        return
    end = targets_of(ins)[-1]
    zone = ins.zone
    text = f"Line {index + 1}: {current} -> {kind}"
    if kind == "PTP":
        new = Ptp(end, speed=teach.typical_speed(doc.program, Ptp, DEFAULT_PTP_SPEED), zone=zone, tool=ins.tool)
        replace_line(doc, index, new, text)
        return
    speed = ins.speed if not isinstance(ins, Ptp) else teach.typical_speed(doc.program, Lin, DEFAULT_PATH_SPEED)
    orientation = getattr(ins, "orientation", "slerp")
    if kind == "LIN":
        replace_line(doc, index, Lin(end, speed=speed, zone=zone, tool=ins.tool, orientation=orientation), text)
        return
    with doc.batch(text):
        via = _new_aux_point(doc, index, end, ins.tool)
        replace_line(doc, index, Circ(via, end, speed=speed, zone=zone, tool=ins.tool,
                                      orientation=orientation), text)


def _new_aux_point(doc: Document, index: int, end, tool: str) -> PointRef:
    start = start_pose_world(doc, index)
    tool_model = doc.cell.tool(tool)
    end_world = tcp_world(doc.cell, doc.placement, doc.robot, doc.program.resolve(end), tool_model)
    if start is None or end_world is None:
        raise ValueError(f"line {index + 1}: the start of the arc is unknown; teach a move before it first")
    chord = end_world[:3, 3] - start[:3, 3]
    length = float(np.linalg.norm(chord))
    if length < 1e-6:
        raise ValueError(f"line {index + 1} starts where it ends; an arc needs two different points")
    side = np.cross(chord, [0.0, 0.0, 1.0])
    if np.linalg.norm(side) < 1e-9:  # a vertical chord: bulge along world x
        side = np.cross(chord, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    middle = Pose.from_matrix(start).interpolate(Pose.from_matrix(end_world), 0.5)
    world = Pose(tuple(middle.p + side * AUX_BULGE * length), middle.quaternion)
    frame = frame_of(doc.program, end)
    name = new_point_name(doc.program.points, f"{end.name}_aux" if isinstance(end, PointRef) else "aux")
    target = CartesianTarget(doc.cell.express(world, frame), frame)
    doc.execute(SetPoint(name, _with_hint(doc, target, tool_model, near=None), (index,),
                         f"Teach auxiliary point {name}"))
    return PointRef(name)


def start_pose_world(doc: Document, index: int) -> np.ndarray | None:
    """TCP pose (world) where the move at `index` starts: the end of the move before it."""
    for ins in reversed(doc.program.instructions[:index]):
        if isinstance(ins, MOVES):
            try:
                target = doc.program.resolve(targets_of(ins)[-1])
            except KeyError:
                return None
            tool = doc.cell.tool(ins.tool) if doc.cell.has_tool(ins.tool) else doc.cell.tool(FLANGE)
            return tcp_world(doc.cell, doc.placement, doc.robot, target, tool)
    return None


# -- targets ------------------------------------------------------------------------------------


def _with_hint(doc: Document, target: CartesianTarget, tool, near) -> CartesianTarget:
    """Re-solve the joints hint (the taught axis values) for an edited pose, on the same branch
    and nearest to the old hint; None if the robot cannot reach it any more."""
    if not doc.cell.has_frame(target.frame):
        return replace(target, joints_hint=None)
    flange = flange_in_base(doc.cell, doc.placement, target, tool)
    result = doc.robot.ik(flange, near=near, branch=target.branch, flags=target.flags)
    return replace(target, joints_hint=None if not result else tuple(float(v) for v in result.best))


def set_target(doc: Document, index: int, slot: int, target: Target, *, merge: bool = False,
               what: str = "values") -> None:
    """Give slot `slot` of line `index` new values. A taught point changes for every line using
    it; an inline target changes only this line. `what` names the change in the Undo menu
    ('Point P1: X Y Z A B C'); a touch-up (the robot's pose taken over) is `touch_up`'s own step."""
    ins = _move_at(doc, index)
    ref = targets_of(ins)[slot]
    key = f"{index}:target:{slot}" if merge else None
    if isinstance(ref, PointRef):
        users = tuple(doc.program.users_of(ref.name))
        doc.execute(SetPoint(ref.name, target, users, f"Point {ref.name}: {what}", key), mergeable=merge)
        return
    replace_line(doc, index, with_slot(ins, slot, target), f"Target of line {index + 1}: {what}", key)


def set_cartesian_values(doc: Document, index: int, slot: int, x_mm, y_mm, z_mm, a_deg, b_deg, c_deg) -> None:
    """New X Y Z (mm) A B C (deg, KUKA ZYX) for a Cartesian target, in its own frame."""
    ins = _move_at(doc, index)
    old = doc.program.resolve(targets_of(ins)[slot])
    if not isinstance(old, CartesianTarget):
        raise ValueError(f"line {index + 1}: the target holds axis values, not a Cartesian pose")
    new = replace(old, pose=Pose.from_kuka_abc(x_mm, y_mm, z_mm, a_deg, b_deg, c_deg))
    new = _with_hint(doc, new, doc.cell.tool(ins.tool), near=old.joints_hint)
    set_target(doc, index, slot, new, merge=True, what="X Y Z A B C")


def set_axis_values(doc: Document, index: int, slot: int, axes_deg) -> None:
    """New axis values as the controller shows them (deg) for a joint target."""
    ins = _move_at(doc, index)
    old = doc.program.resolve(targets_of(ins)[slot])
    if not isinstance(old, JointTarget):
        raise ValueError(f"line {index + 1}: the target is a Cartesian pose, not axis values")
    q = doc.robot.from_controller_deg(axes_deg)
    set_target(doc, index, slot, replace(old, joints=tuple(float(v) for v in q)), merge=True, what="axis values")


def program_external(doc: Document, index: int, slot: int, on: bool) -> None:
    """Let a target program the robot's external axes (on: at the values they have there now,
    as the moves before leave them) or not (off: they stay where they are). One undo step."""
    from olp.motion.external import move_external_values
    from olp.program.targets import ExternalValues
    from olp.session.external import mechanisms_of

    ins = _move_at(doc, index)
    old = doc.program.resolve(targets_of(ins)[slot])
    mech = mechanisms_of(doc)
    if mech is None or not mech.axes:
        raise ValueError(f"robot {doc.placement.name!r} has no external axes")
    if (old.ext is not None) == on:
        return
    ext = None
    if on:
        before = move_external_values(doc.program, doc.cell, doc.placement).get(index, mech.home)
        ext = ExternalValues(tuple(float(v) for v in mech.clamp(before)), tuple(a.unit for a in mech.axes))
    set_target(doc, index, slot, replace(old, ext=ext), what="external axes " + ("programmed" if on else "kept"))


def set_external_value(doc: Document, index: int, slot: int, axis: int, value: float) -> None:
    """External axis E(axis+1) of a target to `value` in mm or degrees (its unit), within the
    axis' limits; typing merges into one undo step."""
    from olp.program.targets import ExternalValues
    from olp.session.external import mechanisms_of

    ins = _move_at(doc, index)
    old = doc.program.resolve(targets_of(ins)[slot])
    mech = mechanisms_of(doc)
    if mech is None or not 0 <= axis < len(mech.axes):
        raise ValueError(f"robot {doc.placement.name!r} has no external axis E{axis + 1}")
    spec = mech.axes[axis]
    si = spec.from_display(value)
    if not spec.lower - 1e-9 <= si <= spec.upper + 1e-9:
        raise ValueError(f"{spec.name} {value:g} {spec.unit} is outside its limits "
                         f"{spec.to_display(spec.lower):g} .. {spec.to_display(spec.upper):g} {spec.unit}")
    values = list(mech.clamp(old.ext.values if old.ext is not None else None))
    values[axis] = si
    ext = ExternalValues(tuple(values), tuple(a.unit for a in mech.axes))
    set_target(doc, index, slot, replace(old, ext=ext), merge=True, what=spec.name)


def set_frame(doc: Document, index: int, slot: int, frame: str, *, keep_world_pose: bool = True) -> None:
    """Refer a Cartesian target to another base frame. By default the point stays where it is in
    the cell (its values change); with keep_world_pose=False the values stay and it moves."""
    ins = _move_at(doc, index)
    old = doc.program.resolve(targets_of(ins)[slot])
    if not isinstance(old, CartesianTarget):
        raise ValueError(f"line {index + 1}: an axis target has no base frame")
    if not doc.cell.has_frame(frame):
        raise ValueError(f"cell {doc.cell.name!r} has no frame {frame!r}")
    if frame == old.frame:
        return
    pose = old.pose
    if keep_world_pose:
        pose = doc.cell.express(old.pose, frame, given_in=old.frame)
    new = _with_hint(doc, replace(old, pose=pose, frame=frame), doc.cell.tool(ins.tool), near=old.joints_hint)
    set_target(doc, index, slot, new, what=f"base {frame}")


def set_point_ref(doc: Document, index: int, slot: int, name: str) -> None:
    """Let line `index` go to another taught point."""
    ins = _move_at(doc, index)
    if name not in doc.program.points:
        raise ValueError(f"the program has no point {name!r}")
    replace_line(doc, index, with_slot(ins, slot, PointRef(name)), f"Line {index + 1} goes to {name}")


# -- the cell tree: points, frames and parts by name ---------------------------------------------


def rename_point(doc: Document, old: str, new: str) -> None:
    """Rename a taught point; the moves that name it follow (one undo step)."""
    from olp.cell.model import check_name

    if old not in doc.program.points:
        raise ValueError(f"the program has no point {old!r}")
    if new == old:
        return
    check_name(new, "point")
    if new in doc.program.points:
        raise ValueError(f"the program already has a point {new!r}: choose another name")
    users = tuple(doc.program.users_of(old))
    doc.execute(RenamePoint(old, new, f"Rename point {old} to {new}", users))


def set_point_pose(doc: Document, name: str, x_mm, y_mm, z_mm, a_deg, b_deg, c_deg) -> None:
    """A taught Cartesian point at X Y Z (mm) A B C (deg, KUKA ZYX) in its own frame; the joints it
    was taught at are solved again on its branch (nearest the old ones)."""
    old = doc.program.points.get(name)
    if old is None:
        raise ValueError(f"the program has no point {name!r}")
    if not isinstance(old, CartesianTarget):
        raise ValueError(f"point {name} holds axis values, not a pose: edit them in Properties (the line's target)")
    users = tuple(doc.program.users_of(name))
    tool = next((doc.program.instructions[i].tool for i in users), FLANGE)
    tool = tool if doc.cell.has_tool(tool) else FLANGE
    new = replace(old, pose=Pose.from_kuka_abc(x_mm, y_mm, z_mm, a_deg, b_deg, c_deg))
    new = _with_hint(doc, new, doc.cell.tool(tool), near=old.joints_hint)
    doc.execute(SetPoint(name, new, users, f"Point {name}: X Y Z A B C"))


def _cell_step(doc: Document, cell, text: str, store) -> None:
    if store is None:
        from olp.session.calibrate import store_cell

        store = store_cell(doc.cell_path)
    doc.swap_cell(cell, text, store=store)


def set_frame_pose(doc: Document, name: str, x_mm, y_mm, z_mm, a_deg, b_deg, c_deg, store=None) -> None:
    """Move a cell frame (relative to its parent; its points go with it) as one undo step; the cell
    file is written (`store`, default: the document's cell file)."""
    cell = doc.cell
    frame = cell.frame(name) if cell.has_frame(name) and name != WORLD else None
    if frame is None:
        raise ValueError(f"cell {cell.name!r} has no frame {name!r} that can move (world stays)")
    pose = Pose.from_kuka_abc(x_mm, y_mm, z_mm, a_deg, b_deg, c_deg)
    frames = tuple(replace(f, pose=pose) if f.name == name else f for f in cell.frames)
    _cell_step(doc, replace(cell, frames=frames), f"Move frame {name}", store)


def set_part_pose(doc: Document, name: str, x_mm, y_mm, z_mm, a_deg, b_deg, c_deg, store=None) -> None:
    """Move a part or fixture (in its frame) as one undo step; the cell file is written."""
    cell = doc.cell
    part = cell.part(name)
    pose = Pose.from_kuka_abc(x_mm, y_mm, z_mm, a_deg, b_deg, c_deg)
    parts = tuple(replace(p, pose=pose) if p.name == name else p for p in cell.parts)
    _cell_step(doc, replace(cell, parts=parts), f"Move {part.kind} {name}", store)


def rename_frame(doc: Document, old: str, new: str, store=None) -> None:
    """Rename a cell frame: the frames and parts placed in it and the program's targets in it follow,
    as one undo step. Refused while another program of the cell uses it (it would not load)."""
    from olp.cell.model import check_name
    from olp.session.calibrate import cell_programs_of

    cell = doc.cell
    if old == WORLD or not cell.has_frame(old):
        raise ValueError(f"cell {cell.name!r} has no frame {old!r} to rename")
    if new == old:
        return
    check_name(new, "frame")
    if cell.has_frame(new) or any(t.name == new for t in cell.tools) or any(p.name == new for p in cell.parts):
        raise ValueError(f"cell {cell.name!r} already has {new!r}: choose another name")
    others = [p.name for p in cell_programs_of(cell) if p.name != doc.program.name and _uses_frame(p, old)]
    if others:
        raise ValueError(f"programs {', '.join(others)} of the cell use frame {old}: rename it there first "
                         "or keep the name")
    frames = tuple(replace(f, name=new if f.name == old else f.name, parent=new if f.parent == old else f.parent)
                   for f in cell.frames)
    parts = tuple(replace(p, frame=new) if p.frame == old else p for p in cell.parts)
    with doc.batch(f"Rename frame {old} to {new}"):
        _cell_step(doc, replace(cell, frames=frames, parts=parts), f"Rename frame {old} to {new}", store)
        for name, target in list(doc.program.points.items()):
            if isinstance(target, CartesianTarget) and target.frame == old:
                doc.execute(SetPoint(name, replace(target, frame=new), tuple(doc.program.users_of(name)),
                                     f"Point {name}: base {new}"))
        for i, ins in enumerate(doc.program.instructions):
            if not isinstance(ins, MOVES):
                continue
            changed = ins
            for slot, ref in enumerate(targets_of(ins)):
                if isinstance(ref, CartesianTarget) and ref.frame == old:
                    changed = with_slot(changed, slot, replace(ref, frame=new))
            if changed is not ins:
                replace_line(doc, i, changed, f"Line {i + 1}: base {new}")


def _uses_frame(program, frame: str) -> bool:
    targets = list(program.points.values())
    targets += [ref for ins in program.instructions if isinstance(ins, MOVES) for ref in targets_of(ins)]
    return any(isinstance(t, CartesianTarget) and t.frame == frame for t in targets)


# -- teaching (olp.controller.teach makes the edit; here it becomes one undo step) --------------


def teach_move(doc: Document, index: int, kind: str, q, *, frame: str | None = None,
               tool: str | None = None, ext=None) -> int:
    """Record a new point at the robot's pose q and insert a PTP or LIN to it at `index`.
    Tool and base default to those of the move before. `ext`: the external axes' values (SI)
    the pose stands at (a track, a positioner), recorded on the point (default: their home).
    Returns the new line's index."""
    if kind.upper() not in ("PTP", "LIN"):
        raise ValueError("teach a PTP or a LIN; a CIRC needs two points")
    ws = taught_at(doc, ext)
    edit = with_external(ws, teach.record(ws, index, kind, q, frame=frame, tool=tool, ext=ws.ext))
    doc.apply(edit)
    return edit.index


def touch_up(doc: Document, index: int, q, slot: int = -1, ext=None) -> None:
    """Overwrite a move's point with the robot's pose q (keeping its base frame); `ext` as in
    `teach_move`."""
    _move_at(doc, index)
    ws = taught_at(doc, ext)
    edit, _ = teach.touch_up(ws, index, q, slot, ws.ext)
    ins = doc.program.instructions[index]
    doc.apply(with_external(ws, edit, slot, auxiliary=isinstance(ins, Circ) and slot % 2 == 0))


def insert_logic(doc: Document, index: int, kind: str) -> int:
    """Insert a WAIT, OUT or comment line with sensible defaults; returns its index."""
    instruction = logic_instruction(doc, kind)
    return insert(doc, index, instruction, f"Insert {kind.lower()} at line {index + 1}")


def logic_instruction(doc: Document, kind: str):
    """A new WAIT (1 s), OUT (the cell's first output, on) or empty comment."""
    kind = kind.upper()
    if kind == "WAIT":
        instruction = Wait(1.0)
    elif kind == "OUT":
        outputs = [s.name for s in doc.cell.signals if s.direction == "out"]
        if not outputs:
            raise ValueError(f"cell {doc.cell.name!r} has no output signals")
        instruction = SetOutput(outputs[0], True)
    elif kind == "COMMENT":
        instruction = Comment("")
    else:
        raise ValueError(f"unknown line kind {kind!r} (WAIT, OUT or COMMENT)")
    return instruction


__all__ = [
    "MOTION_TYPES", "can_move", "delete", "insert", "insert_logic", "logic_instruction", "move", "move_instructions",
    "moved_rows", "program_external", "set_axis_values", "set_external_value",
    "set_cartesian_values", "set_frame", "set_motion_type", "set_orientation", "set_point_ref",
    "set_speed", "set_target", "set_tool", "set_zone", "start_pose_world",
    "teach_move", "touch_up",
]
