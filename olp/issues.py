"""One kind of finding for all of olp: what planning worked around, what a check found, what an
export could not express, what an import left out. Collected in reports, never raised.

An `Issue` says how bad it is (`severity`), what it is about (`kind`, a short stable key for
scripts), in words for people (`message`) and where: the instruction (index from 0, shown as the
pendant's 'LIN #4'), the time on the trajectory (s), the source line (`olp.program.instructions.
SourceLocation`, or 'file:line' text), and for collisions the two bodies and their links.

Every kind olp itself reports is listed once, in snake_case, in `KINDS` (kind -> what it means),
grouped by where it arises: `PLANNING` (olp.motion: warnings on `Trajectory.warnings`, and the
`kind` of a `MotionError`, which a check report carries as `details["motion_kind"]`), `CHECKS`
(olp.sim: the kinds of `olp check` and its JSON report), `EXPORT` (post-processors' `check()`,
target solving, writing and the fidelity check) and `IMPORT` (reading controller text back). A
kind means the same wherever it appears: `reach` is a target without a joint solution in the
simulation, in an export and in an import alike. `Issue` refuses any other kind (ValueError).

Third-party post-processors may report kinds of their own: prefix them with the plugin's name
(its entry-point name in `olp.postprocessors`) and a dot, e.g. `acme.weld_schedule`; both parts
snake_case. Such kinds are not listed here, so scripts reading reports must expect dotted kinds
they do not know. Prefer a kind of `KINDS` when one fits (`not_expressible`, `approximated`, ...).
"""

from __future__ import annotations

import re
from dataclasses import KW_ONLY, dataclass, field
from typing import Any, Mapping

SEVERITIES = ("error", "warning", "info")

PLANNING = {
    "motion": "a move cannot be planned (a planning error of no more specific kind)",
    "no_ik_solution": "the planner finds no joint solution for a pose on the path",
    "configuration_change": "the arm has to change configuration (shoulder/elbow/wrist) along a path move",
    "configuration_differs": "a path move keeps its configuration and arrives in another one than the target was "
                             "taught with",
    "circle": "a circle cannot be planned (a CIRC error of no more specific kind)",
    "collinear_circle": "a CIRC's start, auxiliary and target point lie on one line (or two coincide)",
    "circle_too_small": "a CIRC's radius is too small to plan",
    "zero_length_move": "a move goes nowhere (its target is where the robot already is)",
    "speed_not_reachable": "the programmed speed is not reached within the robot's limits; the move runs slower",
    "zone_ignored": "a blending zone is not used: the move stops exactly at its target",
    "zone_shrunk": "a blending zone is made smaller so that it fits the moves it joins",
    "external_rule": "an external-axis rule of the program (follow the TCP, keep the seam flat) cannot be met at a "
                     "target, or its value is clamped to the axis' travel",
}
CHECKS = {
    "planning": "the program cannot be planned (error), or the planner worked around something (warning); "
                "details name the planner's kind",
    "reach": "a target has no joint solution (in its taught configuration, or at all)",
    "joint_limit": "a joint leaves its limits",
    "joint_limit_margin": "a joint comes within the margin of a limit",
    "singularity": "the arm passes, or a point lies, near a wrist, shoulder or elbow singularity",
    "joint_speed": "a joint moves faster than the robot allows",
    "joint_acceleration": "a joint accelerates harder than the robot allows",
    "collision": "two bodies touch",
    "clearance": "two bodies come closer than the required clearance",
    "cycle_time": "the program's cycle time (an error when longer than the required maximum)",
    "sampling": "the trajectory is sampled too sparsely for the collision check to be sure",
    "run_time": "a structured program cannot go on in the simulation (an unknown variable, a division by zero, "
                "a call of a missing routine, recursion)",
    "endless_loop": "a loop or a WAIT FOR of a structured program does not end in a scenario",
    "unset_input": "the program reads an input that the scenario does not set",
    "program_halt": "the program pauses (HALT) or ends (STOP) at a statement in the simulation",
    "program_message": "a message the program shows the operator",
    "active_data": "a move uses another tool or base than the one its program made active",
    "deadlock": "robots of one cell each wait at a WAIT FOR for a signal another of them would set only later",
    "signal_wait": "a WAIT FOR on an input wired to another robot is never released, or ends by its timeout",
}
EXPORT = {
    "vendor": "the cell's robot is programmed in another language than the post-processor writes",
    "not_expressible": "the controller language cannot say what the program does",
    "approximated": "written (or imported) as the nearest thing the other side can say",
    "converted": "written in another form that means the same (a joint target as a pose, points in one frame)",
    "uncertain_syntax": "written in a form not verified on a controller (a setting chooses another)",
    "plain": "written as plain text where the chosen style has an inline form",
    "orientation": "the controller orients the tool by its own rule, which may differ from the simulation",
    "speed": "a speed is written differently from how olp programs it, or the controller limits it",
    "clipped": "a value is limited to what the controller (or olp) allows",
    "timeout": "a wait with a timeout is written with the controller's own means, which behave differently",
    "signals": "the controller's I/O configuration must define the program's signals",
    "numbering": "a tool, frame or signal number does not exist on the controller",
    "inline_frame": "a tool or frame without a controller number is written into the program",
    "controller_data": "the program relies on data held by the controller (tool, base, robot position)",
    "tool_load": "a tool has no usable load data (mass, centre of gravity)",
    "simulation_only": "an instruction of the simulation only is written as a comment",
    "bco": "the first motion is not one the controller accepts for its block coincidence (BCO) run",
    "advance_stop": "the advance run stops after an approximated move: the zone is not blended",
    "hint_mismatch": "a target's joints_hint is not a solution of its pose; the nearest solution is used",
    "rounding": "rounded to the file's precision, a point has no solution in its configuration",
    "ambiguous_turn": "an axis sits where the KUKA turn bit T flips: the controller may read the other sign",
    "ambiguous_quadrant": "an axis sits where the ABB quadrant (cf) changes: the controller may read another one",
    "fidelity": "the written text, read back, does not land on the simulated solution",
    "renamed": "an identifier is written under another name (length, characters, reserved words, unique)",
    "point_copy": "a point is declared again under another name (it is used with another tool or frame)",
    "split": "the program is split into parts called from a main routine",
    "encoding": "characters outside the file's encoding are replaced (export), or the encoding a file is read in "
                "(import)",
}
IMPORT = {
    "no_cell": "no cell given: tools, frames and signals are named after their numbers",
    "no_robot": "no robot to solve with: joint solutions of the imported points are not computed",
    "unknown": "a tool, frame or signal number or name the cell does not have; a name is made up",
    "not_imported": "a block of controller text is not imported (its motion lines are skipped)",
    "unmapped": "a statement olp has no counterpart for is not imported",
    "syntax": "text that cannot be read is not imported",
    "value": "a value outside what olp allows is not imported",
    "unknown_point": "a move's point is not declared, or holds no values: the move is not imported",
    "unknown_data": "a move's speed, zone or other data is not declared: the move is not imported",
    "partial": "an incomplete point with nothing to complete it from is not imported",
    "relative": "a relative move with no previous point to start from is not imported",
    "uncertain": "imported by a rule that may differ from the controller's",
    "flags": "a point's configuration flags are invalid; the point is imported without them",
    "recursion": "a call is not followed (it recurses, or nests too deep)",
    "entry": "the expected entry routine is missing; another one is imported",
    "runtime_target": "a move's target is known only at run time (a point variable, an offset computed from "
                      "variables): imported as written and simulated through the program's run",
    "cell_data_differs": "a feature, TCP or point's joints written in the file disagree with the cell: the cell's "
                         "is used",
}
CALIBRATION = {
    "calibration_residual": "a measurement lies farther from the fit than a good touch would",
    "calibration_outlier": "a measurement is rejected as an outlier and left out of the fit",
    "calibration_redundancy": "too few measurements beyond the minimum: the residuals cannot show a bad one",
    "calibration_sensitivity": "the point set is short or narrow: a small touch error moves the result much",
}
GROUPS = {"planning": PLANNING, "checks": CHECKS, "export": EXPORT, "import": IMPORT, "calibration": CALIBRATION}
# Every kind olp reports, in one spelling: kind -> what it means.
KINDS: dict[str, str] = {kind: meaning for group in GROUPS.values() for kind, meaning in group.items()}
_PLUGIN_KIND = re.compile(r"[a-z][a-z0-9_]*\.[a-z][a-z0-9_]*")


def check_kind(kind) -> str:
    """`kind` if it is one of `KINDS` or a plugin's own 'plugin.kind'; else a ValueError naming the known kinds."""
    if kind in KINDS or (isinstance(kind, str) and _PLUGIN_KIND.fullmatch(kind)):
        return kind
    raise ValueError(f"unknown issue kind {kind!r}: olp's kinds are {', '.join(sorted(KINDS))}; a post-processor's "
                     "own kind is its plugin name, a dot and a snake_case name ('acme.some_kind')")


_NO_DETAILS = object()


@dataclass(frozen=True, init=False)
class Issue:
    severity: str
    kind: str
    message: str
    instruction: int | None = None
    _: KW_ONLY
    time: float | None = None
    source: Any = None  # SourceLocation, 'file:line' text, or None
    bodies: tuple[str, ...] = ()
    links: tuple[str | None, ...] = ()
    details: Mapping[str, Any] = field(default_factory=dict, compare=False)

    def __init__(self, severity: str, kind: str, message: str, instruction: int | None = None, *,
                 time: float | None = None, source: Any = None, bodies: tuple[str, ...] = (),
                 links: tuple[str | None, ...] = (), details: Mapping[str, Any] = _NO_DETAILS) -> None:
        """The dataclass's fields, checked (severity, kind); written straight into the instance's
        dict (an export builds thousands of issues: the frozen dataclass's own __init__ sets each
        field through object.__setattr__)."""
        if severity not in SEVERITIES:
            raise ValueError(f"severity must be one of {SEVERITIES}, not {severity!r}")
        if kind not in KINDS:
            check_kind(kind)
        fields = self.__dict__
        fields["severity"], fields["kind"], fields["message"] = severity, kind, message
        fields["instruction"] = instruction
        fields["time"], fields["source"], fields["bodies"], fields["links"] = time, source, bodies, links
        fields["details"] = {} if details is _NO_DETAILS else details

    @property
    def where(self) -> str:
        """'file:line', or '' when the issue has no source line."""
        return str(self.source) if self.source is not None else ""

    def __str__(self) -> str:
        """'prog.src:12: warning: ...', as compilers say it."""
        where = self.where
        return f"{where}: {self.severity}: {self.message}" if where else f"{self.severity}: {self.message}"

    def line(self) -> str:
        """'error  collision  deburr.xml:46  t=4.213 s  LIN #9: ...', a check report's row."""
        when = f"t={self.time:.3f} s" if self.time is not None else ""
        return f"{self.severity:<7} {self.kind:<18} {self.where or '-'}  {when}  {self.message}".rstrip()


def errors(issues) -> list[Issue]:
    return [i for i in issues if i.severity == "error"]
