"""Reading URScript back into a Program: everything the writer produces plus common hand-written
forms: movej to joint lists or poses (the controller's IK: imported with its pose), movel/movep/movec
to literal poses, pose variables or `pose_trans(feature, pose)`, `get_inverse_kin(pose, qnear=q)`,
positional or keyword a/v/r, set_tcp/set_payload, the digital I/O functions, sleep, waits on an
input (`while not get_digital_in(n): sync() end`, with or without a timer), calls of the program's
functions.

Nothing is lost without a word: the blocks are matched first (a def without end, a stray end, an
else outside an if are errors at their line); values no controller holds (1e305 m, a pose of five
numbers) are errors at their line; every line that is not imported -- an if, a loop that is not a
wait, a thread, a function never called, a statement olp has no instruction for -- is a warning
with file:line that names it and the motion lines it holds (`olp import --strict` refuses them).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

from olp.cell.model import FLANGE, MAX_OFFSET, WORLD
from olp.errors import OlpError
from olp.geometry import Pose
from olp.post.api import ImportResult
from olp.post.blocks import Grammar, match
from olp.post.coverage import lines_text
from olp.post.importing import (
    CellMap, Log, MarkedComments, SourceFiles, flat_result, located, olp_name, real,
)
from olp.program.instructions import SourceLocation
from olp.program.targets import MAX_JOINT, CartesianTarget, JointTarget, PointRef
from olp.robot.configuration import Branch
from olp.postprocessors.ur_script.data import ExpressionError, Node, parse
from olp.postprocessors.ur_script.language import (
    RULES, WORLD_FEATURE, cell_names, signal_number,
)
from olp.postprocessors.ur_script.settings import SETTINGS

SUFFIXES = (".script", ".urscript")
GRAMMAR = Grammar(
    closers={"FILE": "EOF", "DEF": "END", "THREAD": "END", "IF": "END", "WHILE": "END"},
    middles={"ELIF": ("IF",), "ELSE": ("IF",)},
    places={"FILE": (None,), "DEF": ("FILE", "DEF"), "THREAD": ("FILE", "DEF")},
    no_statements=frozenset(), body="a def ... end",
)
MOTION = re.compile(r"^\s*(movej|movel|movep|movec|servoj|servoc|speedj|speedl|stopj|stopl)\s*\(")
_OPENER = re.compile(r"^(def|thread)\s+([A-Za-z_][A-Za-z0-9_]*)\s*\(\s*\)\s*:\s*$")
_HEADER = re.compile(r"^(def|thread|if|elif|while)\b.*:\s*$|^else\s*:\s*$")
_ASSIGN = re.compile(r"^(?:(global|local)\s+)?([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(?!=)(.+)$")
_WAIT = re.compile(r"^(not\s+)?(get_\w*digital_in)\s*\(\s*(\d{1,2})\s*\)(?:\s*==\s*(True|False))?"
                   r"(?:\s+and\s+([A-Za-z_]\w*)\s*<\s*(\S+))?$")
_MAX_DEPTH = 8
MAX_SPEED_JOINT = 100.0  # rad/s: beyond any robot axis
JOINT_TOL = math.radians(0.01)


def read_urscript(source, *, cell=None, main: str | None = None) -> ImportResult:
    files = SourceFiles(source, main, SUFFIXES)
    reader = _Reader(files, cell)
    reader.load(files.main)
    reader.run_entry()
    return reader.result()


@dataclass
class _Line:
    number: int
    text: str  # the statement without its comment
    comment: str | None  # the text after '#', if any
    word: str | None  # block word (DEF, IF, END ...) or None

    @property
    def motion(self) -> bool:
        return bool(MOTION.match(self.text))


@dataclass
class _Routine:
    name: str
    kind: str  # DEF, THREAD
    first: int  # index of the opener line
    last: int  # index of its END


@dataclass
class _Point:
    pose: Pose | None = None
    frame: str = WORLD
    joints: tuple[float, ...] | None = None  # a joint target
    hint: tuple[float, ...] | None = None  # the joints written with a pose (q_NAME, an annotation)
    where: SourceLocation | None = None
    controller_ik: bool = False
    near: bool = False  # hint is get_inverse_kin's qnear, not the solution


@dataclass
class _Value:
    node: Node | None
    where: SourceLocation
    why: str | None = None


@dataclass
class _State:
    tool: str = FLANGE
    tcp_where: SourceLocation | None = None
    q: np.ndarray | None = None  # the joints the robot is at (for solving poses without joints)
    previous_pose: bool = field(default=False)


class _Reader(MarkedComments):
    def __init__(self, files: SourceFiles, cell) -> None:
        self.files, self.cell = files, cell
        self.log = Log()
        self.map = CellMap(cell, RULES, self.log)
        self.world_name = WORLD_FEATURE
        if cell is not None:
            self.world_name = cell_names(cell)[1]
        self.robot = self.base = None
        if cell is not None and cell.robots:
            try:
                from olp.robot.library import load_robot

                placement = cell.robot(None)
                self.robot, self.base = load_robot(placement.model), placement.base
            except (KeyError, OlpError) as err:
                self.log.add("warning", "no_robot", f"joint solutions not computed: {err}", once="no_robot")
        self.vars: dict[str, _Value] = {}
        self.routines: dict[str, _Routine] = {}
        self.run_lines: set[int] = set()
        self.description: list[str] = []
        self.points: dict[str, _Point] = {}
        self.point_keys: dict[tuple, str] = {}
        self.moves: list = []
        self.spline: list | None = None
        self.state = _State()
        self.name = None
        self._placed = self.base is not None and self.base != self.base.identity()  # base poses in the world
        self._features: dict[str, tuple[_Value, str]] = {}  # a feature's value read and checked -> its frame
        self._branches: dict[int, tuple[_Point, object]] = {}  # id of a point -> (it, the branch of its joints)
        self.full_speed = float(SETTINGS["ptp_full_speed"])
        self.full_acc = float(SETTINGS["ptp_full_acceleration"])
        if self.robot is not None:
            self.full_speed = self.full_speed or float(np.min(self.robot.velocity_limits))
            self.full_acc = self.full_acc or float(np.min(self.robot.controller.acceleration
                                                          or self.robot.acceleration_limits))
        else:
            self.full_speed = self.full_speed or math.pi  # the UR e-Series' 180 deg/s
            self.full_acc = self.full_acc or 4 * math.pi  # robots/ur5e's estimate

    # -- structure --------------------------------------------------------------------------

    def load(self, name: str) -> None:
        display = self.display = self.files.display(name)
        text = self.files.read(name)
        if not text.strip():
            raise OlpError("the file is empty", file=display, line=1, hint="give a URScript program (def name(): ... end)")
        raw = text.split("\n")
        self.lines: list[_Line] = []
        for number, line in enumerate(raw, 1):
            code, comment = _split_comment(line, display, number)
            code = code.strip()
            if not code and comment is None:
                continue
            word = _word(code) if code else None
            if word == "?":
                raise OlpError(f"{code[:40]}: the first line of a block ends with ':'", file=display, line=number,
                               hint="write def name():, if condition:, elif condition:, else:, while condition:")
            self.lines.append(_Line(number, code, comment, word))
        code = [ln for ln in self.lines if ln.text]
        if not any(ln.word == "DEF" for ln in code):
            raise OlpError("no def in this file: is it a URScript program?", file=display,
                           line=code[0].number if code else 1, hint="a URScript program is def name(): ... end")
        words = [(0, "FILE")] + [(ln.number, ln.word) for ln in code] + [(len(raw) + 1, "EOF")]
        try:
            match(words, GRAMMAR, display)
        except OlpError as err:
            raise _unclosed_by_indentation(err, raw, display) from None
        self.motion_lines = [self._at(ln) for ln in self.lines if ln.text and ln.motion]
        # routines and the top level
        stack: list[tuple[int, _Line]] = []
        self.top: list[int] = []
        self.ends: dict[int, int] = {}
        for k, ln in enumerate(self.lines):
            if not ln.text:
                if not stack:
                    self.top.append(k)
                continue
            if ln.word in ("DEF", "THREAD", "IF", "WHILE"):
                if not stack:
                    self.top.append(k)
                stack.append((k, ln))
            elif ln.word == "END":
                first, opener = stack.pop()
                self.ends[first] = k
                if opener.word in ("DEF", "THREAD"):
                    m = _OPENER.match(opener.text)
                    if m is None:
                        raise located(f"not a {opener.word.lower()} header: {opener.text[:50]}", self._at(opener),
                                      hint="write def name(): with a name of letters, digits and _ (no parameters)")
                    known = self.routines.get(m.group(2))
                    if known is not None:
                        raise located(f"{m.group(2)} is defined twice (first at line "
                                      f"{self.lines[known.first].number})", self._at(opener),
                                      hint="function names are unique in a program: rename or remove one")
                    self.routines[m.group(2)] = _Routine(m.group(2), opener.word, first, k)
            elif not stack and ln.word is None:
                self.top.append(k)

    def _at(self, ln: _Line) -> SourceLocation:
        return SourceLocation(self.display, ln.number)

    def run_entry(self) -> None:
        defs = [self.routines[_OPENER.match(self.lines[k].text).group(2)] for k in self.top
                if self.lines[k].word == "DEF"]
        called = None
        for k in self.top:
            ln = self.lines[k]
            if ln.word is None and ln.text:
                m = re.fullmatch(r"([A-Za-z_]\w*)\s*\(\s*\)", ln.text)
                if m and m.group(1) in self.routines and called is None:
                    called = self.routines[m.group(1)]
                    continue
                self.log.skip("unmapped", f"not imported (a statement outside the program's def): {ln.text[:60]}",
                              self._at(ln), motions=[self._at(ln)] if ln.motion else ())
            elif ln.word is None and ln.comment is not None and not defs[0].first < k:
                self.description.append(_strip1(ln.comment))
        entry = called or defs[0]
        if called is None and len(defs) > 1:
            self.log.add("info", "entry", f"{len(defs)} functions at the top of the file and no call: importing "
                         f"the first, {entry.name}", self._at(self.lines[entry.first]))
        self.name = entry.name
        for k in self.top:  # top-level blocks that are not the program
            ln = self.lines[k]
            if ln.word in ("IF", "WHILE"):
                self._skip_block(k, "olp programs have no branches, loops or threads at the top of a file")
        self.run(entry, [], None)

    def run(self, routine: _Routine, stack: list[str], where) -> None:
        if routine.name in stack or len(stack) > _MAX_DEPTH:
            why = "it calls itself" if routine.name in stack else f"calls nested more than {_MAX_DEPTH} deep"
            self.log.skip("recursion", f"call of {routine.name} not followed: {why}", where)
            return
        self.run_lines.add(routine.first)
        stack = stack + [routine.name]
        k = routine.first + 1
        while k < routine.last:
            ln = self.lines[k]
            if not ln.text:
                self._comment(ln.comment or "", self._at(ln))
                k += 1
                continue
            if ln.word in ("DEF", "THREAD"):
                k = self.ends[k] + 1  # a nested function: run when called
                continue
            if ln.word == "WHILE":
                k = self._while(k)
                continue
            if ln.word == "IF":
                self._skip_block(k, "olp programs have no branches yet")
                k = self.ends[k] + 1
                continue
            timer = _ASSIGN.match(ln.text)
            if timer and k + 1 < routine.last and self.lines[k + 1].word == "WHILE" and \
                    timer.group(3).strip() in ("0", "0.0") and self._is_timed_wait(k + 1, timer.group(2)):
                k += 1  # the timer of the wait that follows
                continue
            self._statement(ln, stack)
            k += 1

    # -- what is not imported ---------------------------------------------------------------

    def _block_lines(self, k: int) -> tuple[list[SourceLocation], list[SourceLocation]]:
        last = self.ends[k]
        lines = [self._at(ln) for ln in self.lines[k:last + 1]]
        return lines, [w for w in lines if w in set(self.motion_lines)]

    def _skip_block(self, k: int, why: str) -> None:
        ln = self.lines[k]
        what = {"IF": "an if block", "WHILE": "a while loop", "THREAD": "a thread", "DEF": "a function"}[ln.word]
        self._skip_range(k, f"{what} not imported ({why})")

    def _skip_range(self, k: int, what: str) -> None:
        lines, motions = self._block_lines(k)
        if motions:
            count = len(motions)
            inside = f"its {count} motion line{'s are' if count > 1 else ' is'} skipped ({lines_text(motions)})"
        else:
            inside = "it holds no motion"
        first, last = self.lines[k].number, self.lines[self.ends[k]].number
        self.log.skip("not_imported", f"{what}; {inside}; lines {first}-{last} skipped", self._at(self.lines[k]),
                      lines, motions)

    def _uncalled(self) -> None:
        for r in self.routines.values():
            if r.first in self.run_lines:
                continue
            why = "olp has no threads" if r.kind == "THREAD" else f"it is never called from {self.name}"
            self._skip_range(r.first, f"{r.kind.lower()} {r.name}() is not imported ({why})")

    # -- statements -------------------------------------------------------------------------

    def _statement(self, ln: _Line, stack: list[str]) -> None:
        where = self._at(ln)
        m = _ASSIGN.match(ln.text)
        if m and not ln.motion:
            name, text = m.group(2), m.group(3).strip()
            try:
                node = parse(text)
                self._check_value(node, where)
                self.vars[name] = _Value(node, where)
            except ExpressionError as err:
                self.vars[name] = _Value(None, where, str(err))
            return
        try:
            node = parse(ln.text)
        except ExpressionError as err:
            self.log.skip("syntax", f"not imported: {ln.text[:50]} ({err})", where,
                          motions=[where] if ln.motion else ())
            return
        if node.kind != "call":
            self.log.skip("unmapped", f"not imported: {ln.text[:60]}", where)
            return
        function = node.value
        if function in ("movej", "movel", "movep", "movec"):
            return self._move(function, node, ln, where)
        if ln.motion:
            self.log.skip("unmapped", f"{function} is not imported (olp has no such motion)", where, motions=[where])
            return
        if function == "set_tcp":
            return self._set_tcp(node, where)
        if function in ("set_payload", "set_target_payload", "sync"):
            return  # the payload follows the tool; sync() only passes time
        if function == "sleep" and len(node.items) == 1 and not node.keywords:
            seconds = self._number(node.items[0], "sleep", where)
            if seconds is not None:
                self._emit("wait", dict(seconds=seconds), [], where)
            return
        io = signal_number(function, 0)
        if io is not None and io[0] == "out" and len(node.items) == 2:
            return self._set_output(function, node.items, where)
        if function in self.routines and not node.items and not node.keywords:
            routine = self.routines[function]
            if routine.kind == "DEF":
                return self.run(routine, stack, where)
        self.log.skip("unmapped", f"not imported: {ln.text[:60]}", where)

    def _set_output(self, function: str, items, where) -> None:
        index = self._number(items[0], "the output number", where)
        value = items[1]
        if index is None:
            return
        if index != int(index) or signal_number(function, int(index)) is None:
            self.log.skip("value", f"{function}({index:g}) is no output of a UR controller: the line is not imported",
                          where)
            return
        if value.kind != "bool":
            number = self._number(value, "the output value", where)
            if number not in (0.0, 1.0):
                if number is not None:
                    self.log.skip("value", f"a digital output is True or False, not {number:g}: not imported", where)
                return
            value = Node("bool", number == 1.0)
        _, olp_number = signal_number(function, int(index))
        signal = self.map.signal_number("out", olp_number, where) if olp_number else self._signal0("out", where)
        self._emit("set", dict(signal=signal, value=value.value), [], where)

    def _signal0(self, direction: str, where) -> str:
        """Signal number 0 (CellMap numbers from 1)."""
        if self.cell is not None:
            for s in self.cell.signals:
                if s.direction == direction and s.number == 0:
                    return s.name
            self.log.add("warning", "unknown", f"the cell has no {direction}put number 0; named {direction}0",
                         where, once=(direction, 0))
        return f"{direction}0"

    def _while(self, k: int) -> int:
        """A wait on an input (imported), or another loop (skipped). Returns the next line index."""
        ln, last = self.lines[k], self.ends[k]
        wait = self._wait_of(k)
        if wait is None:
            self._skip_block(k, "olp programs have no loops yet; a loop over sync() on one input is a wait")
            return last + 1
        function, index, value, timer, seconds = wait
        where = self._at(ln)
        io = signal_number(function, index)
        if io is None or io[0] != "in":
            self.log.skip("value", f"{function}({index}) is no input of a UR controller: not imported", where,
                          [self._at(x) for x in self.lines[k:last + 1]])
            return last + 1
        signal = self.map.signal_number("in", io[1], where) if io[1] else self._signal0("in", where)
        timeout = None
        if timer is not None:
            timeout = real(seconds, "the timeout", where)
            if timeout is None:
                self.log.skip("syntax", f"the timeout {seconds[:20]} is not a number: not imported", where,
                              [self._at(x) for x in self.lines[k:last + 1]])
                return last + 1
        self._emit("waitin", dict(signal=signal, value=value, timeout=timeout), [], where)
        return last + 1

    def _is_timed_wait(self, k: int, timer: str) -> bool:
        wait = self._wait_of(k)
        return wait is not None and wait[3] == timer

    def _wait_of(self, k: int):
        """(function, index, value, timer, seconds) of `while [not] get_..._digital_in(n) [and t < T]:`
        whose body is sync() (and the timer's increment)."""
        ln = self.lines[k]
        m = _WAIT.match(ln.text[len("while"):].rstrip()[:-1].strip())
        if m is None:
            return None
        body = [x.text for x in self.lines[k + 1:self.ends[k]] if x.text]
        timer = m.group(5)
        expected = ["sync()"] if timer is None else ["sync()", f"{timer} = {timer} + get_steptime()"]
        if [re.sub(r"\s+", " ", b) for b in body] != expected:
            return None
        negated, compare = bool(m.group(1)), m.group(4)
        # the loop runs while the condition holds: it waits for the opposite
        holds = (compare != "False") != negated
        return m.group(2), int(m.group(3)), not holds, timer, m.group(6)

    # -- moves --------------------------------------------------------------------------------

    def _move(self, function: str, node: Node, ln: _Line, where) -> None:
        count = 2 if function == "movec" else 1
        names = {"movej": ("a", "v", "t", "r"), "movel": ("a", "v", "t", "r"), "movep": ("a", "v", "r"),
                 "movec": ("a", "v", "r", "mode")}[function]
        if len(node.items) < count or len(node.items) > count + len(names):
            self.log.skip("syntax", f"{function} takes {count} target(s) and at most {len(names)} more values, "
                          f"not {len(node.items)}: the move is not imported", where, motions=[where])
            return
        args = dict(zip(names, node.items[count:]))
        for key, value in node.keywords:
            if key not in names or key in args:
                self.log.skip("syntax", f"{function} has no argument {key}= (or it is given twice): the move is not "
                              "imported", where, motions=[where])
                return
            args[key] = value
        values = {}
        for key, value in args.items():
            number = self._number(value, f"{key}=", where)
            if number is None:
                return
            if number < 0:
                self.log.skip("value", f"{key}={number:g} is negative: the move is not imported", where, motions=[where])
                return
            values[key] = number
        if values.get("t", 0) > 0:
            self.log.add("warning", "approximated", "t= (move time) is not imported; the speed v= is used", where,
                         once="time")
        if values.get("mode", 0) != 0:
            self.log.add("warning", "approximated", "movec mode=1 (orientation fixed to the arc) is imported as "
                         "mode=0 (interpolated)", where, once="mode")
        notes = _annotations(ln.comment)
        joint = function == "movej"
        targets = []
        for slot, item in enumerate(node.items[:count]):
            hint = notes.get("via_q" if count == 2 and slot == 0 else "q")
            target = self._target(item, where, joint, notes.get("at") if joint else None, hint)
            if target is None:
                return
            targets.append(target)
        zone = values.get("r")
        zone = None if zone is None else zone
        tool = self.state.tool
        if joint:
            v = values.get("v", 1.05)  # the URScript default (rad/s)
            fraction = v / self.full_speed
            if fraction > 1.0 + 1e-6:
                self.log.add("info", "clipped", f"movej at {v:g} rad/s is imported as PTP 100 %", where, once="clip")
            if fraction <= 0:
                self.log.skip("value", "movej with v=0 never moves: not imported", where, motions=[where])
                return
            acc = values.get("a")
            acc = None if acc is None else min(acc / self.full_acc, 1.0)
            if acc is not None and acc <= 0:
                self.log.skip("value", "movej with a=0 never moves: not imported", where, motions=[where])
                return
            fields = dict(speed=min(fraction, 1.0), tool=tool, zone=zone, acceleration=acc)
            self._add(("ptp", fields, targets, where, (where,)))
            return
        fields = dict(speed=values.get("v", 0.25), tool=tool, zone=zone, acceleration=values.get("a"))
        kind = "circ" if function == "movec" else "lin"
        if function == "movep" and self.spline is None:
            self.log.add("info", "approximated", "movep (constant tool speed) is imported as LIN", where, once="movep")
        self._add((kind, fields, targets, where, (where,)))

    def _add(self, move) -> None:
        if self.spline is not None and move[0] == "lin":
            self.spline.append(move)
        else:
            if self.spline is not None:
                self.log.add("warning", "syntax", "a move other than movep inside an 'olp spline' block ends it",
                             move[3])
                self._end_spline()
            self.moves.append(move)

    def _target(self, node: Node, where, joint: bool, at: Node | None, hint: Node | None):
        """A PointRef or a _Point for a move's target expression."""
        name = None
        if node.kind == "name":
            name = node.value
            value = self.vars.get(name)
            if value is None:
                self.log.skip("unknown_point", f"{name} is not set before this line: the move is not imported",
                              where, motions=[where])
                return None
            if value.node is None:
                self.log.skip("unknown_point", f"{name} (line {value.where.line}) holds {value.why}: the move is not "
                              "imported", where, motions=[where])
                return None
            node = value.node
        if node.kind == "call" and node.value == "get_inverse_kin" and joint:
            qnear = dict(node.keywords).get("qnear") or (node.items[1] if len(node.items) > 1 else None)
            if not node.items:
                self.log.skip("syntax", "get_inverse_kin needs a pose: the move is not imported", where, motions=[where])
                return None
            self.log.add("info", "uncertain", "get_inverse_kin(pose, qnear=q) is imported as the pose with the "
                         "joints of its solution nearest qnear", where, once="ik")
            return self._pose_point(node.items[0], where, qnear, name, controller_ik=True, near=True)
        if joint and name is not None and name.startswith("q_") and f"p_{name[2:]}" in self.vars:
            return self._pose_point(Node("name", f"p_{name[2:]}"), where, node, f"p_{name[2:]}")
        if joint and node.kind == "list":
            q = self._joints(node, where)
            if q is None:
                return None
            if at is not None:  # an inline Cartesian target: its pose in the annotation
                return self._pose_point(at, where, node, name, q_name=name)
            return self._joint_point(q, name, where)
        if joint:
            self.log.add("info", "uncertain", "movej to a pose: the controller chooses the joints (its own inverse "
                         "kinematics); imported as a Cartesian PTP", where, once="movej-pose")
        return self._pose_point(node, where, hint, name, controller_ik=joint)

    def _joint_point(self, q, name, where):
        if name is None:
            return _Point(joints=q, where=where)
        key = ("joint", name)
        if key not in self.point_keys:
            self.point_keys[key] = self._new_point(name[2:] if name.startswith("q_") and len(name) > 2 else name,
                                                   _Point(joints=q, where=self.vars[name].where))
        return PointRef(self.point_keys[key])

    def _pose_point(self, node: Node, where, hint: Node | None, name: str | None, controller_ik=False,
                    near=False, q_name=None):
        if node.kind == "name":
            name = node.value
            value = self.vars.get(name)
            if value is None or value.node is None:
                why = "is not set before this line" if value is None else f"(line {value.where.line}) holds {value.why}"
                self.log.skip("unknown_point", f"{name} {why}: the move is not imported", where, motions=[where])
                return None
            node = value.node
        feature = None
        if node.kind == "call" and node.value == "pose_trans":
            if len(node.items) != 2 or node.keywords:
                self.log.skip("syntax", "pose_trans takes two poses: the move is not imported", where, motions=[where])
                return None
            feature, node = node.items
            if feature.kind != "name":
                self.log.skip("unmapped", "a pose_trans whose first pose is not a feature variable is not imported",
                              where, motions=[where])
                return None
            if node.kind == "name":
                name = node.value
                value = self.vars.get(name)
                if value is None or value.node is None:
                    self.log.skip("unknown_point", f"{name} is not a pose set before this line: the move is not "
                                  "imported", where, motions=[where])
                    return None
                node = value.node
        if hint is None and name is not None and name.startswith("p_") and f"q_{name[2:]}" in self.vars:
            hint = Node("name", f"q_{name[2:]}")
        if node.kind != "pose":
            self.log.skip("unmapped", f"the target is not a pose (p[...]), a pose variable or pose_trans(feature, "
                          "pose): the move is not imported", where, motions=[where])
            return None
        pose = self._pose(node, where)
        frame, pose = self._in_frame(feature, pose, where)
        if frame is None:
            return None
        q = None
        if hint is not None:
            hnode = hint
            if hint.kind == "name":
                value = self.vars.get(hint.value)
                hnode = value.node if value is not None else None
            if hnode is None or hnode.kind != "list":
                self.log.skip("unknown_point", f"the joints of the point are not a list: the move is not imported",
                              where, motions=[where])
                return None
            q = self._joints(hnode, where)
            if q is None:
                return None
        point = _Point(pose=pose, frame=frame, hint=q, where=where, controller_ik=controller_ik, near=near)
        if name is None:
            return point
        key = ("pose", name, frame, q)
        if key not in self.point_keys:
            base = name[2:] if name.startswith("p_") and len(name) > 2 else name
            point.where = self.vars[name].where if name in self.vars else where
            self.point_keys[key] = self._new_point(base, point)
        return PointRef(self.point_keys[key])

    def _new_point(self, written: str, point: _Point) -> str:
        name = olp_name(written, "p")
        n = 2
        while name in self.points:
            name = f"{olp_name(written, 'p')[:60]}_{n}"
            n += 1
        self.points[name] = point
        return name

    def _in_frame(self, feature: Node | None, pose: Pose, where):
        """(frame, pose in it): a feature's name is the frame; plain poses are in the robot's base."""
        if feature is None:
            if self._placed:
                return WORLD, self.base @ pose
            return WORLD, pose
        name = feature.value
        value = self.vars.get(name)
        if value is None or value.node is None or value.node.kind != "pose":
            self.log.skip("unknown_point", f"the feature {name} is not a pose set before this line: the move is not "
                          "imported", where, motions=[where])
            return None, None
        known = self._features.get(name)
        if known is not None and known[0] is value:  # this value read and compared with the cell already
            return known[1], pose
        frame = self._feature_frame(name, value, where)
        self._features[name] = (value, frame)
        return frame, pose

    def _feature_frame(self, name: str, value: _Value, where) -> str:
        """The frame of a feature variable's value; a warning where it is not where the cell has it."""
        written = self._pose(value.node, value.where)
        frame = WORLD if name == self.world_name else self.map.named("frame", name, where)
        if self.cell is not None and self.base is not None and self.cell.has_frame(frame):
            expected = self.base.inv() @ self.cell.frame_pose(frame)
            dp, da = expected.distance(written)
            if dp > 1e-5 or da > math.radians(0.001):
                self.log.add("warning", "cell_data_differs", f"the feature {name} (line {value.where.line}) lies "
                             f"{dp * 1000:.3f} mm, {math.degrees(da):.3f} deg from the cell's frame {frame}: its "
                             "points are read in the cell's frame", where, once=("feature", name))
        return frame  # without a cell: the feature's name is the frame, 'world' the cell's world

    def _set_tcp(self, node: Node, where) -> None:
        if len(node.items) != 1:
            self.log.skip("syntax", "set_tcp takes one pose: not imported", where)
            return
        arg = node.items[0]
        name = arg.value if arg.kind == "name" else None
        if name is not None:
            value = self.vars.get(name)
            if value is None or value.node is None or value.node.kind != "pose":
                self.log.skip("unknown_data", f"{name} is not a pose set before this line: the TCP is not imported",
                              where)
                return
            arg = value.node
        if arg.kind != "pose":
            self.log.skip("unmapped", "set_tcp of an expression is not imported", where)
            return
        tcp = self._pose(arg, where)
        if name is None:
            if tcp.distance(Pose())[0] < 1e-9 and tcp.distance(Pose())[1] < 1e-9:
                self.state.tool = FLANGE
                return
            for t in (self.cell.tools if self.cell is not None else ()):
                dp, da = t.tcp.distance(tcp)
                if dp < 1e-5 and da < 1e-5:
                    self.state.tool = t.name
                    return
            what = "no tool of the cell" if self.cell is not None else "not named (no cell given)"
            self.log.add("warning", "unknown", f"a TCP written as a pose, {what}: the tool is named 'tcp'", where,
                         once="tcp")
            self.state.tool = "tcp"
            return
        tool = self.map.named("tool", name, where)
        if self.cell is not None and self.cell.has_tool(tool):
            dp, da = self.cell.tool(tool).tcp.distance(tcp)
            if dp > 1e-5 or da > math.radians(0.001):
                self.log.add("warning", "cell_data_differs", f"the TCP {name} lies {dp * 1000:.3f} mm, "
                             f"{math.degrees(da):.3f} deg from the cell's tool {tool}: the cell's is used", where,
                             once=("tcp", name))
        self.state.tool = tool

    # -- values -----------------------------------------------------------------------------

    def _check_value(self, node: Node, where) -> None:
        """Poses and joint lists assigned to a variable: checked as the controller would."""
        if node.kind == "pose":
            self._pose(node, where)

    def _pose(self, node: Node, where) -> Pose:
        if len(node.items) != 6:
            raise located(f"a pose is p[x, y, z, rx, ry, rz], this one has {len(node.items)} values", where)
        values = []
        for label_, item in zip(("x", "y", "z", "rx", "ry", "rz"), node.items):
            if item.kind != "num":
                raise located(f"{label_} of the pose is not a number", where)
            values.append(real(item.text, label_, where))
        distance = math.dist(values[:3], (0.0, 0.0, 0.0))
        if distance > MAX_OFFSET:
            raise located(f"the pose is {distance:g} m from its origin, more than {MAX_OFFSET:g} m: not a robot "
                          "position (URScript poses are in m)", where)
        angle = math.dist(values[3:], (0.0, 0.0, 0.0))
        if angle > 4 * math.pi:
            raise located(f"the rotation vector turns {math.degrees(angle):g} deg: not an orientation (rx, ry, rz "
                          "are an axis times an angle in rad)", where)
        return Pose.from_rotvec(values[:3], values[3:])

    def _joints(self, node: Node, where):
        dof = self.robot.dof if self.robot is not None else 6
        if len(node.items) != dof:
            raise located(f"joint positions are a list of {dof} values, this one has {len(node.items)}", where)
        q = []
        for k, item in enumerate(node.items, 1):
            if item.kind != "num":
                self.log.skip("syntax", f"joint {k} is not a number: the move is not imported", where, motions=[where])
                return None
            v = real(item.text, f"joint {k}", where)
            if abs(v) > MAX_JOINT:
                raise located(f"joint {k} is {v:g} rad ({math.degrees(v):g} deg), beyond +-720 deg: are the values "
                              "in degrees? URScript joint positions are in rad", where)
            q.append(v)
        return tuple(q)

    def _number(self, node: Node, what: str, where) -> float | None:
        if node.kind != "num":
            self.log.skip("syntax", f"{what} is not a number (expressions are not imported)", where,
                          motions=[where] if where in set(self.motion_lines) else ())
            return None
        return real(node.text, what, where)

    # -- the program ------------------------------------------------------------------------

    def result(self) -> ImportResult:
        self._uncalled()
        return flat_result(self, self.name, "\n".join(self.description))

    def _solve(self) -> None:
        """With a cell: Cartesian points without written joints get the solution nearest the joints the
        robot is at (as movel and the controller's IK do); written joints are checked against the pose.
        The flange poses, the TCP of the written joints and the joints' branches in one batch each."""
        if self.robot is None:
            return
        from olp.motion.resolve import TargetResolver

        resolver = TargetResolver.for_cell(self.cell, self.base)
        points = []  # (point, tool) of every Cartesian target, in program order
        for kind, fields, targets, where, _ in self.moves:
            for t in targets:
                p = self.points[t.name] if isinstance(t, PointRef) else t
                if p.joints is None and p.pose is not None:
                    tool = fields.get("tool", FLANGE)
                    points.append((p, tool if self.cell.has_tool(tool) else FLANGE))
        flanges = _flanges(resolver, [(p.frame if self.cell.has_frame(p.frame) else WORLD, p.pose, tool)
                                      for p, tool in points])
        written = [k for k, (p, _) in enumerate(points) if p.hint is not None and not p.near]
        reached = {}
        if written:
            hints = np.array([points[k][0].hint for k in written], dtype=float)
            reached = dict(zip(written, self.robot.fk_batch(hints)[:, :3, 3]))
        q = np.asarray(self.robot.home, dtype=float)
        k = 0
        for kind, fields, targets, where, _ in self.moves:
            for t in targets:
                p = self.points[t.name] if isinstance(t, PointRef) else t
                if p.joints is not None:
                    q = np.asarray(p.joints)
                    continue
                if p.pose is None:
                    continue
                flange, k = flanges[k], k + 1
                if p.hint is not None and not p.near:
                    tcp = reached.get(k - 1)
                    if tcp is None:  # joints the solution of an earlier visit gave
                        tcp = self.robot.fk(np.asarray(p.hint)).matrix[:3, 3]
                    gap = float(np.linalg.norm(tcp - flange[:3, 3]))
                    if gap > 1e-5:
                        self.log.add("warning", "cell_data_differs", f"the written joints put the TCP {gap * 1000:.3f} "
                                     "mm from the written pose (with the cell's tool and frame): movej goes to the "
                                     "joints, movel to the pose", p.where, once=("joints", id(p)))
                    q = np.asarray(p.hint)
                    continue
                result = self.robot.ik(Pose.from_matrix(flange), near=np.asarray(p.hint) if p.near else q)
                if result.solutions:
                    p.hint = tuple(float(v) for v in result.solutions[0])
                    q = np.asarray(p.hint)
                else:
                    self.log.add("warning", "reach", "the robot has no joint solution for this point", p.where)
        self._branch_all()

    def _branch_all(self) -> None:
        """The branch of every point's joints (made final by `_final`), in one batch."""
        found: dict[int, _Point] = {}
        for _, _, targets, _, _ in self.moves:
            for t in targets:
                if not isinstance(t, PointRef) and t.joints is None and t.hint is not None:
                    found[id(t)] = t
        for p in self.points.values():
            if p.joints is None and p.hint is not None:
                found[id(p)] = p
        if not found:
            return
        hints = [p.hint for p in found.values()]
        if any(len(h) != self.robot.dof for h in hints):
            return  # (_final says what is wrong, point by point)
        codes = self.robot.branch_codes(np.array(hints, dtype=float)).tolist()
        self._branches = {key: (p, Branch.of_code(code)) for (key, p), code in zip(found.items(), codes)}

    def _final(self, p: _Point):
        if p.joints is not None:
            return JointTarget(p.joints)
        branch = None
        if p.hint is not None and self.robot is not None:
            known = self._branches.get(id(p))
            branch = known[1] if known is not None and known[0] is p else self.robot.branch(np.asarray(p.hint))
        return CartesianTarget(p.pose, p.frame, branch, p.hint)


def _flanges(resolver, targets: list) -> np.ndarray:
    """resolver.flange of each (frame, pose, tool): one stacked product per frame and tool (numpy's
    matmul of each matrix, the numbers of one by one)."""
    out = np.zeros((len(targets), 4, 4))
    groups: dict[tuple[str, str], list[int]] = {}
    for k, (frame, _, tool) in enumerate(targets):
        groups.setdefault((frame, tool), []).append(k)
    for (frame, tool), rows in groups.items():
        poses = np.stack([targets[k][1].matrix for k in rows])
        out[rows] = resolver.frame_in_base(frame) @ poses @ resolver.tool_inverse(tool)
    return out


def _unclosed_by_indentation(err: OlpError, raw: list[str], display: str) -> OlpError:
    """The block matcher's error in URScript's words; for a block left open, the block whose `end`
    is missing by the indentation (every block's `end` closes the innermost one, so the matcher
    can only name the outermost)."""
    message = re.sub(r"the EOF at line \d+", "the end of the file", err.message)
    message = message.replace("FILE", "the file")
    hint = err.hint
    if "is not closed" in message:
        code = [(k, len(t) - len(t.lstrip()), t.strip()) for k, t in enumerate(raw, 1)
                if t.strip() and not t.strip().startswith("#")]
        for n, (line, indent, text) in enumerate(code):
            if _word(text) not in ("DEF", "THREAD", "IF", "WHILE"):
                continue
            after = next(((k, i, t) for k, i, t in code[n + 1:] if i <= indent), None)
            if after is None or not (after[1] == indent and (after[2] == "end" or
                                                            _word(after[2]) in ("ELIF", "ELSE"))):
                hint = (f"by the indentation, the {text.split()[0]} of line {line} has no end "
                        f"(every end closes the innermost open block)")
                break
    return OlpError(message, file=err.file, line=err.line, column=err.column, hint=hint)


def _split_comment(line: str, file: str, number: int) -> tuple[str, str | None]:
    """The code of a line and its comment ('#' outside a string)."""
    quote = None
    for k, ch in enumerate(line):
        if ord(ch) < 32 and ch != "\t" or ch == "\x7f":
            raise OlpError(f"control character U+{ord(ch):04X}", file=file, line=number, column=k + 1,
                           hint="remove it: URScript text has no control characters")
        if quote:
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch == "#":
            return line[:k], line[k + 1:]
    if quote:
        raise OlpError("a string is not closed", file=file, line=number, hint=f"add the closing {quote}")
    return line, None


def _word(code: str) -> str | None:
    first = re.match(r"[A-Za-z_]+", code)
    word = first.group().lower() if first else ""
    if word == "end" and code.strip() == "end":
        return "END"
    if word in ("def", "thread", "if", "elif", "while") and code.rstrip().endswith(":") or \
            word == "else" and re.fullmatch(r"else\s*:", code.strip()):
        return word.upper()
    if word in ("def", "thread", "if", "elif", "while", "else") and re.match(rf"{word}\b", code):
        return "?"
    return None


def _strip1(text: str) -> str:
    return text[1:] if text.startswith(" ") else text


def _annotations(comment: str | None) -> dict[str, Node]:
    """`# olp: at <pose>` / `# olp: q=[...]` / `via_q=[...] q=[...]` at the end of a move line."""
    if comment is None:
        return {}
    body = comment.strip()
    if not body.startswith("olp:"):
        return {}
    body = body[4:].strip()
    out = {}
    try:
        if body.startswith("at "):
            out["at"] = parse(body[3:])
            return out
        for key, value in re.findall(r"(via_q|q)=(\[[^\]]*\])", body):
            out[key] = parse(value)
    except ExpressionError:
        return {}
    return out
