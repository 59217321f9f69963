"""The ABB RAPID post-processor (IRC5 .mod; OmniCore reads it too)."""

from __future__ import annotations

from olp.post.api import ExportOptions, ImportResult, Issue, PostProcessor, PostResult
from olp.post.solve import configuration_changes, solve_program
from postprocessors.abb_rapid.check import check_program, flag_warnings
from postprocessors.abb_rapid.language import CODEC
from postprocessors.abb_rapid.settings import SETTINGS
from postprocessors.abb_rapid.templates import TEMPLATES
from postprocessors.abb_rapid.writer import ENCODING, RapidWriter


class AbbRapidPost(PostProcessor):
    name = "abb_rapid"
    vendor = "ABB"
    language = "RAPID"
    description = "ABB IRC5 / OmniCore: one RAPID program module (.mod)"
    suffixes = (".mod", ".modx", ".prg")
    styles = ("module",)
    default_max_moves_per_part = 2000
    encoding = ENCODING
    newline = "\r\n"
    templates = TEMPLATES
    settings = SETTINGS

    def check(self, program, cell, options: ExportOptions | None = None) -> list[Issue]:
        from olp.robot.library import load_robot

        options = self.resolve_options(options)
        robot = load_robot(cell.robot(program.robot).model)
        return check_program(program, cell, options, robot)

    def export(self, program, cell, options: ExportOptions | None = None, *, trajectory=None) -> PostResult:
        options = self.resolve_options(options)
        issues = self.check(program, cell, options)
        solution = solve_program(program, cell, CODEC, trajectory=trajectory)
        issues += solution.issues + configuration_changes(program, solution) + flag_warnings(program, solution)
        files, main = RapidWriter(program, cell, options, solution, issues).files()
        return PostResult(self.name, files, main, issues, self.encoding, self.newline, solution)

    def import_(self, source, *, cell=None, main: str | None = None) -> ImportResult:
        from postprocessors.abb_rapid.reader import read_rapid

        return read_rapid(source, cell=cell, main=main)
