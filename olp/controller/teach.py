"""Teaching on the pendant: record a PTP, LIN or CIRC at the robot's pose, touch up a point.

Edits go through olp.session, so they are undoable like every other edit of the program: a new
point is a Cartesian target in the active base with the active tool, the branch and the joints it
was taught at (`edits.taught_target`); names are P1, P2, ... A CIRC takes two recorded poses:
the auxiliary point first, then the end point.
"""

from __future__ import annotations

from collections import Counter

from olp.program.instructions import MOVES, Circ, Lin, targets_of
from olp.program.targets import PointRef
from olp.session import edits
from olp.session.commands import InsertInstruction, SetPoint
from olp.session.document import Document

KINDS = ("PTP", "LIN", "CIRC")


def record(doc: Document, index: int, kind: str, q, *, frame: str, tool: str, aux_q=None) -> int:
    """Insert a move to the pose of joints `q` at line `index`; returns the new line's index."""
    kind = kind.upper()
    if kind not in KINDS:
        raise ValueError(f"record a PTP, LIN or CIRC, not {kind!r}")
    if not doc.cell.has_frame(frame):
        raise ValueError(f"cell {doc.cell.name!r} has no base {frame!r}")
    if not doc.cell.has_tool(tool):
        raise ValueError(f"cell {doc.cell.name!r} has no tool {tool!r}")
    if kind in ("PTP", "LIN"):
        return edits.teach_move(doc, index, kind, q, frame=frame, tool=tool)
    if aux_q is None:
        raise ValueError("a CIRC needs its auxiliary point: record that first")
    index = max(0, min(index, len(doc.program.instructions)))
    with doc.batch("Teach CIRC"):
        aux = edits.new_point_name(doc)
        doc.execute(SetPoint(aux, edits.taught_target(doc, aux_q, frame, tool), (index,), f"Teach {aux}"))
        end = edits.new_point_name(doc)
        doc.execute(SetPoint(end, edits.taught_target(doc, q, frame, tool), (index,), f"Teach {end}"))
        move = Circ(PointRef(aux), PointRef(end), speed=path_speed(doc), tool=tool)
        doc.execute(InsertInstruction(index, move, f"Insert CIRC {aux} {end}"))
    return index


def touch_up(doc: Document, line: int, q, slot: int = -1) -> str:
    """Overwrite a move's point (slot: 0 = a CIRC's auxiliary point, -1 = the end point) with the
    pose of joints `q`, in the point's own base and the move's tool. Returns the point's name."""
    ins = doc.program.instructions[line]
    if not isinstance(ins, MOVES):
        raise ValueError(f"line {line + 1} is not a motion: nothing to touch up")
    slots = targets_of(ins)
    ref = slots[slot % len(slots)]
    edits.touch_up(doc, line, q, slot)
    return ref.name if isinstance(ref, PointRef) else f"line {line + 1}"


def path_speed(doc: Document) -> float:
    """The LIN/CIRC speed most used in the program (m/s), else the session's default."""
    speeds = Counter(i.speed for i in doc.program.instructions if isinstance(i, (Lin, Circ)))
    return speeds.most_common(1)[0][0] if speeds else edits.DEFAULT_PATH_SPEED
