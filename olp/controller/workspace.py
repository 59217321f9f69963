"""What the controller runs: a cell and a program, and where its teaching goes.

The controller reads `cell`, `program`, `placement`, `robot`, `version` and `changed` (an
`olp.events.Event` carrying a change with `rows` and `reset`) and hands its edits to
`apply(edit)` (an `olp.teach.edit.ProgramEdit`). olp.session's `Document` is such a workspace,
with undo; `LocalProgram` is the plain one a headless controller makes for itself (`workspace_of`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from olp.events import Event
from olp.program.program import Program
from olp.teach.edit import ProgramEdit, apply_to_program


@dataclass(frozen=True)
class ProgramChanged:
    text: str
    rows: tuple[int, ...] = ()
    structural: bool = False
    reset: bool = False


class LocalProgram:
    """A cell and a program without an editor: edits change the program directly (no undo)."""

    def __init__(self, cell, program) -> None:
        self.cell = cell
        self.program = program
        self.version = 0
        self.changed = Event()  # ProgramChanged

    @cached_property
    def placement(self):
        return self.cell.robot(self.program.robot)

    @cached_property
    def robot(self):
        from olp.robot.library import load_robot

        return load_robot(self.placement.model)

    def apply(self, edit: ProgramEdit) -> None:
        apply_to_program(self.program, edit)
        rows = tuple(edit.lines) + tuple(edit.replaced)
        rows += tuple(r for name in edit.points for r in self.program.users_of(name))
        self.version += 1
        self.changed.emit(ProgramChanged(edit.text, tuple(sorted(set(rows))), bool(edit.instructions)))


def workspace_of(cell=None, program=None, robot_id: str | None = None, document=None):
    """What a controller runs: `document` if given, else a `LocalProgram` of `cell` and `program`
    (an empty one if None) on robot `robot_id`. ValueError without a cell or a document, or for
    a program that runs on another robot."""
    if document is not None:
        return document
    if cell is None:
        raise ValueError("VirtualController needs a cell or a document")
    if program is None:
        program = Program("new_program", robot=robot_id)
    elif robot_id is not None and program.robot not in (None, robot_id):
        raise ValueError(f"program {program.name!r} runs on {program.robot!r}, not {robot_id!r}")
    if program.robot is None and robot_id is not None:
        program.robot = robot_id
    return LocalProgram(cell, program)
