"""Writing a program as FANUC TP in its ASCII form: one NAME.LS per program.

Choices: every move goes to a position P[n] of the program's /POS section; a taught point keeps its
name as the position's comment (P[1:PICK]) and one P[n] for all its moves, an inline target gets a
P[n] without comment. Cartesian positions are written in the user frame of the move (UF n = the
cell frame numbered n; UF 0 = FANUC's world frame of the robot: on J1 at the height of J2) with
the CONFIG of the joint solution the simulation used; joint positions (J1..J6, FANUC's J3 against
the horizon) for joint targets of J moves. UFRAME_NUM / UTOOL_NUM are written before the first move
and wherever they change. J speeds are whole percents, L/C speeds whole mm/sec, zones CNTn
(FINE for an exact stop); a SPLINE is L moves with CNT100 between `olp spline` remarks; a wait with
a timeout is $WAITTMOUT + WAIT ... TIMEOUT,LBL[n] with LBL[n] right after it. A program of more
moves than the part limit is split into programs NAME_1, NAME_2 ... called from NAME.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import singledispatchmethod

from olp.cell.model import FLANGE, WORLD
from olp.post.api import Issue
from olp.post.emit import emit_each
from olp.post.names import NameTable, sanitise
from olp.post.numbers import fixed
from olp.post.solve import Solution, TargetSolution
from olp.post.split import split_points
from olp.post.templates import Templates
from olp.program.instructions import Circ, Comment, Gripper, Lin, Ptp, SetOutput, Spline, Wait, WaitInput
from olp.program.validate import label
from olp.postprocessors.fanuc_tp.language import rules, world_in_base, wpr_text
from olp.postprocessors.fanuc_tp.templates import TEMPLATES
from olp.postprocessors.fanuc_tp.write_structure import TpStructure

POINT_COMMENT = 16  # characters of a position comment


@dataclass
class _Position:
    number: int
    comment: str | None
    uf: int
    ut: int
    config: str | None  # None: a joint position
    values: tuple[str, ...]
    ext: tuple[tuple[str, str], ...] = ()  # (value, unit) of E1..En: the group's extended axes


@dataclass
class _Part:
    name: str
    lines: list[tuple[str, str]] = field(default_factory=list)  # (kind: "motion" | "", text)
    positions: list[_Position] = field(default_factory=list)
    keys: dict = field(default_factory=dict)
    labels: int = 0
    uf: int | None = None
    ut: int | None = None


class TpWriter(TpStructure):
    def __init__(self, program, cell, options, solution: Solution, issues: list[Issue]) -> None:
        self.program, self.cell, self.options = program, cell, options
        self.settings = options.settings
        self.templates = Templates(TEMPLATES, options.templates)
        self.solution, self.issues = solution, issues
        self.robot = solution.robot
        self.rules = rules(self.settings["max_name"])
        self.names = NameTable(self.rules)
        self.prog = self.names.name(program.name.upper(), "program")
        self.world = solution.base @ world_in_base(self.robot)  # UF 0 in the cell's world
        self.cnt_per_mm = float(self.settings["cnt_per_mm"])
        self.comment_length = int(self.settings["comment_length"])
        self.i: int | None = None
        self.part: _Part | None = None
        self.point_names: dict[tuple, str] = {}
        self.point_keys: dict[str, list] = {}
        self._numbers: dict[tuple[str, str], int] = {}  # ("tool" | "frame", name) -> UT / UF number
        self._configs: dict = {}  # FanucConfig -> its text

    # -- the program ------------------------------------------------------------------------

    def files(self) -> tuple[dict[str, str], str]:
        parts = split_points(self.program.instructions, self.options.max_moves_per_part)
        out: dict[str, str] = {}
        if len(parts) == 1:
            out[f"{self.prog}.LS"] = self._render(self._part(self.prog, parts[0]))
        else:
            base = sanitise(self.prog, self.rules, room=len(f"_{len(parts)}"))
            names = [self.names.name(f"{base}_{n}", "program") for n in range(1, len(parts) + 1)]
            main = _Part(self.prog)
            for name, indices in zip(names, parts):
                out[f"{name}.LS"] = self._render(self._part(name, indices))
                main.lines += [("", line) for line in self.templates.lines("call", name=name)]
            out = {f"{self.prog}.LS": self._render(main), **out}
            self._issue("info", "split", f"{len(self.program.moves())} moves are split into {len(parts)} programs "
                        f"of at most {self.options.max_moves_per_part} moves, called from {self.prog}")
        self.i = None
        self._report_frames()
        self._report_renames()
        return out, f"{self.prog}.LS"

    def _part(self, name: str, indices: range) -> _Part:
        self.part = part = _Part(name)
        part.lines += [("", line) for line in self.templates.lines("header", name=name)]
        emit_each(self, indices)
        part.lines += [("", line) for line in self.templates.lines("footer", name=name)]
        return part

    def _render(self, part: _Part) -> str:
        date, _, time = str(self.settings["date"]).partition(" ")
        description = self.program.description.split("\n")[0] if self.program.description else ""
        if len(description) > 16 or "\n" in self.program.description:
            self._once("description", "info", "approximated", "the program description is written as its /ATTR "
                       f"COMMENT, which holds 16 characters: {description[:16]!r}")
        out = [f"/PROG  {part.name}", "/ATTR"]
        out += self.templates.lines("attr", comment=description[:16].replace('"', "'"), date=date,
                                    time=time or "00:00:00", lines=str(_count(part.lines)))
        out.append("/MN")
        number = 0
        for kind, text in part.lines:
            if kind == "cont":  # the second line of a C move
                out.append(f"    :  {text}    ;")
                continue
            number += 1
            if kind == "motion":
                # a C move's via point ends without ';': its second line follows
                out.append(f"{number:4d}:{text}    " if text.startswith("C ") else f"{number:4d}:{text}    ;")
            else:
                out.append(f"{number:4d}:  {text} ;")
        out.append("/POS")
        for p in part.positions:
            out += _position_lines(p)
        out.append("/END")
        return "\n".join(out) + "\n"

    def _line(self, text: str, kind: str = "") -> None:
        self.part.lines.append((kind, text))

    # -- instructions -----------------------------------------------------------------------

    @singledispatchmethod
    def emit(self, ins, i: int) -> None:
        raise TypeError(f"the TP post-processor cannot write {type(ins).__name__}")

    @emit.register
    def _(self, ins: Ptp, i: int) -> None:
        p, option = self._target(self.solution.at(i, 0), ins.tool)
        pct = max(1, min(100, round(ins.speed * 100.0)))
        self._line(f"J {p} {pct}% {self._term_fraction(ins)}{option}", "motion")

    @emit.register
    def _(self, ins: Lin, i: int) -> None:
        p, option = self._target(self.solution.at(i, 0), ins.tool)
        self._line(f"L {p} {self._speed(ins.speed)} {self._term(ins.zone)}{option}", "motion")

    @emit.register
    def _(self, ins: Circ, i: int) -> None:
        via = self._position(self.solution.at(i, 0), ins.tool)
        end = self._position(self.solution.at(i, 1), ins.tool)
        self._line(f"C {via}", "motion")
        self._line(f"{end} {self._speed(ins.speed)} {self._term(ins.zone)}", "cont")

    @emit.register
    def _(self, ins: Spline, i: int) -> None:
        items = self.solution.of(i)
        self._line(f"! olp spline begin: {len(items)} points")
        for k, item in enumerate(items):
            p = self._position(item, ins.tool)
            zone = ins.zone if k == len(items) - 1 else 100.0 / 1000.0 / self.cnt_per_mm
            self._line(f"L {p} {self._speed(ins.speed)} {self._term(zone)}", "motion")
        self._line("! olp spline end")

    @emit.register
    def _(self, ins: SetOutput, i: int) -> None:
        self._line(f"DO[{self.cell.signal(ins.signal).number}]={'ON' if ins.value else 'OFF'}")

    @emit.register
    def _(self, ins: Wait, i: int) -> None:
        self._line(f"WAIT {ins.seconds:.2f}(sec)")

    @emit.register
    def _(self, ins: WaitInput, i: int) -> None:
        condition = f"DI[{self.cell.signal(ins.signal).number}]={'ON' if ins.value else 'OFF'}"
        if ins.timeout is None:
            self._line(f"WAIT {condition}")
            return
        self.part.labels += 1
        label_no = self.part.labels
        # `$WAITTMOUT=500 ;` then `WAIT DI[n]=ON TIMEOUT,LBL[k] ;`: the form of controller backups on
        # GitHub (issue 22); `$WAITTMOUT=(500)` is a mixed-logic expression the reader still accepts
        self._line(f"$WAITTMOUT={max(0, round(ins.timeout * 100))}")
        self._line(f"WAIT {condition} TIMEOUT,LBL[{label_no}]")
        self._line(f"LBL[{label_no}]")

    @emit.register
    def _(self, ins: Gripper, i: int) -> None:
        part = "" if ins.part is None else f" part={ins.part}"
        for line in self.templates.lines("gripper", action=ins.action.upper(), tool=ins.tool, part=part):
            self._line(line)

    @emit.register
    def _(self, ins: Comment, i: int) -> None:
        for line in ins.text.split("\n"):
            text = line.replace(";", ",")
            pieces = [text[k:k + self.comment_length] for k in range(0, len(text), self.comment_length)] or [""]
            for piece in pieces:
                self._line(f"!{piece}")

    # -- motion arguments -------------------------------------------------------------------

    def _speed(self, speed: float) -> str:
        return f"{max(1, round(speed * 1000.0))}mm/sec"

    def _term(self, zone) -> str:
        if zone is None:
            return "FINE"
        return f"CNT{max(0, min(100, round(zone * 1000.0 * self.cnt_per_mm)))}"

    def _term_fraction(self, ins: Ptp) -> str:
        if ins.zone_fraction is not None:
            return f"CNT{max(0, min(100, round(ins.zone_fraction * 100.0)))}"
        return self._term(ins.zone)

    # -- positions --------------------------------------------------------------------------

    def _frames(self, item: TargetSolution, tool: str) -> tuple[int, int]:
        """UF and UT of a position, writing UFRAME_NUM / UTOOL_NUM where they change."""
        part = self.part
        ut = self._numbers.get(("tool", tool))
        if ut is None:
            ut = self._numbers["tool", tool] = 0 if tool == FLANGE else int(self.cell.tool(tool).number or 0)
        if item.pose is not None:
            uf = self._numbers.get(("frame", item.frame))
            if uf is None:
                uf = self._numbers["frame", item.frame] = \
                    0 if item.frame == WORLD else int(self.cell.frame(item.frame).number or 0)
        else:
            uf = part.uf if part.uf is not None else 0
        if uf != part.uf:
            self._line(f"UFRAME_NUM={uf}")
            part.uf = uf
        if ut != part.ut:
            self._line(f"UTOOL_NUM={ut}")
            part.ut = ut
        return uf, ut

    def _target(self, item: TargetSolution, tool: str) -> tuple[str, str]:
        """(P[n] or PR[n], motion option) of a move's target; computed ones in structured programs."""
        if item.runtime is not None:
            return self._runtime_position(item, tool)
        return self._position(item, tool), ""

    def _position(self, item: TargetSolution, tool: str) -> str:
        uf, ut = self._frames(item, tool)
        if item.cartesian:
            if item.frame == WORLD:
                values = wpr_text(self.world.inv() @ item.pose)
            else:
                values = tuple(item.text) if item.text is not None else wpr_text(item.pose)
            config = self._config(item.flags.fanuc) if item.flags is not None and item.flags.fanuc \
                else "N U T, 0, 0, 0"
        else:
            values = tuple(fixed(float(v), 3, 3) for v in self.robot.to_controller_deg(item.joints_sim))
            config = None
        ext = () if item.ext is None else tuple(
            (fixed(v, 3, 3), a.unit) for v, a in zip(self.solution.ext_display(item), self.solution.external_axes))
        # a joint position does not depend on the frames: one P[n] whatever UF/UT are active
        key = (uf, ut, config, values, ext) if config is not None else (None, None, None, values, ext)
        part = self.part
        comment = None if item.point is None else self._point_comment(item.point, key)
        full_key = (comment, key)
        if full_key in part.keys:
            return _ref(part.keys[full_key], comment)
        number = len(part.positions) + 1
        part.positions.append(_Position(number, comment, uf, ut, config, values, ext))
        part.keys[full_key] = number
        return _ref(number, comment)

    def _config(self, fanuc) -> str:
        """The CONFIG text of a FanucConfig (a program has a few, written over and over)."""
        text = self._configs.get(fanuc)
        if text is None:
            text = self._configs[fanuc] = str(fanuc)
        return text

    def _point_comment(self, point: str, key) -> str:
        """The position comment of a taught point: its name, or NAME_2 ... where the same point is
        written with other values (other joints, another frame)."""
        variants = self.point_keys.setdefault(point, [])
        for known, name in variants:
            if known == key:
                return name
        if not variants:
            name = point[:POINT_COMMENT]
            if name != point:
                self._issue("info", "renamed", f"point {point!r} is written with the position comment {name!r} "
                            f"({POINT_COMMENT} characters)")
        else:
            suffix = f"_{len(variants) + 1}"
            name = point[:POINT_COMMENT - len(suffix)] + suffix
            self._issue("info", "point_copy", f"{label(self.program, self.i)}: point {point!r} is written again as "
                        f"{name!r}: this move reaches it with other joints, tool or frame")
        variants.append((key, name))
        return name

    # -- reports ----------------------------------------------------------------------------

    def _report_frames(self) -> None:
        used = sorted({t.frame for t in self.solution.items if t.cartesian and t.frame != WORLD})
        rows = []
        for name in used:
            number = self.cell.frame(name).number
            values = wpr_text(self.world.inv() @ self.cell.frame_pose(name))
            rows.append(f"UFRAME[{number}] {name}: X {values[0]}, Y {values[1]}, Z {values[2]} mm, "
                        f"W {values[3]}, P {values[4]}, R {values[5]} deg")
        tools = sorted({self.program.instructions[t.index].tool for t in self.solution.items} - {FLANGE})
        for name in tools:
            t = self.cell.tool(name)
            values = wpr_text(t.tcp)
            rows.append(f"UTOOL[{t.number}] {name}: X {values[0]}, Y {values[1]}, Z {values[2]} mm, "
                        f"W {values[3]}, P {values[4]}, R {values[5]} deg")
        if rows:
            self._issue("info", "controller_data", "enter these frames on the controller (user frames in FANUC's "
                        "world frame, on J1 at the height of J2; tool frames on the faceplate): " + "; ".join(rows))

    def _report_renames(self) -> None:
        for kind, original, written in self.names.renamed():
            if kind == "program" and original.upper() != written:
                self._issue("info", "renamed", f"program {original!r} is written as {written!r} (TP names: upper-case "
                            f"letters, digits and _, at most {self.rules.max_length} characters)")
        if self.program.name != self.prog and self.program.name.upper() == self.prog:
            self._issue("info", "renamed", f"program {self.program.name!r} is written as {self.prog!r} (TP names "
                        "are upper case)")

    def _issue(self, severity: str, kind: str, message: str) -> None:
        self.issues.append(Issue(severity, kind, message, self.i))

    def _once(self, key, severity: str, kind: str, message: str) -> None:
        seen = self.__dict__.setdefault("_seen", set())
        if key not in seen:
            seen.add(key)
            self._issue(severity, kind, message)


def _ref(number: int, comment: str | None) -> str:
    return f"P[{number}]" if comment is None else f"P[{number}:{comment}]"


def _count(lines) -> int:
    return sum(kind != "cont" for kind, _ in lines)


def _position_lines(p: _Position) -> list[str]:
    """The /POS lines of a position (the usual Cartesian one as one text: the file joins them by line ends)."""
    head = f'P[{p.number}:"{p.comment}"]{{' if p.comment is not None else f"P[{p.number}]{{"
    out = [head, "   GP1:"]
    if p.config is None:
        out.append(f"\tUF : {p.uf}, UT : {p.ut},\t")
        j = [f"J{k + 1}={v:>10} deg" for k, v in enumerate(p.values)]
        out.append("\t" + ",\t".join(j[:3]) + ",")
        out.append("\t" + ",\t".join(j[3:]))
    else:
        x, y, z, w, pp, r = p.values
        if not p.ext:  # the usual position, as one text of its lines
            return [f"{head}\n   GP1:\n\tUF : {p.uf}, UT : {p.ut},\t\tCONFIG : '{p.config}',\n"
                    f"\tX = {x:>10}  mm,\tY = {y:>10}  mm,\tZ = {z:>10}  mm,\n"
                    f"\tW = {w:>10} deg,\tP = {pp:>10} deg,\tR = {r:>10} deg\n}};"]
        out.append(f"\tUF : {p.uf}, UT : {p.ut},\t\tCONFIG : '{p.config}',")
        out.append(f"\tX = {x:>10}  mm,\tY = {y:>10}  mm,\tZ = {z:>10}  mm,")
        out.append(f"\tW = {w:>10} deg,\tP = {pp:>10} deg,\tR = {r:>10} deg")
    if p.ext:  # the extended axes of the robot's group (a track, a positioner) after its six
        out[-1] += ","
        e = [f"E{k + 1}={v:>10} {' mm' if unit == 'mm' else 'deg'}" for k, (v, unit) in enumerate(p.ext)]
        out.extend("\t" + ",\t".join(e[k:k + 3]) + ("," if k + 3 < len(e) else "") for k in range(0, len(e), 3))
    out.append("};")
    return out


__all__ = ["TpWriter"]
