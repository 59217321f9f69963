"""Regression-test your own cells and programs with pytest:

    from olp.testing import assert_program_ok

    def test_weld_program():
        assert_program_ok("cells/my_cell", "weld_part_a", max_cycle_time=12.0)

`assert_program_ok` plans and checks the program (reach, limits, singularities, joint speeds,
collisions, cycle time) and fails with the list of problems, each with its instruction,
file:line, the bodies involved and what to change.
"""

from __future__ import annotations

from pathlib import Path

PROGRAMS = "programs"


def assert_program_ok(cell, program, max_cycle_time: float | None = None, *, clearance: float = 0.002,
                      allow_warnings: bool = True):
    """Fail (AssertionError) unless the program checks clean. `cell`: a Cell or a cell folder /
    cell.xml; `program`: a Program, a program file or a program name in the cell's programs/.
    `max_cycle_time` in s, `clearance` in m. Returns the CheckReport."""
    from olp.sim.checks import CheckOptions, check_program

    cell, program = load_cell_and_program(cell, program)
    report = check_program(cell, program, CheckOptions(clearance=clearance, max_cycle_time=max_cycle_time))
    failed = report.errors + ([] if allow_warnings else report.warnings)
    if failed:
        raise AssertionError(failure_message(report, failed))
    return report


def failure_message(report, issues) -> str:
    lines = [report.summary()]
    for issue in issues:
        where = issue.source or "no source line"
        lines.append(f"  {where}: {issue.severity}: {issue.message}")
        if issue.bodies:
            pair = " and ".join(f"{b}/{l}" if l else b for b, l in zip(issue.bodies, issue.links or (None,) * 2))
            lines.append(f"      bodies: {pair}")
        hint = HINTS.get(issue.kind)
        if hint:
            lines.append(f"      what to do: {hint}")
    return "\n".join(lines)


HINTS = {
    "collision": "re-teach the move around the obstacle (add a via point, or a PTP instead of a LIN), "
    "or allow the pair in cell.xml (<allow_collision>) if the contact is intended",
    "clearance": "move the path away from the body, or check with a smaller clearance",
    "reach": "re-teach the point, or give it a configuration that reaches it (listed above)",
    "joint_limit": "re-teach the points so the axis stays inside its range (another wrist configuration?)",
    "joint_speed": "lower the programmed speed or the override",
    "joint_acceleration": "lower the programmed acceleration, or blend the corner",
    "planning": "fix the instruction as the message says; the rest of the program was not checked",
    "cycle_time": "speed up the moves (higher speeds, blending zones) or raise the limit",
    "singularity": "move the points away from the singular position (tilt the tool a few degrees)",
}


def load_cell_and_program(cell, program=None):
    """(Cell, Program or None) from objects or paths; bad files raise OlpError with file:line."""
    from olp.cell.io import cell_file, load_cell
    from olp.program.io import load_program

    if not hasattr(cell, "robots"):
        cell = load_cell(cell_file(cell))
    if program is not None and not hasattr(program, "instructions"):
        program = load_program(program_file(cell.folder, program), cell)
    return cell, program


def program_file(folder: Path | None, name) -> Path:
    """`name` itself if it is a file, else folder/programs/NAME(.xml)."""
    from olp.errors import OlpError

    given = Path(name)
    if given.is_file():
        return given
    if folder is not None:
        for candidate in (folder / PROGRAMS / given, folder / PROGRAMS / f"{name}.xml"):
            if candidate.is_file():
                return candidate
    known = sorted(p.stem for p in (folder / PROGRAMS).glob("*.xml")) if folder is not None else []
    raise OlpError(f"no program {str(name)!r} (no such file, and not in the cell's {PROGRAMS}/ folder)",
                   hint=f"programs in this cell: {', '.join(known) or 'none'}")
