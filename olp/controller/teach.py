"""Teaching on the pendant: record a PTP, LIN or CIRC at the robot's pose, touch up a point.

Each returns a plain `olp.teach.edit.ProgramEdit` (the points and the lines, where); the
program's holder carries it out (olp.session's Document as one undo step). A new point is a
Cartesian target in the active base with the active tool, the branch and the joints it was
taught at (`taught_target`); names are P1, P2, ... A CIRC takes two recorded poses: the
auxiliary point first, then the end point.

`ws` is what the controller runs: anything with `cell`, `program`, `placement` and `robot`.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from olp.cell.model import FLANGE, WORLD
from olp.geometry import Pose
from olp.program.instructions import MOVES, Circ, Lin, Ptp, targets_of
from olp.program.targets import CartesianTarget, JointTarget, PointRef
from olp.teach.edit import ProgramEdit, clamp_index, new_point_name

KINDS = ("PTP", "LIN", "CIRC")
DEFAULT_PATH_SPEED = 0.25  # m/s for a new LIN or CIRC when the program has no other to copy
DEFAULT_PTP_SPEED = 1.0  # fraction
PROGRAM = object()  # a speed or zone not given: what the program usually has (zone: exact stop)


def taught_target(ws, q, frame: str, tool: str, ext=None) -> CartesianTarget:
    """The TCP pose of joint vector q as a Cartesian target in `frame`, with its branch and joints;
    with the robot's external axes at `ext` (SI, None: it has none) the target records them, the
    robot base and the frame where those axes put them (a point on a positioner's frame stays on
    the part when the positioner turns)."""
    q = np.asarray(q, dtype=float)
    values = external_values(ws, ext)
    axes = tree = None
    if values is not None:
        tree = ws.cell.kinematics()
        axes = tree.axes_of(ws.placement.name, values.values)
    tcp = Pose.from_matrix(ws.robot.fk_matrix(q)) @ ws.cell.tool(tool).tcp  # in the robot base
    pose = ws.cell.express(tcp, frame, ws.placement.name, axes, tree=tree)
    return CartesianTarget(pose, frame, ws.robot.branch(q), tuple(float(v) for v in q), ext=values)


def external_values(ws, ext):
    """ExternalValues (E1..En, each in its unit) of the robot's external axes at `ext` (SI); None
    for a robot without any."""
    if ext is None or not len(ext):
        return None
    from olp.program.targets import ExternalValues

    axes = ws.cell.kinematics().external_axes(ws.placement.name)
    return ExternalValues(tuple(float(v) for v in ext), tuple(a.unit for a in axes))


def typical_speed(program, kind, default: float) -> float:
    """The speed most used by moves of `kind` in the program, else `default`."""
    speeds = [i.speed for i in program.instructions if isinstance(i, kind)]
    return max(set(speeds), key=speeds.count) if speeds else default


def path_speed(program) -> float:
    """The LIN/CIRC speed most used in the program (m/s), else the default."""
    speeds = Counter(i.speed for i in program.instructions if isinstance(i, (Lin, Circ)))
    return speeds.most_common(1)[0][0] if speeds else DEFAULT_PATH_SPEED


def frame_of(program, ref) -> str:
    """The base frame a move's target is taught in (world for axis values or a missing point)."""
    try:
        target = program.resolve(ref)
    except KeyError:
        return WORLD
    return target.frame if isinstance(target, CartesianTarget) else WORLD


def record(ws, index: int, kind: str, q, *, frame: str | None = None, tool: str | None = None,
           aux_q=None, speed=PROGRAM, zone=PROGRAM, ext=None, aux_ext=None) -> ProgramEdit:
    """A move to the pose of joints `q`, inserted at line `index` (clamped). Tool and base
    default to those of the nearest move before (else after). A CIRC needs `aux_q`. `speed`
    (a PTP's fraction of its axes' speed, a path's m/s) and `zone` (m, None = exact stop) as the
    pendant's inline form gives them; not given: the program's usual speed, an exact stop.
    `ext` (`aux_ext`): the external axes (SI) at the point (the auxiliary point)."""
    edit = _record(ws, index, kind, q, frame=frame, tool=tool, aux_q=aux_q, ext=ext,
                   aux_ext=ext if aux_ext is None else aux_ext)
    if speed is PROGRAM and zone is PROGRAM:
        return edit
    from dataclasses import replace

    move = edit.instructions[0]
    changes = {}
    if speed is not PROGRAM:
        changes["speed"] = speed
    if zone is not PROGRAM:
        changes["zone"] = zone
    return replace(edit, instructions=(replace(move, **changes),))


def _record(ws, index: int, kind: str, q, *, frame, tool, aux_q, ext=None, aux_ext=None) -> ProgramEdit:
    kind = kind.upper()
    if kind not in KINDS:
        raise ValueError(f"record a PTP, LIN or CIRC, not {kind!r}")
    program, cell = ws.program, ws.cell
    index = clamp_index(program, index)
    before = [i for i in program.instructions[:index] if isinstance(i, MOVES)]
    after = [i for i in program.instructions[index:] if isinstance(i, MOVES)]
    model = (before[-1:] or after[:1] or [None])[0]
    tool = tool or (model.tool if model else (cell.tools[0].name if cell.tools else FLANGE))
    frame = frame or (frame_of(program, targets_of(model)[-1]) if model else WORLD)
    if not cell.has_frame(frame):
        raise ValueError(f"cell {cell.name!r} has no base {frame!r}")
    if not cell.has_tool(tool):
        raise ValueError(f"cell {cell.name!r} has no tool {tool!r}")
    name = new_point_name(program.points)
    if kind == "PTP":
        move = Ptp(PointRef(name), speed=typical_speed(program, Ptp, DEFAULT_PTP_SPEED), tool=tool)
        return ProgramEdit(f"Teach PTP {name}", {name: taught_target(ws, q, frame, tool, ext)}, index, (move,))
    if kind == "LIN":
        move = Lin(PointRef(name), speed=typical_speed(program, Lin, DEFAULT_PATH_SPEED), tool=tool)
        return ProgramEdit(f"Teach LIN {name}", {name: taught_target(ws, q, frame, tool, ext)}, index, (move,))
    if aux_q is None:
        raise ValueError("a CIRC needs its auxiliary point: record that first")
    aux = name
    end = new_point_name({*program.points, aux})
    points = {aux: taught_target(ws, aux_q, frame, tool, aux_ext), end: taught_target(ws, q, frame, tool, ext)}
    move = Circ(PointRef(aux), PointRef(end), speed=path_speed(program), tool=tool)
    return ProgramEdit("Teach CIRC", points, index, (move,))


def touch_up(ws, line: int, q, slot: int = -1, ext=None) -> tuple[ProgramEdit, str]:
    """Overwrite a move's point (slot: 0 = a CIRC's auxiliary point, -1 = the end point) with the
    pose of joints `q`, in the point's own base and the move's tool, and the external axes' values
    `ext` (SI; None: the robot has none). A taught point changes for every line using it; an
    inline target changes only this line. Returns the edit and the point's name (or "line N")."""
    ins = ws.program.instructions[line]
    if not isinstance(ins, MOVES):
        raise ValueError(f"line {line + 1} is not a motion: nothing to touch up")
    slots = targets_of(ins)
    slot = slot % len(slots)
    ref = slots[slot]
    old = ws.program.resolve(ref)
    if isinstance(old, JointTarget):
        new = JointTarget(tuple(float(v) for v in q), ext=external_values(ws, ext))
    else:
        new = taught_target(ws, q, old.frame, ins.tool, ext)
    if isinstance(ref, PointRef):
        return ProgramEdit(f"Touch up {ref.name}", {ref.name: new}), ref.name
    edit = ProgramEdit(f"Target of line {line + 1}", replaced={line: with_slot(ins, slot, new)})
    return edit, f"line {line + 1}"


def with_slot(ins, slot: int, target):
    """The move with target slot `slot` (0 = a CIRC's via point) replaced."""
    from dataclasses import replace

    if isinstance(ins, (Ptp, Lin)):
        return replace(ins, target=target)
    if isinstance(ins, Circ):
        return replace(ins, via=target) if slot == 0 else replace(ins, target=target)
    targets = list(ins.targets)
    targets[slot] = target
    return replace(ins, targets=tuple(targets))


class Teaching:
    """The pendant's teach keys, a part of `VirtualController` (it gets it as `ctl`): record a
    move after the pointer, the CIRC's auxiliary point first, touch up. The edits go to the
    controller's workspace (`ctl.document.apply`)."""

    def __init__(self, ctl) -> None:
        self.ctl = ctl
        self.aux_q = None  # the CIRC auxiliary point's joints, once taught
        self.aux_ext = None  # and the external axes there

    def _insert_index(self) -> int:
        program, pointer = self.ctl.program, self.ctl.pointer
        if not program.instructions or pointer is None:
            return len(program.instructions)
        return pointer + 1

    def record(self, kind: str, index: int | None = None, *, speed=PROGRAM, zone=PROGRAM) -> int | None:
        """Insert a PTP, LIN or CIRC to the robot's pose after the pointer (or at `index`); the
        pointer moves to the new line. A CIRC needs `teach_aux_point()` first. `speed`/`zone`:
        the inline form's values (see `record`)."""
        ctl = self.ctl
        if ctl.moving:
            ctl.note("busy", "Stop the robot before recording a point")
            return None
        kind = kind.upper()
        if ctl.path.structured:
            ctl.note("teach", "A structured program's lines are its statements: record through its editor "
                     "(olp.session.structure.teach_statement; the pendant's PTP/LIN keys do)", "warning")
            return None
        if kind == "CIRC" and self.aux_q is None:
            ctl.note("aux", "CIRC: record the auxiliary point first", "warning")
            return None
        index = self._insert_index() if index is None else index
        try:
            edit = record(ctl.document, index, kind, ctl.q, frame=ctl.base, tool=ctl.tool, aux_q=self.aux_q,
                          speed=speed, zone=zone, ext=ctl.ext, aux_ext=self.aux_ext)
        except ValueError as err:  # a speed or zone the move does not take
            ctl.note("teach", str(err), "warning")
            return None
        ctl.document.apply(edit)
        if kind == "CIRC":
            self.aux_q = None
            ctl.messages.clear("aux")
        ctl.executor.pointer = edit.index
        ctl.executor.bco_pending = False
        ctl.touch("pointer", "program")
        return edit.index

    def teach_aux_point(self) -> None:
        self.aux_q = self.ctl.q.copy()
        self.aux_ext = self.ctl.ext.copy()
        self.ctl.note("aux", "CIRC auxiliary point stored: move to the end point and record the CIRC")

    def touch_up(self, line: int | None = None, slot: int = -1) -> str | None:
        """Overwrite the point of `line` (default: the pointer's) with the robot's pose."""
        ctl = self.ctl
        line = ctl.pointer if line is None else line
        if line is None or not 0 <= line < len(ctl.program.instructions):
            ctl.note("touchup", "Touch up: no line selected", "warning")
            return None
        ins = ctl.program.instructions[line]
        if not isinstance(ins, MOVES):
            ctl.note("touchup", f"Touch up: line {line + 1} is not a motion", "warning")
            return None
        if ins.tool != ctl.tool:
            ctl.note("touchup", f"Touch up: the point keeps its tool {ins.tool} (active: {ctl.tool})", "warning")
        edit, name = touch_up(ctl.document, line, ctl.q, slot, ctl.ext)
        ctl.document.apply(edit)
        ctl.touch("program")
        return name
