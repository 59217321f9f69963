"""The KUKA KRL post-processor (KR C4, KSS 8.x)."""

from __future__ import annotations

from olp.post.api import ExportOptions, ImportResult, Issue, PostProcessor, PostResult
from olp.post.solve import configuration_changes, solve_program
from postprocessors.kuka_krl.check import check_program, flag_warnings
from postprocessors.kuka_krl.language import CODEC
from postprocessors.kuka_krl.settings import SETTINGS
from postprocessors.kuka_krl.templates import TEMPLATES
from postprocessors.kuka_krl.writer import ENCODING, KrlWriter


class KukaKrlPost(PostProcessor):
    name = "kuka_krl"
    vendor = "KUKA"
    language = "KRL"
    description = "KUKA KR C4 / KSS 8: .src + .dat, the pendant's inline forms or plain KRL"
    suffixes = (".src", ".dat")
    styles = ("inline", "plain")
    default_max_moves_per_part = 1000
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
        files, main = KrlWriter(program, cell, options, solution, issues).files()
        return PostResult(self.name, files, main, issues, self.encoding, self.newline, solution)

    def import_(self, source, *, cell=None, main: str | None = None) -> ImportResult:
        from postprocessors.kuka_krl.reader import read_krl

        return read_krl(source, cell=cell, main=main)
