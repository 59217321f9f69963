"""Writing a program as one URScript program: `def NAME():` ... `end`, 2-space indentation.

Choices (URScript manual, e-Series): a PTP is `movej` to the joint positions the simulation
solved (never a pose, so the controller's own inverse kinematics -- `get_inverse_kin` -- cannot
pick another configuration); LIN, CIRC and SPLINE are `movel`, `movec` and `movep` to poses, which
keep the configuration the arm is in. Points of a cell frame are written in that frame and composed
with the frame as a feature, `pose_trans(feature, pose)`: the program keeps its frames, and moving
a feature on the robot (a re-measured table) moves its points, as with PolyScope features. The
features and poses are in the robot's base frame; if the robot stands at the cell's origin, points
of the world frame are plain base poses, else they use the feature `world`.

A taught point is two globals, `p_NAME` (its pose in the base: `pose_trans(feature, p[...])` for a
point of a frame) and `q_NAME` (the joints the simulation reaches it with; the controller uses them for movej, the importer reads them as the point's joints_hint).
An inline target has no variable: what the move line does not say is an `# olp:` annotation at its
end (`at <pose>` after a movej, `q=[...]` after a path move), which the controller ignores.
Blend radii are checked against the moves around them: the controller refuses a blend that is
larger than half the move before or after it, so such a radius is written as that half.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import singledispatchmethod

import numpy as np

from olp.cell.model import FLANGE, WORLD
from olp.post.api import Issue
from olp.post.emit import emit_each
from olp.post.names import NameTable, sanitise
from olp.post.numbers import fixed
from olp.post.solve import Solution, TargetSolution
from olp.post.split import split_points
from olp.post.templates import Templates
from olp.program.instructions import MOVES, Circ, Comment, Gripper, Lin, Ptp, SetOutput, Spline, Wait, WaitInput
from olp.program.validate import label
from olp.postprocessors.ur_script import data
from olp.postprocessors.ur_script.language import CODEC, POINT_PREFIXES, RULES, cell_names, signal_functions
from olp.postprocessors.ur_script.templates import TEMPLATES

INDENT = "  "
TIMER = "olp_waited"  # the counter of a wait with a timeout


@dataclass
class _Variant:
    name: str
    value: tuple


class UrWriter:
    def __init__(self, program, cell, options, solution: Solution, issues: list[Issue]) -> None:
        self.program, self.cell, self.options = program, cell, options
        self.settings = options.settings
        self.templates = Templates(TEMPLATES, options.templates)
        self.solution = solution
        self.issues = issues
        self.robot = solution.robot
        self.base = solution.base
        # cell names first and in this order: the importer rebuilds the same table to map back
        self.names, self.world = cell_names(cell)
        self.names.reserve([TIMER])
        self.prog = self.names.name(program.name, "program")
        for point in program.points:
            self.names.name(point, "point", POINT_PREFIXES)
        self.full_speed = float(self.settings["ptp_full_speed"]) or float(np.min(self.robot.velocity_limits))
        self.full_acc = float(self.settings["ptp_full_acceleration"]) or float(
            np.min(self.robot.controller.acceleration or self.robot.acceleration_limits))
        self.qdec = int(self.settings["joint_decimals"])
        self.decls: list[str] = []
        self.declared: set = set()
        self.variants: dict[str, list[_Variant]] = {}
        self.blend_room = _blend_room(program, cell, solution)
        self._placed_at_origin = self.base == self.base.identity()
        self._features: dict[str, tuple[str, str]] = {}  # frame -> what a pose in it is wrapped in
        self._heads: dict[tuple, list[str]] = {}  # a move's (kind, acceleration, speed) -> its a= and v=
        self._args_text: dict[tuple, str] = {}  # a move's (kind, acceleration, speed, radius) -> its arguments
        self._at = solution._at  # (instruction, slot) -> its TargetSolution
        self._end_room = {i: room[-1] for i, room in self.blend_room.items() if -1 in room}  # at moves' ends
        dof = self.robot.dof
        simulated = [t for t in solution.items if t.joints_sim is not None and len(t.joints_sim) == dof]
        rows = np.array([t.joints_sim for t in simulated]).reshape(len(simulated), dof)
        # (instruction, slot) -> the simulated joints as written, all formatted at once
        self._joints_text = {(t.index, t.slot): text for t, text in zip(simulated, data.joints_rows(rows, self.qdec))}
        self.i = None
        self.tcp = None

    # -- the program ------------------------------------------------------------------------

    def files(self) -> tuple[dict[str, str], str]:
        parts = split_points(self.program.instructions, self.options.max_moves_per_part)
        body: list[str] = []
        procs: list[tuple[str, list[str]]] = []
        if len(parts) == 1:
            body = self._body(parts[0])
        else:
            base = sanitise(self.program.name, RULES, room=len(f"_{len(parts)}"))
            names = [self.names.name(f"{base}_{n}", "proc") for n in range(1, len(parts) + 1)]
            for name, part in zip(names, parts):
                self.tcp = None
                procs.append((name, self._body(part)))
            for name in names:
                body += self.templates.lines("call", name=name)
            self._issue("info", "split", f"{len(self.program.moves())} moves are split into {len(parts)} "
                        f"functions of at most {self.options.max_moves_per_part} moves, called from {self.prog}")
        self.i = None
        lines = []
        for text in self.program.description.splitlines():
            lines += self.templates.lines("description", text=text)
        lines.append(f"def {self.prog}():")
        inner = self.templates.lines("header", name=self.prog) + self.decls
        for name, lines_of in procs:
            inner += [f"def {name}():"] + _indented(lines_of) + ["end"]
        inner += body + self.templates.lines("footer", name=self.prog)
        lines += _indented(inner) + ["end"]
        self._report_renames()
        file = f"{self.prog}.script"
        return {file: "\n".join(lines) + "\n"}, file

    def _body(self, indices: range) -> list[str]:
        self.lines: list[str] = []
        emit_each(self, indices)
        return self.lines

    def add(self, template: str, note: str = "", **fields) -> None:
        self._put(template, note, fields)

    def _put(self, template: str, note: str, fields: dict) -> None:
        """add() with the fields as one dict."""
        text = self.templates.fill(template, fields)
        if not text:
            return
        if note:
            text += f"  # olp: {note}"
        if "\n" in text:
            self.lines.extend(text.split("\n"))
        else:
            self.lines.append(text)

    # -- instructions -----------------------------------------------------------------------

    @singledispatchmethod
    def emit(self, ins, i: int) -> None:
        raise TypeError(f"the URScript post-processor cannot write {type(ins).__name__}")

    @emit.register
    def _(self, ins: Ptp, i: int) -> None:
        item = self._at[(i, 0)]
        if ins.tool != self.tcp:
            self._set_tool(ins.tool)
        zone = ins.zone if ins.zone_fraction is None else ins.zone_fraction * float(self.settings["ptp_zone_full"])
        if zone is not None and zone > self._end_room.get(i, math.inf):
            zone = self._clipped(i, zone)
        key = ("ptp", ins.acceleration, ins.speed, zone)  # (equal values, equal text: made once)
        args = self._args_text.get(key)
        if args is None:
            head = ([] if ins.acceleration is None else [f"a={data.num(ins.acceleration * self.full_acc)}"]) \
                + [f"v={data.num(ins.speed * self.full_speed)}"]
            args = self._args_text[key] = ", ".join(head + self._radius(zone))
        target, note = self._joint_target(item)
        self._put("movej", note, {"target": target, "args": args})

    @emit.register
    def _(self, ins: Lin, i: int) -> None:
        item = self._at[(i, 0)]
        if ins.tool != self.tcp:
            self._set_tool(ins.tool)
        target, note = self._pose_target(item)
        self._put("movel", note, {"target": target, "args": self._path_text(ins, i, ins.zone)})

    @emit.register
    def _(self, ins: Circ, i: int) -> None:
        via, item = self._at[(i, 0)], self._at[(i, 1)]
        self._set_tool(ins.tool)
        via_text, via_note = self._pose_target(via)
        target, note = self._pose_target(item)
        notes = " ".join(n for n in (via_note.replace("q=", "via_q=", 1), note) if n)
        # (the arguments start with v=: joined with mode=0 as one list)
        self._put("movec", notes, {"via": via_text, "target": target,
                                   "args": self._path_text(ins, i, ins.zone) + ", mode=0"})

    @emit.register
    def _(self, ins: Spline, i: int) -> None:
        """movep segments through the points (constant tool speed), blended with small radii."""
        items = self.solution.of(i)
        self._set_tool(ins.tool)
        inner = float(self.settings["spline_blend"])
        self.add("spline_begin", count=len(items))
        room = self.blend_room.get(i, {})
        for k, item in enumerate(items):
            last = k == len(items) - 1
            zone = ins.zone if last else min(inner, room.get(k, math.inf))
            target, note = self._pose_target(item)
            args = self._path_args(ins, i, zone, slot=k, check=last)
            self.add("movep", note, target=target, args=", ".join(args))
        self.add("spline_end")

    @emit.register
    def _(self, ins: SetOutput, i: int) -> None:
        function, index = self._signal(ins.signal, "out")
        self.add("set_output", function=function, index=index, value="True" if ins.value else "False")

    @emit.register
    def _(self, ins: Wait, i: int) -> None:
        self.add("wait", seconds=data.num(ins.seconds))

    @emit.register
    def _(self, ins: WaitInput, i: int) -> None:
        function, index = self._signal(ins.signal, "in")
        read = f"{function}({index})"
        condition = f"not {read}" if ins.value else read
        if ins.timeout is None:
            self.add("wait_input", function=function, index=index, condition=condition)
        else:
            self.add("wait_input_timeout", function=function, index=index, condition=condition, timer=TIMER,
                     seconds=data.num(ins.timeout))

    @emit.register
    def _(self, ins: Gripper, i: int) -> None:
        part = "" if ins.part is None else f" part={ins.part}"
        self.add("gripper", action=ins.action.upper(), tool=ins.tool, part=part)

    @emit.register
    def _(self, ins: Comment, i: int) -> None:
        for line in ins.text.split("\n"):
            self.add("comment", text=line)

    # -- motion arguments -------------------------------------------------------------------

    def _path_args(self, ins, i: int, zone, slot: int = -1, check: bool = True) -> list[str]:
        key = ("path", ins.acceleration, ins.speed)  # (equal values, equal text: made once)
        head = self._heads.get(key)
        if head is None:
            head = self._heads[key] = ([] if ins.acceleration is None else [f"a={data.num(ins.acceleration)}"]) \
                + [f"v={data.num(ins.speed)}"]
        return head + (self._blend(i, zone) if check else self._radius(zone))

    def _path_text(self, ins, i: int, zone) -> str:
        """", ".join(_path_args(ins, i, zone)): the text kept per acceleration, speed and written
        radius (equal values, equal text), the radius checked at each move."""
        if zone is not None and zone > self._end_room.get(i, math.inf):
            zone = self._clipped(i, zone)
        key = ("path", ins.acceleration, ins.speed, zone)
        text = self._args_text.get(key)
        if text is None:
            text = self._args_text[key] = ", ".join(self._path_args(ins, i, zone, check=False))
        return text

    def _blend(self, i: int, zone) -> list[str]:
        """r= for a blend, at most half the shorter of the moves before and after (the controller
        refuses larger ones): a larger zone is written as that half, with a warning."""
        if zone is None:
            return []
        if zone > self._end_room.get(i, math.inf):
            zone = self._clipped(i, zone)
        return self._radius(zone)

    def _clipped(self, i: int, zone: float) -> float:
        """The radius written for a zone larger than the room at the end of move `i`, with a warning."""
        room = self._end_room[i]
        written = math.floor(room * 1e6) / 1e6
        self._issue("warning", "clipped", f"{label(self.program, i)}: a blend radius of {zone * 1000:g} mm is "
                    f"more than half the move before or after it ({room * 2000:.3f} mm); the controller refuses "
                    f"it, so r={written:g} m is written: shorten the zone")
        return written

    @staticmethod
    def _radius(zone) -> list[str]:
        return [] if zone is None else [f"r={data.num(zone)}"]

    # -- targets ----------------------------------------------------------------------------

    def _joint_target(self, item: TargetSolution) -> tuple[str, str]:
        """movej's target: joint positions (a list or q_NAME) and, for an inline Cartesian target,
        the pose it stands for as an annotation."""
        if item.joints_sim is None:  # unreachable: reported by the solver; the controller's IK decides
            return self._pose_target(item)[0], ""
        q = self._joints(item)
        if not item.cartesian:
            if item.point is None:
                return q, ""
            return self._variable(item, (q,), ("q",))[0], ""
        pose = self._in_feature(data.pose_text(item.text), item.frame)
        if item.point is None:
            return q, f"at {pose}"
        return self._variable(item, (pose, q), ("p", "q"))[1], ""

    def _pose_target(self, item: TargetSolution) -> tuple[str, str]:
        """A path move's target: the pose in its feature, and the joints as annotation if inline."""
        wrap = self._features.get(item.frame)
        pose = self._in_feature(data.pose_text(item.text), item.frame) if wrap is None else \
            f"{wrap[0]}p[{', '.join(item.text)}]{wrap[1]}"  # (data.pose_text in its feature)
        q = None if item.joints_sim is None else self._joints_text.get((item.index, item.slot)) or self._joints(item)
        if item.point is None:
            return pose, "" if q is None else f"q={q}"
        value = (pose, q) if q is not None else (pose,)
        return self._variable(item, value, ("p", "q") if q is not None else ("p",))[0], ""

    def _joints(self, item: TargetSolution) -> str:
        """The simulated joints of `item` as a list [q1, ..., q6] (rad)."""
        text = self._joints_text.get((item.index, item.slot))
        return data.joints(item.joints_sim, self.qdec) if text is None else text

    def _variable(self, item: TargetSolution, value: tuple, kinds: tuple[str, ...]) -> tuple[str, ...]:
        """The globals of a taught point (declared on first use): (p_NAME, q_NAME) or (q_NAME,)."""
        variants = self.variants.setdefault(item.point, [])
        base = None
        for v in variants:
            if v.value == value:
                base = v.name
        if base is None:
            if variants:
                base = self.names.name(f"{item.point}_{len(variants) + 1}", "point", POINT_PREFIXES)
                self._issue("info", "point_copy", f"{label(self.program, self.i)}: point {item.point!r} is declared "
                            f"again as {base!r}: this move reaches it with other joints or in another frame")
            else:
                base = self.names.name(item.point, "point", POINT_PREFIXES)
            variants.append(_Variant(base, value))
            for kind, text in zip(kinds, value):
                self.decls.append(f"global {kind}_{base} = {text}")
        return tuple(f"{kind}_{base}" for kind in kinds)

    def _in_feature(self, pose: str, frame: str) -> str:
        wrap = self._features.get(frame)
        if wrap is None:
            wrap = self._features[frame] = ("", "") if frame == WORLD and self._placed_at_origin else \
                (f"pose_trans({self._feature(frame)}, ", ")")
        return wrap[0] + pose + wrap[1]

    def _feature(self, frame: str) -> str:
        name = self.world if frame == WORLD else self.names.name(frame, "frame")
        if ("feature", name) not in self.declared:
            self.declared.add(("feature", name))
            pose = self.base.inv() @ self.cell.frame_pose(frame)
            self.decls.append(f"global {name} = {data.pose_of(pose)}")
        return name

    # -- tool, signals ------------------------------------------------------------------------

    def _set_tool(self, tool: str) -> None:
        if tool == self.tcp:
            return
        self.tcp = tool
        if tool == FLANGE:
            self.add("set_tcp", tcp=data.pose_of(None))
            self.add("set_payload", mass="0", cog="[0, 0, 0]")
            return
        name = self.names.name(tool, "tool")
        t = self.cell.tool(tool)
        if ("tool", name) not in self.declared:
            self.declared.add(("tool", name))
            self.decls.append(f"global {name} = {data.pose_of(t.tcp)}")
        self.add("set_tcp", tcp=name)
        self.add("set_payload", mass=data.num(t.mass), cog="[" + ", ".join(data.num(v) for v in t.cog) + "]")

    def _signal(self, signal: str, direction: str) -> tuple[str, str]:
        number = self.cell.signal(signal).number
        found = signal_functions(number, direction)
        if found is None:  # reported by check(): written as the standard I/O of that number
            return f"{'set' if direction == 'out' else 'get'}_digital_{direction}", str(number)
        return found[0], str(found[1])

    # -- helpers ----------------------------------------------------------------------------

    def _report_renames(self) -> None:
        kinds = {"point": self.program.points, "tool": {t.name for t in self.cell.tools},
                 "frame": {f.name for f in self.cell.frames}, "program": {self.program.name}}
        for kind, original, written in self.names.renamed():
            if original in kinds.get(kind, ()):
                self._issue("info", "renamed", f"{kind} {original!r} is written as {written!r} (URScript names: "
                            "letters, digits and _, unique, no reserved words or URScript functions)")

    def _issue(self, severity: str, kind: str, message: str) -> None:
        self.issues.append(Issue(severity, kind, message, self.i))


def _indented(lines: list[str]) -> list[str]:
    return [INDENT + line if line else line for line in lines]


def _blend_room(program, cell, solution: Solution) -> dict[int, dict[int, float]]:
    """instruction index -> {slot: the largest blend radius the controller accepts there} (slot -1:
    the move's end; a spline's inner points by their slot): half the shorter of the TCP paths that
    meet at the point (chords; an arc by its two chords)."""
    instructions = program.instructions
    placed = [t for t in solution.items if t.pose is not None or t.joints_sim is not None]  # the points with a TCP
    positions = _tcp_positions(program, cell, solution, placed)
    steps = np.diff(positions, axis=0)
    # the root of each step's dot product, as np.linalg.norm of one vector takes it
    lengths = [math.inf] + np.sqrt((steps[:, 0] * steps[:, 0] + steps[:, 1] * steps[:, 1])
                                   + steps[:, 2] * steps[:, 2]).tolist()
    ends: list[list] = []  # [index, slot, path to it]
    kinds: dict[type, int] = {}  # instruction type -> 1 a CIRC, 2 a SPLINE, 0 another
    via = False  # the last end is a CIRC's via point: its chord joins the next
    for item, length in zip(placed, lengths):
        index = item.index
        ins = instructions[index]
        kind = kinds.get(type(ins))
        if kind is None:
            kind = kinds[type(ins)] = 1 if isinstance(ins, Circ) else 2 if isinstance(ins, Spline) else 0
        if kind == 1 and item.slot == 0:
            ends.append([index, -2, length])
            via = True
            continue
        if via:
            length += ends.pop()[2]
            via = False
        ends.append([index, item.slot if kind == 2 and item.slot < len(ins.targets) - 1 else -1, length])
    room: dict[int, dict[int, float]] = {}
    after = [end[2] for end in ends[1:]] + [math.inf]
    for (index, slot, length), next_length in zip(ends, after):
        half = 0.5 * (length if length < next_length else next_length)  # (min of the two, the first of equals)
        at = room.get(index)
        if at is None:
            room[index] = {slot: half}
        else:
            at[slot] = half
    return room


def _tcp_positions(program, cell, solution: Solution, items: list[TargetSolution]) -> np.ndarray:
    """(N, 3) the TCP of each item in world: a Cartesian point's frame pose applied to its position
    (R x + p, without composing the orientations; the points of one frame in one stacked product,
    numpy's matmul of each row as for one), a joint target's by forward kinematics."""
    out = np.zeros((len(items), 3))
    frames: dict[str, tuple[list[int], list]] = {}  # frame -> its items' rows and positions
    for k, item in enumerate(items):
        pose = item.pose
        if pose is not None:
            group = frames.get(item.frame)
            if group is None:
                group = frames[item.frame] = ([], [])
            group[0].append(k)
            group[1].append(pose.position)
        else:
            tool = cell.tool(program.instructions[item.index].tool).tcp
            out[k] = (solution.base @ solution.robot.fk(item.joints_sim) @ tool).position
    for frame, (rows, local) in frames.items():
        pose = cell.frame_pose(frame)
        out[rows] = np.matmul(pose.rotation[None], np.array(local, dtype=float)[:, :, None])[:, :, 0] + pose.p
    return out


__all__ = ["UrWriter", "MOVES"]
