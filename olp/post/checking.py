"""What the plugins' checks share: collecting Issues about a program's instructions, and the
per-move checks every language makes with its own limits and words.

    ctx = CheckContext(program, cell, options, issues)
    ctx.robot_fits(robot, "RAPID", "robtargets and jointtargets")
    ctx.each(_check)                                   # the plugin's per-instruction checks
    ctx.numbering(ins, i, tool_rule, frame_rule)       # tool and frame numbers the language selects
    ctx.circle_angle(ins, i, "MoveC")                  # no circle angle (KUKA CA)
    ctx.orientation(ins, i, "MoveL always interpolates the orientation; orientation {orientation} ...")
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from olp.cell.model import FLANGE, WORLD
from olp.post.api import Issue
from olp.program.instructions import Gripper, Lin, targets_of
from olp.program.targets import CartesianTarget, JointTarget
from olp.program.validate import label


@dataclass(frozen=True)
class NumberRule:
    """The controller numbers a language selects tools (or frames) by: `allows(number)` (None:
    the cell gives none) and `says(name, number)`, the error when it does not."""

    allows: Callable[[int | None], bool]
    says: Callable[[str, int | None], str]


class CheckContext:
    """The program being checked and the issues found so far; `once` keys report a thing once."""

    def __init__(self, program, cell, options, issues) -> None:
        self.program, self.cell, self.options, self.issues = program, cell, options, issues
        self.settings = options.settings
        self.seen: set = set()
        self._targets: dict[int, tuple] = {}
        self._numbers: dict[tuple[str, str], int | None] = {}
        self._judged: set = set()  # (id of the rule, name): numbering already judged (a verdict is said once)

    def add(self, severity, kind, message, index=None, once=None) -> None:
        if once is not None:
            if once in self.seen:
                return
            self.seen.add(once)
        source = None if index is None else getattr(self.program.instructions[index], "source", None)
        self.issues.append(Issue(severity, kind, message, index, source=source))

    def where(self, i) -> str:
        return label(self.program, i)

    def each(self, check: Callable) -> None:
        """`check(instruction, index, ctx)` for every instruction, in order (a singledispatch
        function's implementation looked up once per instruction type)."""
        dispatch = getattr(check, "dispatch", None)
        handlers: dict[type, Callable] = {}
        for i, ins in enumerate(self.program.instructions):
            if dispatch is None:
                check(ins, i, self)
                continue
            handler = handlers.get(type(ins))
            if handler is None:
                handler = handlers[type(ins)] = dispatch(type(ins))
            handler(ins, i, self)

    def targets(self, i: int) -> tuple:
        """The resolved targets of instruction `i` (looked up once)."""
        found = self._targets.get(i)
        if found is None:
            refs = targets_of(self.program.instructions[i])
            resolve = self.program.resolve  # Program.resolved_targets, without a generator per move
            found = self._targets[i] = (resolve(refs[0]),) if len(refs) == 1 else tuple([resolve(t) for t in refs])
        return found

    def number(self, kind: str, name: str) -> int | None:
        """The controller number the cell gives tool or frame `name` (kind 'tool' or 'frame')."""
        key = (kind, name)
        if key not in self._numbers:
            self._numbers[key] = (self.cell.tool(name) if kind == "tool" else self.cell.frame(name)).number
        return self._numbers[key]

    def robot_fits(self, robot, language: str, points: str) -> None:
        """The robot is programmed in `language` and has the 6 axes `points` (the language's point
        types) hold; another language is a warning (written anyway), other axes an error."""
        if robot.controller.language.upper() != language.upper():
            self.add("warning", "vendor", f"the cell's robot {robot.controller.display_name} is programmed in "
                     f"{robot.controller.language}, not {language}; writing {language} anyway")
        if robot.dof != 6:
            self.add("error", "not_expressible", f"{robot.name} has {robot.dof} axes; this post-processor writes "
                     f"6-axis {points}")

    # -- per-move checks ----------------------------------------------------------------------

    def numbering(self, ins, i: int, tool: NumberRule, frame: NumberRule) -> None:
        """The move's tool (unless the bare flange) and the frames of its Cartesian points have
        numbers the language can select; each one that has not is an error, said once (so each
        name is judged once)."""
        judged = self._judged  # keyed by the rule's id: a NumberRule's own hash is Python code
        if ins.tool != FLANGE and (id(tool), ins.tool) not in judged:
            judged.add((id(tool), ins.tool))
            number = self.number("tool", ins.tool)
            if not tool.allows(number):
                self.add("error", "numbering", f"{self.where(i)}: {tool.says(ins.tool, number)}", i,
                         once=("tool", ins.tool))
        for target in self.targets(i):
            if (isinstance(target, CartesianTarget) and target.frame != WORLD
                    and (id(frame), target.frame) not in judged):
                judged.add((id(frame), target.frame))
                number = self.number("frame", target.frame)
                if not frame.allows(number):
                    self.add("error", "numbering", f"{self.where(i)}: {frame.says(target.frame, number)}", i,
                             once=("frame", target.frame))

    def path_targets(self, ins, i, point_type: str, frame_rule: str) -> None:
        """A path move's points: joint targets are written as the Cartesian `point_type` the robot
        reaches there, and all points in the frame of the last one (`frame_rule` says how)."""
        if type(ins) is Lin and not isinstance(self.program.resolve(ins.target), JointTarget):
            return  # a LIN to a point: nothing to say (without keeping its targets)
        targets = self.targets(i)
        if len(targets) == 1 and not isinstance(targets[0], JointTarget):  # a LIN to a point: nothing to say
            return
        if any(isinstance(t, JointTarget) for t in targets):
            self.add("info", "converted", f"{self.where(i)}: a joint target on a path move is written as the "
                     f"{point_type} the robot reaches there", i)
        if len(targets) > 1 and len({t.frame for t in targets if isinstance(t, CartesianTarget)}) > 1:
            self.add("info", "converted", f"{self.where(i)}: its points lie in different frames; all are "
                     f"written in {frame_rule}", i)

    def circle_angle(self, ins, i: int, motion: str) -> None:
        """A CIRC with a circle angle, in a language whose arc (`motion`) ends at its end point."""
        if ins.angle is not None:
            self.add("error", "not_expressible", f"{self.where(i)}: {motion} has no circle angle (KUKA CA); the arc "
                     f"is written to its end point instead of sweeping {math.degrees(ins.angle):g} deg: end the "
                     "arc at a taught point", i)

    def orientation(self, ins, i: int, text: str, severity: str = "warning", kind: str = "not_expressible",
                    once=None) -> None:
        """A path move whose orientation is not 'slerp' (interpolated from start to end): `text`
        says what the language does instead, with {orientation} for the move's."""
        if ins.orientation != "slerp":
            self.add(severity, kind, f"{self.where(i)}: " + text.format(orientation=repr(ins.orientation)), i,
                     once=once)

    def zone_percent(self, ins, i: int, zones: str, written: str) -> None:
        """A PTP zone given as a percentage in a language of distance zones: written as that
        fraction of the setting ptp_zone_full; `zones` says what the language's zones are,
        `written` how the distance is written (with {} for it)."""
        if ins.zone_fraction is not None:
            full = float(self.settings["ptp_zone_full"])
            self.add("warning", "approximated", f"{self.where(i)}: {zones}, not percentages; "
                     f"{ins.zone_fraction * 100:g} % is written as {written.format(f'{ins.zone_fraction * full:g}')} "
                     "(setting ptp_zone_full)", i)

    def grippers(self, how: str) -> None:
        """GRIPPER instructions, which the language writes as comments; `how` says how to switch one."""
        grips = [i for i, ins in enumerate(self.program.instructions) if isinstance(ins, Gripper)]
        if grips:
            self.add("info", "simulation_only", f"{len(grips)} GRIPPER instruction(s) are written as comments: "
                     f"{how}", grips[0])
