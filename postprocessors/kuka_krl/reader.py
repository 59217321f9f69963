"""Reading KRL back into a Program: everything the exporter writes (inline forms and plain
statements) plus common hand-written forms: PTP {A1 ..} and {X ..} literals, PTP_REL/LIN_REL,
BAS(#VEL_PTP, ..), SIGNAL declarations, PULSE, SPTP/SLIN/SCIRC, SPLINE blocks, calls of other
modules in the same folder. What it cannot map becomes an Issue with file:line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace

import numpy as np

from olp.cell.model import FLANGE, WORLD
from olp.errors import OlpError
from olp.geometry import Pose
from olp.post.api import ImportResult
from olp.post.importing import CellMap, FlagSolver, Log, SourceFiles, branch_of, olp_name
from olp.post.kinematics import ANY
from olp.program.instructions import (
    Circ, Comment, Gripper, Lin, Ptp, SetOutput, SourceLocation, Spline, Wait, WaitInput,
)
from olp.program.program import Program
from olp.program.targets import CartesianTarget, JointTarget, PointRef
from olp.robot.configuration import branch_from_kuka_status
from postprocessors.kuka_krl.data import AggregateError, parse_aggregate, scalar
from postprocessors.kuka_krl.language import RULES

ORIENTATIONS = {"#VAR": "slerp", "#CONSTANT": "constant", "#JOINT": "joint"}
CP_ACCELERATION_MAX = 2.3  # m/s^2 for ACC 100 %, as the exporter's default setting
MAX_DEPTH = 8

_DECL = re.compile(r"^(?:DECL\s+)?(?:GLOBAL\s+)?(?:CONST\s+)?(\w+)\s+(\w+)\s*=\s*(.+)$", re.I)
_SIGNAL = re.compile(r"^(?:GLOBAL\s+)?SIGNAL\s+(\w+)\s+\$(IN|OUT)\[(\d+)\]\s*$", re.I)
_GRIPPER = re.compile(r"^GRIPPER\s+(CLOSE|OPEN)\s+tool=(\w+)(?:\s+part=(\w+))?", re.I)
_MOVE = re.compile(r"^(PTP|LIN|CIRC|SPTP|SLIN|SCIRC)(_REL)?\b\s*(.*)$", re.I)
_APPROX = ("C_PTP", "C_DIS", "C_VEL", "C_ORI", "C_SPL")
_SKIP = re.compile(r"^(?:(GLOBAL\s+)?INTERRUPT\b|BAS\s*\(\s*#INITMOV|\$BWDSTART|\$H_POS|\$ADVANCE|\$LOAD\b|"
                   r"\$VEL\.ORI|\$ACC\.ORI|\$TIMER\[|\$TIMER_STOP\[|EXT\b|DECL\b|CONTINUE\b)", re.I)
_IN = re.compile(r"^(NOT\s+)?\$IN\[(\d+)\](?:\s*==\s*(TRUE|FALSE))?$", re.I)
_TIMER = re.compile(r"^\(?\s*\$TIMER\[(\d+)\]\s*(>=|>)\s*([\d.]+)\s*\)?$", re.I)


def read_krl(source, *, cell=None, main: str | None = None) -> ImportResult:
    files = SourceFiles(source, main, (".src",))
    if not files.main.lower().endswith(".src"):
        dat = files.main
        src = files.find(dat[:-4] + ".src") if dat.lower().endswith(".dat") else None
        if src is None:
            raise OlpError("give the .src file of the program", file=files.display(files.main))
        files.main = src
    reader = _Reader(files, cell)
    reader.module(files.main, depth=0)
    return reader.result()


@dataclass
class _State:
    tool: str = FLANGE
    base: str = WORLD
    ptp_vel: float = 100.0  # %
    ptp_acc: float = 100.0  # %
    cp_vel: float = 0.25  # m/s
    cp_acc: float | None = None  # m/s^2, None = default
    cdis: float = 0.0  # mm
    cptp: float = 50.0  # %
    ori: str = "slerp"
    circ_path: bool = False
    axes: dict = field(default_factory=dict)  # per-axis $VEL_AXIS / $ACC_AXIS


@dataclass
class _Point:
    """A parsed target before its joints are solved."""

    pose: Pose | None = None
    frame: str = WORLD
    joints: tuple[float, ...] | None = None  # rad, joint targets
    s: int | None = None
    t: int | None = None
    ticket: int | None = None
    where: SourceLocation | None = None


class _Reader:
    def __init__(self, files: SourceFiles, cell) -> None:
        self.files, self.cell = files, cell
        self.log = Log()
        self.map = CellMap(cell, RULES, self.log)
        self.solver = FlagSolver(cell, None, self.log)
        self.robot = self.solver.robot
        self.state = _State()
        self.points: dict[str, _Point] = {}  # olp name -> point
        self.point_keys: dict[tuple[str, str], str] = {}  # (module, declared name) -> olp name
        self.moves: list = []  # (kind, fields, [targets]) with targets PointRef or _Point
        self.name = None
        self.description: list[str] = []
        self.last: _Point | None = None
        self.visiting: list[str] = []

    # -- files ------------------------------------------------------------------------------

    def module(self, src_name: str, depth: int) -> None:
        if depth > MAX_DEPTH or src_name.lower() in self.visiting:
            self.log.add("warning", "recursion", f"{src_name} calls itself; not followed")
            return
        self.visiting.append(src_name.lower())
        dat_name = self.files.find(src_name[:-4] + ".dat")
        self.data = self._read_dat(dat_name) if dat_name else {}
        self.module_name = src_name
        lines = self.files.read(src_name).split("\n")
        self.inline_names = any("FDAT_ACT" in line.upper() or "%CMOVE" in line.upper() for line in lines)
        self._statements(src_name, lines, depth)
        self.visiting.pop()

    def _read_dat(self, name: str) -> dict:
        decls: dict[str, tuple[str, object, SourceLocation]] = {}
        for n, raw in enumerate(self.files.read(name).split("\n"), 1):
            line = _code(raw).strip()
            if not line or line.startswith("&") or re.match(r"^(DEFDAT|ENDDAT|EXT)\b", line, re.I):
                continue
            where = SourceLocation(self.files.display(name), n)
            m = _SIGNAL.match(line)
            if m:
                decls[m.group(1).upper()] = ("SIGNAL", (m.group(2).lower(), int(m.group(3))), where)
                continue
            m = _DECL.match(line)
            if not m:
                continue
            kind, var, value = m.group(1).upper(), m.group(2), m.group(3).strip()
            try:
                parsed = parse_aggregate(value) if value.startswith("{") else scalar(value)
            except (AggregateError, ValueError) as err:
                self.log.add("warning", "syntax", f"{var}: {err}", where)
                continue
            decls[var.upper()] = (kind, parsed, where, var)
        return decls

    # -- statements -------------------------------------------------------------------------

    def _statements(self, file: str, lines: list[str], depth: int) -> None:
        folds = 0
        started = False
        skip_if = 0  # IF blocks being skipped (nesting)
        after_timeout = False
        spline = None
        display = self.files.display(file)
        for n, raw in enumerate(lines, 1):
            where = SourceLocation(display, n)
            stripped = raw.strip()
            if not stripped:
                continue
            if stripped.startswith(";"):
                upper = stripped.upper()
                if upper.startswith(";FOLD"):
                    folds += 1
                    started = True
                elif upper.startswith(";ENDFOLD"):
                    folds = max(0, folds - 1)
                elif folds == 0 and spline is None and skip_if == 0:
                    self._comment(stripped[1:], where, started, depth)
                continue
            line = _code(raw).strip()
            upper = line.upper()
            if skip_if:
                if re.match(r"^IF\b", upper):
                    skip_if += 1
                elif upper == "ENDIF":
                    skip_if -= 1
                continue
            if upper.startswith("&") or not line:
                continue
            m = re.match(r"^(?:GLOBAL\s+)?DEF\s+(\w+)\s*\(", line, re.I)
            if m:
                self.name = self.name or m.group(1)
                continue
            if upper == "END":
                break
            if not re.match(r"^(GLOBAL\s+)?INTERRUPT|^BAS\s*\(\s*#INITMOV", upper):
                started = True
            if spline is not None:
                spline = self._spline_line(spline, line, upper, where)
                continue
            if re.match(r"^IF\b", upper):
                if not after_timeout:
                    self.log.add("warning", "unmapped", "IF blocks are not imported (the block is skipped)", where)
                skip_if, after_timeout = 1, False
                continue
            if re.match(r"^SPLINE\b", upper):
                spline = {"targets": [], "where": where}
                continue
            outcome = self._statement(line, upper, where, depth)
            if outcome != "skip":
                after_timeout = outcome == "timeout"

    def _comment(self, text: str, where, started: bool, depth: int) -> None:
        text = text[1:] if text.startswith(" ") else text
        m = _GRIPPER.match(text)
        if m:
            action = m.group(1).lower()
            self.moves.append(("gripper", dict(action=action, tool=m.group(2), part=m.group(3)), [], where))
        elif not started and depth == 0:
            self.description.append(text)
        else:
            self.moves.append(("comment", dict(text=text), [], where))

    def _statement(self, line: str, upper: str, where, depth: int):
        if _SKIP.match(line):
            return "skip"
        m = _MOVE.match(line)
        if m:
            return self._move(m.group(1).upper(), bool(m.group(2)), m.group(3), where)
        m = re.match(r"^(PDAT_ACT|LDAT_ACT|FDAT_ACT)\s*=\s*(\w+)$", line, re.I)
        if m:
            return self._dat_act(m.group(1).upper(), m.group(2), where)
        m = re.match(r"^BAS\s*\(\s*#(\w+)\s*,\s*([^)]*)\)$", line, re.I)
        if m:
            return self._bas(m.group(1).upper(), m.group(2), where)
        m = re.match(r"^\$(VEL_AXIS|ACC_AXIS)\[(\d+)\]\s*=\s*(.+)$", line, re.I)
        if m:
            value = self._number(m.group(3), where)
            if value is not None:
                self.state.axes[(m.group(1).upper(), int(m.group(2)))] = value
                self._axes_changed(m.group(1).upper(), where)
            return None
        m = re.match(r"^\$(VEL\.CP|ACC\.CP|APO\.CDIS|APO\.CPTP|APO\.CVEL|APO\.CORI)\s*=\s*(.+)$", line, re.I)
        if m:
            return self._system(m.group(1).upper(), m.group(2), where)
        m = re.match(r"^\$(ORI_TYPE|CIRC_TYPE)\s*=\s*(#\w+)$", line, re.I)
        if m:
            if m.group(1).upper() == "ORI_TYPE":
                self.state.ori = ORIENTATIONS.get(m.group(2).upper(), "slerp")
            else:
                self.state.circ_path = m.group(2).upper() == "#PATH"
            return None
        m = re.match(r"^\$(TOOL|BASE)\s*=\s*(.+)$", line, re.I)
        if m:
            return self._frame_assignment(m.group(1).upper(), m.group(2).strip(), where)
        m = re.match(r"^(\$OUT\[(\d+)\]|(\w+))\s*=\s*(TRUE|FALSE)$", line, re.I)
        if m:
            return self._output(m.group(2), m.group(3), m.group(4).upper() == "TRUE", where)
        m = re.match(r"^PULSE\s*\(\s*\$OUT\[(\d+)\]\s*,\s*(TRUE|FALSE)\s*,\s*([^)]+)\)$", line, re.I)
        if m:
            return self._pulse(int(m.group(1)), m.group(2).upper() == "TRUE", m.group(3), where)
        m = re.match(r"^WAIT\s+SEC\s+(.+)$", line, re.I)
        if m:
            seconds = self._number(m.group(1), where)
            if seconds is not None:
                self.moves.append(("wait", dict(seconds=seconds), [], where))
            return None
        m = re.match(r"^WAIT\s+FOR\s+(.+)$", line, re.I)
        if m:
            return self._wait_for(m.group(1), where)
        m = re.match(r"^(\w+)\s*\(\s*\)$", line)
        if m:
            return self._call(m.group(1), where, depth)
        if upper in ("ENDIF", "HALT"):
            self.log.add("warning", "unmapped", f"{upper} is not imported", where)
            return None
        self.log.add("warning", "unmapped", f"not imported: {line[:60]}", where)
        return None

    # -- motion -----------------------------------------------------------------------------

    def _move(self, kind: str, relative: bool, rest: str, where) -> None:
        rest, with_clause = _split_with(rest)
        if with_clause:
            self._with(kind, with_clause, where)
        targets_text, approx, angle = _motion_arguments(rest)
        count = 2 if kind in ("CIRC", "SCIRC") else 1
        if len(targets_text) != count:
            self.log.add("warning", "syntax", f"{kind} needs {count} target(s): {rest[:50]}", where)
            return None
        targets = []
        for text in targets_text:
            target = self._relative(kind, text, where) if relative else self._target(text, where)
            if target is None:
                return None
            targets.append(target)
        self.last = self._point_of(targets[-1])
        st = self.state
        zone = None
        if approx:
            if "C_VEL" in approx or "C_ORI" in approx:
                self.log.add("warning", "approximated", f"{approx[0]} is imported as a distance zone "
                             f"($APO.CDIS = {st.cdis:g} mm)", where, once="c_vel")
            zone = st.cdis / 1000.0
        if kind in ("PTP", "SPTP"):
            self._check_axes(where)
            fields = dict(speed=st.ptp_vel / 100.0, acceleration=None if st.ptp_acc >= 100.0 else st.ptp_acc / 100.0,
                          tool=st.tool)
            if "C_PTP" in approx:
                fields["zone_fraction"] = st.cptp / 100.0
            else:
                fields["zone"] = zone
            self.moves.append(("ptp", fields, targets, where))
        else:
            fields = dict(speed=st.cp_vel, acceleration=st.cp_acc, zone=zone, tool=st.tool,
                          orientation=st.ori)
            if kind in ("CIRC", "SCIRC"):
                if angle is not None:
                    fields["angle"] = math.radians(angle)
                self.moves.append(("circ", fields, targets, where))
            else:
                self.moves.append(("lin", fields, targets, where))
        return None

    def _spline_line(self, spline: dict, line: str, upper: str, where):
        m = re.match(r"^ENDSPLINE\b\s*(.*)$", line, re.I)
        if m:
            st = self.state
            zone = st.cdis / 1000.0 if "C_SPL" in m.group(1).upper() else None
            if len(spline["targets"]) >= 2:
                fields = dict(speed=st.cp_vel, acceleration=st.cp_acc, zone=zone, tool=st.tool, orientation=st.ori)
                self.moves.append(("spline", fields, spline["targets"], spline["where"]))
            else:
                self.log.add("warning", "syntax", "a spline needs at least 2 points", spline["where"])
            return None
        m = re.match(r"^(SPL|SLIN|SCIRC)\s+(.*)$", line, re.I)
        if not m:
            self.log.add("warning", "unmapped", f"not imported inside SPLINE: {line[:60]}", where)
            return spline
        rest, _ = _split_with(m.group(2))
        targets, _, _ = _motion_arguments(rest)
        if m.group(1).upper() != "SPL":
            self.log.add("info", "approximated", f"{m.group(1).upper()} segments in a SPLINE block are imported "
                         "as spline points", where, once="spline-segments")
        for text in targets:
            target = self._target(text, where)
            if target is not None:
                spline["targets"].append(target)
                self.last = self._point_of(target)
        return spline

    def _point_of(self, target) -> _Point:
        return self.points[target.name] if isinstance(target, PointRef) else target

    def _with(self, kind: str, clause: str, where) -> None:
        m = re.search(r"SVEL_CP\s*\(\s*([\d.]+)|\$VEL\.CP\s*=\s*([\d.]+)", clause, re.I)
        if m:
            self.state.cp_vel = float(m.group(1) or m.group(2))
        m = re.search(r"SVEL_JOINT\s*\(\s*([\d.]+)", clause, re.I)
        if m:
            self.state.ptp_vel = float(m.group(1))
        self.log.add("info", "approximated", "of the WITH clauses of spline motions only the speed is imported",
                     where, once="with")

    def _target(self, text: str, where):
        """A PointRef to a declared point, or an inline _Point from a literal."""
        text = text.strip()
        if text.startswith("{"):
            try:
                values = parse_aggregate(text)
            except AggregateError as err:
                self.log.add("warning", "syntax", str(err), where)
                return None
            return self._literal(values, where)
        key = (self.module_name.lower(), text.upper())
        if key in self.point_keys:
            return PointRef(self.point_keys[key])
        decl = self.data.get(text.upper())
        if decl is None or decl[0] not in ("E6POS", "POS", "FRAME", "E6AXIS", "AXIS"):
            self.log.add("warning", "unknown-point", f"{text} is not declared as a point in the .dat "
                         "(a global point?); the move is not imported", where)
            return None
        point = self._literal(decl[1], decl[2], partial=False)
        if point is None:
            return None
        name = decl[3]
        if name[:1].upper() == "X" and len(name) > 1 and (
                self.inline_names or self.data.get("F" + name[1:].upper(), ("",))[0] == "FDAT"):
            name = name[1:]  # the pendant's XP1 is point P1
        name = self._unique_point_name(olp_name(name, "P"), point)
        self.points[name] = point
        self.point_keys[key] = name
        return PointRef(name)

    def _unique_point_name(self, name: str, point: _Point) -> str:
        base, n = name, 1
        while name in self.points:
            old = self.points[name]
            if old.pose == point.pose and old.joints == point.joints and old.frame == point.frame:
                return name
            n += 1
            name = f"{base}_{n}"
        return name

    def _literal(self, values: dict, where, partial: bool = True) -> _Point | None:
        axes = [k for k in values if re.fullmatch(r"A[1-6]", k)]
        cart = [k for k in values if k in ("X", "Y", "Z", "A", "B", "C")]
        if axes and not cart:
            previous = self.last.joints if self.last is not None and self.last.joints is not None else None
            degrees = []
            for a in range(1, 7):
                if f"A{a}" in values:
                    degrees.append(float(values[f"A{a}"]))
                elif partial and previous is not None:
                    degrees.append(self._to_deg(previous)[a - 1])
                else:
                    self.log.add("warning", "partial", f"A{a} is missing and there is no previous axis point",
                                 where)
                    return None
            return _Point(joints=self._from_deg(degrees), where=where)
        if not cart:
            self.log.add("warning", "syntax", "neither axis values (A1..A6) nor a pose (X..C)", where)
            return None
        frame = self.state.base
        if len(cart) < 6:
            last = self.last
            if not partial or last is None or last.pose is None or last.frame != frame:
                self.log.add("warning", "partial", "an incomplete pose with no previous pose in the same base "
                             "to complete it", where)
                return None
            filled = dict(zip("XYZABC", last.pose.to_kuka_abc()))
            filled.update({k: values[k] for k in cart})
            values = {**values, **filled}
        try:
            pose = Pose.from_kuka_abc(*(float(values[k]) for k in "XYZABC"))
        except (TypeError, ValueError) as err:
            self.log.add("warning", "syntax", f"not a pose: {err}", where)
            return None
        s = int(values["S"]) if isinstance(values.get("S"), (int, float)) else None
        t = int(values["T"]) if isinstance(values.get("T"), (int, float)) else None
        return _Point(pose=pose, frame=frame, s=s, t=t, where=where)

    def _relative(self, kind: str, text: str, where):
        try:
            values = parse_aggregate(text.split("#")[0].strip())
        except AggregateError as err:
            self.log.add("warning", "syntax", str(err), where)
            return None
        last = self.last
        if any(re.fullmatch(r"A[1-6]", k) for k in values):
            if last is None or last.joints is None:
                self.log.add("warning", "relative", f"{kind}_REL needs a previous axis point", where)
                return None
            degrees = [d + float(values.get(f"A{a}", 0.0)) for a, d in enumerate(self._to_deg(last.joints), 1)]
            return _Point(joints=self._from_deg(degrees), where=where)
        if last is None or last.pose is None:
            self.log.add("warning", "relative", f"{kind}_REL needs a previous Cartesian point", where)
            return None
        d = Pose.from_kuka_abc(*(float(values.get(k, 0.0)) for k in "XYZABC"))
        if "#TOOL" in text.upper():
            pose = last.pose @ d
        else:  # base coordinates: translate in the base, rotate about the base axes
            pose = Pose(np.add(last.pose.position, d.position), (d @ Pose((0, 0, 0), last.pose.quaternion)).quaternion)
            if any(values.get(k) for k in "ABC"):
                self.log.add("info", "uncertain", f"{kind}_REL rotations are applied about the base axes", where,
                             once="rel-rot")
        return _Point(pose=pose, frame=last.frame, where=where)

    def _to_deg(self, joints) -> list[float]:
        if self.robot is not None:
            return [float(v) for v in self.robot.to_controller_deg(joints)]
        return [math.degrees(v) for v in joints]

    def _from_deg(self, degrees) -> tuple[float, ...]:
        if self.robot is not None:
            return tuple(float(v) for v in self.robot.from_controller_deg(degrees))
        return tuple(math.radians(v) for v in degrees)

    # -- state ------------------------------------------------------------------------------

    def _dat_act(self, which: str, name: str, where) -> None:
        decl = self.data.get(name.upper())
        if decl is None or not isinstance(decl[1], dict):
            self.log.add("warning", "unknown-data", f"{which}={name}: {name} is not declared in the .dat", where)
            return None
        values = decl[1]
        if which == "FDAT_ACT":
            self.state.tool = self.map.tool_number(int(values.get("TOOL_NO", 0)), where)
            self.state.base = self.map.frame_number(int(values.get("BASE_NO", 0)), where)
        else:
            setattr(self, "_pdat" if which == "PDAT_ACT" else "_ldat", values)
        return None

    def _bas(self, command: str, argument: str, where) -> None:
        value = self._number(argument, where)
        if value is None:
            return None
        st = self.state
        if command in ("PTP_PARAMS", "VEL_PTP", "ACC_PTP"):
            st.axes.clear()
        if command == "PTP_PARAMS":
            st.ptp_vel = value
            pdat = getattr(self, "_pdat", {})
            st.ptp_acc = float(pdat.get("ACC", 100.0))
            if str(pdat.get("APO_MODE", "#CDIS")).upper() == "#CPTP":
                st.cptp = float(pdat.get("APO_DIST", st.cptp))
            else:
                st.cdis = float(pdat.get("APO_DIST", st.cdis))
        elif command == "CP_PARAMS":
            st.cp_vel = value
            ldat = getattr(self, "_ldat", {})
            acc = float(ldat.get("ACC", 100.0))
            st.cp_acc = None if acc >= 100.0 else acc / 100.0 * CP_ACCELERATION_MAX
            st.cdis = float(ldat.get("APO_DIST", st.cdis))
            st.ori = ORIENTATIONS.get(str(ldat.get("ORI_TYP", "#VAR")).upper(), "slerp")
            st.circ_path = str(ldat.get("CIRC_TYP", "#BASE")).upper() == "#PATH"
        elif command == "VEL_PTP":
            st.ptp_vel = value
        elif command == "ACC_PTP":
            st.ptp_acc = value
        elif command == "VEL_CP":
            st.cp_vel = value
        elif command == "ACC_CP":
            st.cp_acc = None if value >= 100.0 else value / 100.0 * CP_ACCELERATION_MAX
        elif command == "TOOL":
            st.tool = self.map.tool_number(int(value), where)
        elif command == "BASE":
            st.base = self.map.frame_number(int(value), where)
        else:
            self.log.add("warning", "unmapped", f"BAS(#{command}) is not imported", where)
        return None

    def _axes_changed(self, which: str, where) -> None:
        values = [v for (w, _), v in self.state.axes.items() if w == which]
        if values:
            setattr(self.state, "ptp_vel" if which == "VEL_AXIS" else "ptp_acc", min(values))

    def _check_axes(self, where) -> None:
        for which in ("VEL_AXIS", "ACC_AXIS"):
            if len({v for (w, _), v in self.state.axes.items() if w == which}) > 1:
                self.log.add("warning", "approximated", f"${which} differs between axes; the slowest is used",
                             where, once=which)

    def _system(self, name: str, text: str, where) -> None:
        value = self._number(text, where)
        if value is None:
            return None
        st = self.state
        if name == "VEL.CP":
            st.cp_vel = value
        elif name == "ACC.CP":
            st.cp_acc = None if math.isclose(value, CP_ACCELERATION_MAX) else value
        elif name == "APO.CDIS":
            st.cdis = value
        elif name == "APO.CPTP":
            st.cptp = value
        else:
            self.log.add("info", "unmapped", f"${name} is not imported (C_VEL/C_ORI become distance zones)", where,
                         once=name)
        return None

    def _frame_assignment(self, which: str, value: str, where) -> None:
        upper = value.upper().replace(" ", "")
        m = re.fullmatch(r"(TOOL_DATA|BASE_DATA)\[(\d+)\]", upper)
        if upper == "$NULLFRAME":
            name = FLANGE if which == "TOOL" else WORLD
        elif m:
            number = int(m.group(2))
            name = self.map.tool_number(number, where) if which == "TOOL" else self.map.frame_number(number, where)
        elif value.startswith("{"):
            name = self._match_frame(which, value, where)
        else:
            self.log.add("warning", "unmapped", f"${which} = {value[:40]} is not imported", where)
            return None
        if name is not None:
            if which == "TOOL":
                self.state.tool = name
            else:
                self.state.base = name
        return None

    def _match_frame(self, which: str, text: str, where) -> str | None:
        try:
            values = parse_aggregate(text)
            pose = Pose.from_kuka_abc(*(float(values.get(k, 0.0)) for k in "XYZABC"))
        except (AggregateError, TypeError, ValueError) as err:
            self.log.add("warning", "syntax", str(err), where)
            return None
        if self.cell is not None:
            if which == "TOOL":
                candidates = [(t.name, t.tcp) for t in self.cell.tools]
            else:
                candidates = [(f.name, self.cell.frame_pose(f.name)) for f in self.cell.frames] + [(WORLD, Pose())]
            for name, known in candidates:
                dp, da = known.distance(pose)
                if dp < 1e-5 and da < 1e-5:
                    return name
        self.log.add("warning", "unknown", f"${which} frame {text[:50]} matches no {which.lower()} of the cell; "
                     f"kept as {'tool0' if which == 'TOOL' else 'world'}", where)
        return FLANGE if which == "TOOL" else WORLD

    # -- logic ------------------------------------------------------------------------------

    def _output(self, number, name, value: bool, where) -> None:
        if number is not None:
            signal = self.map.signal_number("out", int(number), where)
        else:
            decl = self.data.get(name.upper())
            if decl is None or decl[0] != "SIGNAL" or decl[1][0] != "out":
                self.log.add("warning", "unmapped", f"{name} = ... is not imported (not an output signal)", where)
                return None
            signal = self.map.signal_number("out", decl[1][1], where)
        self.moves.append(("set", dict(signal=signal, value=value), [], where))
        return None

    def _pulse(self, number: int, value: bool, duration: str, where) -> None:
        seconds = self._number(duration, where)
        if seconds is None:
            return None
        signal = self.map.signal_number("out", number, where)
        self.log.add("info", "approximated", "PULSE is imported as OUT, WAIT, OUT (PULSE does not stop the "
                     "program)", where, once="pulse")
        self.moves.append(("set", dict(signal=signal, value=value), [], where))
        self.moves.append(("wait", dict(seconds=seconds), [], where))
        self.moves.append(("set", dict(signal=signal, value=not value), [], where))
        return None

    def _wait_for(self, condition: str, where):
        text = condition.strip()
        timeout = None
        parts = re.split(r"\s+OR\s+", _unwrap(text), flags=re.I)
        if len(parts) == 2:
            m = _TIMER.match(parts[1].strip())
            if m:
                timeout = float(m.group(3)) / 1000.0
                text = parts[0]
        text = _unwrap(text.strip())
        negate = False
        m = re.match(r"^NOT\s+(.+)$", text, re.I)
        if m:
            negate, text = True, _unwrap(m.group(1).strip())
        m = _IN.match(text)
        if m:
            number, value = int(m.group(2)), not (m.group(1) or (m.group(3) or "").upper() == "FALSE")
            signal = self.map.signal_number("in", number, where)
        else:
            m = re.match(r"^(\w+)(?:\s*==\s*(TRUE|FALSE))?$", text, re.I)
            decl = self.data.get(m.group(1).upper()) if m else None
            if decl is None or decl[0] != "SIGNAL" or decl[1][0] != "in":
                self.log.add("warning", "unmapped", f"WAIT FOR {condition[:50]} is not imported", where)
                return None
            value = (m.group(2) or "TRUE").upper() == "TRUE"
            signal = self.map.signal_number("in", decl[1][1], where)
        if negate:
            value = not value
        self.moves.append(("waitin", dict(signal=signal, value=value, timeout=timeout), [], where))
        return "timeout" if timeout is not None else None

    def _call(self, name: str, where, depth: int) -> None:
        found = self.files.find(f"{name}.src")
        if found is None:
            self.log.add("warning", "unmapped", f"call of {name}( ) is not imported ({name}.src not found)", where)
            return None
        saved = (self.data, self.module_name, self.inline_names)
        self.module(found, depth + 1)
        self.data, self.module_name, self.inline_names = saved
        return None

    def _number(self, text: str, where) -> float | None:
        try:
            return float(text.strip())
        except ValueError:
            self.log.add("warning", "syntax", f"not a number: {text.strip()[:30]} (expressions are not imported)",
                         where)
            return None

    # -- the program ------------------------------------------------------------------------

    def result(self) -> ImportResult:
        self._solve_flags()
        points = {name: self._final(p) for name, p in self.points.items()}
        program = Program(olp_name(self.name or "imported"), description="\n".join(self.description),
                          robot=self.cell.robots[0].name if self.cell is not None and len(self.cell.robots) == 1
                          else None, points=points)
        program.source = self.files.display(self.files.main)
        for kind, fields, targets, where in self.moves:
            try:
                program.instructions.append(_instruction(kind, fields, [
                    t if isinstance(t, PointRef) else self._final(t) for t in targets], where))
            except (ValueError, TypeError) as err:
                self.log.add("warning", "value", f"not imported: {err}", where)
        return ImportResult(program, self.log.issues)

    def _solve_flags(self) -> None:
        for kind, fields, targets, where in self.moves:
            for t in targets:
                p = self.points[t.name] if isinstance(t, PointRef) else t
                if p.pose is not None and p.s is not None and p.ticket is None:
                    sign = None if p.t is None else [-1 if p.t >> a & 1 else 1 for a in range(6)]
                    branch = (p.s & 1) * 4 + (0 if p.s & 2 else 2) + (1 if p.s & 4 else 0)
                    p.ticket = self.solver.add(p.pose, p.frame, fields.get("tool", FLANGE), branch, sign, None,
                                               p.where)
        self._solved = self.solver.results()

    def _final(self, p: _Point):
        if p.joints is not None:
            return JointTarget(p.joints)
        branch = None if p.s is None else branch_from_kuka_status(p.s)
        hint = None
        if p.ticket is not None and self._solved[p.ticket] is not None:
            q, code = self._solved[p.ticket]
            hint, branch = tuple(float(v) for v in q), branch_of(code) or branch
        return CartesianTarget(p.pose, p.frame, branch, hint)


def _instruction(kind: str, fields: dict, targets: list, where):
    if kind == "ptp":
        return Ptp(targets[0], source=where, **fields)
    if kind == "lin":
        return Lin(targets[0], source=where, **fields)
    if kind == "circ":
        return Circ(targets[0], targets[1], source=where, **fields)
    if kind == "spline":
        return Spline(tuple(targets), source=where, **fields)
    if kind == "set":
        return SetOutput(source=where, **fields)
    if kind == "wait":
        return Wait(source=where, **fields)
    if kind == "waitin":
        return WaitInput(source=where, **fields)
    if kind == "gripper":
        return Gripper(source=where, **fields)
    return Comment(source=where, **fields)


def _code(line: str) -> str:
    """The line without its ; comment (a ';' inside "..." is text)."""
    if ";" not in line:
        return line
    quoted = False
    for i, ch in enumerate(line):
        if ch == '"':
            quoted = not quoted
        elif ch == ";" and not quoted:
            return line[:i]
    return line


def _unwrap(text: str) -> str:
    text = text.strip()
    while text.startswith("(") and text.endswith(")") and _balanced(text[1:-1]):
        text = text[1:-1].strip()
    return text


def _balanced(text: str) -> bool:
    depth = 0
    for ch in text:
        depth += ch == "("
        depth -= ch == ")"
        if depth < 0:
            return False
    return depth == 0


def _split_with(rest: str) -> tuple[str, str]:
    m = re.search(r"\bWITH\b", rest, re.I)
    if not m:
        return rest, ""
    clause = rest[m.end():]
    tail = re.search(r"\b(C_SPL|C_DIS|C_PTP|C_VEL|C_ORI)\b\s*$", clause, re.I)
    return rest[: m.start()] + (" " + tail.group(1) if tail else ""), clause


def _motion_arguments(rest: str) -> tuple[list[str], list[str], float | None]:
    """'XP1, XP2, CA 90 C_DIS C_DIS' -> (['XP1', 'XP2'], ['C_DIS', 'C_DIS'], 90.0)."""
    pieces, depth, current = [], 0, ""
    for ch in rest:
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        if ch == "," and depth == 0:
            pieces.append(current)
            current = ""
        else:
            current += ch
    pieces.append(current)
    targets, approx, angle = [], [], None
    for piece in pieces:
        words = piece.strip()
        m = re.match(r"^CA\s+([-+\d.]+)\s*(.*)$", words, re.I)
        if m:
            angle = float(m.group(1))
            words = m.group(2)
        else:
            end = words.index("}") + 1 if words.startswith("{") else len(words.split()[0]) if words else 0
            if words[:end]:
                targets.append(words[:end])
            words = words[end:]
        approx += [w.upper() for w in words.split() if w.upper() in _APPROX]
    return targets, approx, angle
