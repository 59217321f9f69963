"""Curve teaching for the editor: `olp.teach.teach_curve` on a snapshot of the document, started
from the joints the window's plan took before the insertion point when that plan is of the
program as it is (issue 15: resolve and solve once, every consumer takes the planner's joints).

    planned = curves.plan_for(snap, simulation.result)   # the Trajectory, or None
    taught = curves.teach(snap, curve, "workpiece", settings, index, planned)   # in a worker thread
    doc.apply(taught_edit(doc.program, taught, index))   # one undo step
"""

from __future__ import annotations

from olp.session.document import Snapshot


def plan_for(snap: Snapshot, result):
    """The trajectory of `result` (a services.PlanResult) when it is a plan of `snap`'s program
    as it is: planned at the same version, of the lines themselves (a structured program's plan
    is of its executed path, whose lines are others) and with a solution only where the program
    has a move with that target; a plan that stops before an error has the lines before it.
    None otherwise (teaching then solves the points before the insertion point itself)."""
    timeline = getattr(result, "timeline", None)
    if timeline is None or result.version != snap.version or snap.program.is_structured:
        return None
    trajectory = timeline.trajectory
    solutions = getattr(trajectory, "solutions", None)
    if not solutions:
        return None
    from olp.program.instructions import MOVES, targets_of

    instructions = snap.program.instructions
    for line, slot in solutions:
        if not (0 <= line < len(instructions) and isinstance(instructions[line], MOVES)
                and slot < len(targets_of(instructions[line]))):
            return None
    return trajectory


def teach(snap: Snapshot, curve, frame: str, settings, index: int, planned=None, progress=None, cancelled=None):
    """The statements taking the snapshot's robot along `curve` (in cell frame `frame`), to go in
    at line `index` (olp.teach.TaughtPath); `planned`: `plan_for`'s trajectory, if any."""
    from olp.teach import teach_curve

    return teach_curve(curve, frame, snap.program, snap.cell, settings, index=index, trajectory=planned)
