"""The usual shape of a plugin: check the program, solve every target as the simulation did, write.

A plugin built on `SolvingPostProcessor` declares its language pieces and inherits check() and
export(); only what differs between controller languages lives in the plugin package.
"""

from __future__ import annotations

from typing import Any, Callable, ClassVar

from olp.post.api import ExportOptions, Issue, PostProcessor, PostResult
from olp.post.solve import configuration_changes, solve_program


class SolvingPostProcessor(PostProcessor):
    """Subclasses set `codec` (how poses are written, see olp.post.solve), `writer` (a class taking
    (program, cell, options, solution, issues) whose files() returns (files, main)), and the
    language's checks as staticmethods `program_checks(program, cell, options, robot)` and
    `flag_checks(program, solution)`."""

    codec: ClassVar[Any] = None
    writer: ClassVar[type | None] = None
    program_checks: ClassVar[Callable[..., list[Issue]]]
    flag_checks: ClassVar[Callable[..., list[Issue]]]

    def check(self, program, cell, options: ExportOptions | None = None) -> list[Issue]:
        from olp.robot.library import load_robot

        options = self.resolve_options(options)
        robot = load_robot(cell.robot(program.robot).model)
        return self.program_checks(program, cell, options, robot)

    def export(self, program, cell, options: ExportOptions | None = None, *, trajectory=None) -> PostResult:
        options = self.resolve_options(options)
        issues = self.check(program, cell, options)
        solution = solve_program(program, cell, self.codec, trajectory=trajectory)
        issues += solution.issues + configuration_changes(program, solution) + self.flag_checks(program, solution)
        files, main = self.writer(program, cell, options, solution, issues).files()
        return PostResult(self.name, files, main, issues, self.encoding, self.newline, solution)
