"""Writing a program as KRL: one .src/.dat pair, or parts called from a main program.

Moves are written as the pendant's inline forms (style "inline": fold line, PDAT/LDAT/FDAT in the
.dat, BAS calls) or as plain statements (style "plain": $VEL, $APO ... assignments, written only
when they change). An inline-style move whose tool or base has no controller number falls back
to plain statements with the frame written out, since inline forms select them by number.
"""

from __future__ import annotations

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
from olp.post.text import encodable
from olp.program.external_rules import rule_lines
from olp.program.instructions import Circ, Comment, Gripper, Lin, Ptp, SetOutput, Spline, Wait, WaitInput
from olp.program.validate import label
from olp.postprocessors.kuka_krl import data
from olp.postprocessors.kuka_krl.language import RULES
from olp.postprocessors.kuka_krl.templates import TEMPLATES
from olp.postprocessors.kuka_krl.write_structure import KrlStructure

ENCODING = "cp1252"
ORI_TYPES = {"slerp": "#VAR", "constant": "#CONSTANT"}


@dataclass
class _Module:
    name: str
    src: list[str]
    dat: list[str]


@dataclass(slots=True)
class _Variant:
    name: str
    decl: str
    fdat: tuple[int, int] | None


class _PlainState:
    """The system variables plain statements have set, so only changes are written."""

    def __init__(self, accelerations_default: bool) -> None:
        self.values: dict[str, str] = {}
        if accelerations_default:  # what BAS(#INITMOV,0) leaves
            self.values.update(acc_axis="100", acc_cp="default")

    def need(self, key: str, value: str, lines: list[str]) -> list[str]:
        if self.values.get(key) == value:
            return []
        self.values[key] = value
        return lines

    def forget(self) -> None:
        """After an inline form, whose BAS call set speeds, tool and base its own way."""
        self.values.clear()


class KrlWriter(KrlStructure):
    def __init__(self, program, cell, options, solution: Solution, issues: list[Issue]) -> None:
        self.program, self.cell, self.options = program, cell, options
        self.settings = options.settings
        self.inline = options.style == "inline"
        self.templates = Templates(TEMPLATES, options.templates)
        self.solution = solution
        self.issues = issues
        self.version = str(self.settings["kss_version"])
        self.prefixes = ("X", "F") if self.inline else ("",)
        self._reported: set = set()
        self._numbers: dict[tuple[str, str], int | None] = {}  # (kind, name) -> the cell's controller number
        self._selected_nos: dict[tuple[str, str], int | None] = {}  # ("tool" | "frame", name) -> TOOL/BASE_DATA number
        self._frame_texts: dict[tuple[str, str], tuple[str, tuple[str, ...]]] = {}  # see _frame_lines
        self._orientations: dict[tuple[bool, str], tuple[str, str]] = {}

    # -- files ------------------------------------------------------------------------------

    def files(self) -> tuple[dict[str, str], str]:
        parts = split_points(self.program.instructions, self.options.max_moves_per_part)
        modules = NameTable(RULES)
        main = modules.name(self.program.name, "module")
        if main != self.program.name:
            self._issue("info", "renamed", f"program {self.program.name!r} is written as {main!r} "
                        f"(KRL names: at most {RULES.max_length} characters, no reserved words)")
        written = []
        if len(parts) == 1:
            written.append(self._module(main, parts[0], main=True))
        else:
            base = sanitise(self.program.name, RULES, room=len(f"_{len(parts)}"))
            names = [modules.name(f"{base}_{n}", "module") for n in range(1, len(parts) + 1)]
            written += [self._module(n, part, main=False) for n, part in zip(names, parts)]
            written.insert(0, self._module(main, range(0), main=True, calls=names))
            self._issue("info", "split", f"{sum(1 for _ in self.program.moves())} moves are split into "
                        f"{len(parts)} modules of at most {self.options.max_moves_per_part} moves, "
                        f"called from {main}")
        files = {}
        for m in written:
            files[f"{m.name}.src"] = "\n".join(m.src) + "\n"
            files[f"{m.name}.dat"] = "\n".join(m.dat) + "\n"
        return files, f"{main}.src"

    def _module(self, name: str, indices: range, *, main: bool, calls: list[str] = ()) -> _Module:
        self.m = _Module(name, [], [])
        self.names = NameTable(RULES)
        self.names.reserve([name, *calls])
        for point in self.program.points:
            self._point_name(point)
        self.variants: dict[str, list[_Variant]] = {}
        self.counts = {"pdat": 0, "cpdat": 0, "auto": 0}
        self.state = _PlainState(accelerations_default=main)
        self.current_base = 0
        self.i = None
        src, dat = self.m.src, self.m.dat
        src += self.templates.lines("src_header", name=name)
        src.append(f"DEF {name}( )")
        if main:
            for line in self.program.description.splitlines() + rule_lines(self.program):
                src += self.templates.lines("description", text=self._text(line))
            src += self.templates.lines("ini")
        dat += self.templates.lines("dat_header", name=name)
        dat.append(f"DEFDAT {name} PUBLIC")
        dat.append("EXT BAS (BAS_COMMAND :IN,REAL :IN )")
        for call in calls:
            src += self.templates.lines("call", name=call)
        emit_each(self, indices)
        src += self.templates.lines("src_footer", name=name)
        src.append("END")
        dat += self.templates.lines("dat_footer", name=name)
        dat.append("ENDDAT")
        self.i = None
        self._report_point_renames()
        return self.m

    def _report_point_renames(self) -> None:
        for kind, original, written in self.names.renamed():
            if kind == "point" and original in self.program.points:
                self._once(("renamed", original), "info", "renamed",
                           f"point {original!r} is written as {written!r} (KRL names: at most "
                           f"{RULES.max_length} characters, unique, no reserved words or $config.dat globals)")

    def add(self, template: str, **fields) -> None:
        self._add(template, fields)

    def _add(self, template: str, fields: dict) -> None:
        text = self.templates.fill(template, fields)
        if text:
            lines = text.split("\n")
            self.m.src.extend(self._pad(lines) if getattr(self, "depth", 0) else lines)

    # -- instructions -----------------------------------------------------------------------

    @singledispatchmethod
    def emit(self, ins, i: int) -> None:
        raise TypeError(f"the KRL post-processor cannot write {type(ins).__name__}")

    @emit.register
    def _(self, ins: Ptp, i: int) -> None:
        item = self.solution.at(i, 0)
        tool, base = self._tool_no(ins.tool), self._base_no(item)
        if ins.zone is not None:
            apo, mode, dist = "C_DIS", "#CDIS", ins.zone * 1000.0
        elif ins.zone_fraction is not None:
            apo, mode, dist = "C_PTP", "#CPTP", ins.zone_fraction * 100.0
        else:
            apo, mode, dist = "", "#CDIS", 100.0
        vel = fixed(ins.speed * 100.0, 3)
        acc = 100.0 if ins.acceleration is None else ins.acceleration * 100.0
        approx = f" {apo}" if apo else ""
        if self.inline and tool is not None and base is not None and item.runtime is None:
            point = self._declared(item, (tool, base))
            pdat = self._counted("pdat", "PDAT", "P")
            self.m.dat.append(f"DECL PDAT P{pdat}={data.pdat(ins.speed * 100.0, acc, dist, mode)}")
            self.add("ptp_inline", point=point, cont="CONT " if apo else "", vel=vel, pdat=pdat, tool=tool,
                     base=base, version=self.version, apo=apo, approx=approx)
            self.state.forget()
            return
        setup = self._tool_lines(ins.tool) + (self._base_lines(item.frame) if item.cartesian else [])
        extax = range(1, len(self.solution.external_axes) + 1)  # E1..En move with the same percentage
        setup += self.state.need("vel_axis", vel, [f"$VEL_AXIS[{a}] = {vel}" for a in range(1, 7)]
                                 + [f"$VEL_EXTAX[{e}] = {vel}" for e in extax])
        acc_text = fixed(acc, 3)
        setup += self.state.need("acc_axis", acc_text, [f"$ACC_AXIS[{a}] = {acc_text}" for a in range(1, 7)]
                                 + [f"$ACC_EXTAX[{e}] = {acc_text}" for e in extax])
        if apo == "C_DIS":
            setup += self.state.need("apo_cdis", fixed(dist, 3), [f"$APO.CDIS = {fixed(dist, 3)}"])
        elif apo == "C_PTP":
            setup += self.state.need("apo_cptp", fixed(dist, 3), [f"$APO.CPTP = {fixed(dist, 3)}"])
        self.add("ptp_plain", setup=_block(setup), target=self._target(item), approx=approx)

    @emit.register
    def _(self, ins: Lin, i: int) -> None:
        self._path_move(ins, "lin", None, self.solution.at(i, 0))

    @emit.register
    def _(self, ins: Circ, i: int) -> None:
        self._path_move(ins, "circ", self.solution.at(i, 0), self.solution.at(i, 1))

    def _path_move(self, ins, kind: str, aux: TargetSolution | None, item: TargetSolution) -> None:
        tool, base = self._tool_no(ins.tool), self._base_no(item)
        ori, circ = self._orientation(ins)
        vel = fixed(ins.speed, 5)
        acc_pct = self._cp_acceleration_percent(ins)
        zone_mm = None if ins.zone is None else ins.zone * 1000.0
        angle = "" if getattr(ins, "angle", None) is None else f", CA {fixed(np.degrees(ins.angle), 4, 1)}"
        computed = item.runtime is not None or (aux is not None and aux.runtime is not None)
        if self.inline and tool is not None and base is not None and not computed:
            aux_name = None if aux is None else self._declared(aux, None)
            point = self._declared(item, (tool, base))
            cpdat = self._counted("cpdat", "CPDAT", "L")
            ldat = data.ldat(ins.speed, acc_pct, 100.0 if zone_mm is None else zone_mm, ori, circ)
            self.m.dat.append(f"DECL LDAT L{cpdat}={ldat}")
            apo = "" if zone_mm is None else "C_DIS C_DIS"
            fields = {"point": point, "cont": "CONT " if apo else "", "vel": vel, "cpdat": cpdat, "tool": tool,
                      "base": base, "version": self.version, "apo": apo, "approx": f" {apo}" if apo else ""}
            if aux is None:
                self._add("lin_inline", fields)
            else:
                fields.update(aux=aux_name, ca=f"CA {angle[5:]} " if angle else "", angle=angle)
                self._add("circ_inline", fields)
            self.state.forget()
            return
        setup = self._cp_setup(ins.tool, item.frame, vel, ins, ori, zone_mm)
        if kind == "circ":
            setup += self.state.need("circ_type", circ, [f"$CIRC_TYPE = {circ}"])
        approx = "" if zone_mm is None else " C_DIS"
        if aux is None:
            self.add("lin_plain", setup=_block(setup), target=self._target(item), approx=approx)
        else:
            self.add("circ_plain", setup=_block(setup), aux=self._target(aux), target=self._target(item),
                     angle=angle, approx=approx)

    @emit.register
    def _(self, ins: Spline, i: int) -> None:
        items = self.solution.of(i)
        ori, _ = self._orientation(ins)
        zone_mm = None if ins.zone is None else ins.zone * 1000.0
        setup = self._cp_setup(ins.tool, items[-1].frame, fixed(ins.speed, 5), ins, ori, zone_mm)
        approx = "" if zone_mm is None else " C_SPL"
        fdat = (self._tool_no(ins.tool), self._base_no(items[-1])) if self.inline else (None, None)
        targets = [self._target(t, None if None in fdat else fdat) for t in items]
        if self.settings["spline"] == "block":
            points = "\n".join(self.templates.render("spline_point", target=t) for t in targets)
            self.add("spline_block", setup=_block(setup), points=points, approx=approx)
        else:
            self.m.src.extend(self._pad(setup))
            for k, target in enumerate(targets):
                self.add("spline_slin", target=target, approx=" C_SPL" if k < len(targets) - 1 else approx)

    @emit.register
    def _(self, ins: SetOutput, i: int) -> None:
        number, value = self.cell.signal(ins.signal).number, "TRUE" if ins.value else "FALSE"
        template = "set_output_inline" if self.inline else "set_output_plain"
        fields = dict(number=number, name=ins.signal, value=value)
        self.add(template, **(fields | {"version": self.version} if self.inline else fields))

    @emit.register
    def _(self, ins: Wait, i: int) -> None:
        seconds = fixed(ins.seconds, 3)
        if self.inline:
            self.add("wait_inline", seconds=seconds, version=self.version)
        else:
            self.add("wait_plain", seconds=seconds)

    @emit.register
    def _(self, ins: WaitInput, i: int) -> None:
        number = self.cell.signal(ins.signal).number
        signal = f"$IN[{number}]"
        condition, failed = (signal, f"NOT {signal}") if ins.value else (f"NOT {signal}", signal)
        fields = dict(number=number, name=ins.signal)
        if ins.timeout is not None:
            timer = int(self.settings["timer"])
            self.add("wait_input_timeout", **fields, condition=condition, failed=failed, timer=timer,
                     ms=int(round(ins.timeout * 1000.0)), seconds=fixed(ins.timeout, 3),
                     **{"not": "" if ins.value else "NOT "})
        elif self.inline:
            self.add("wait_input_inline", **fields, condition=condition, version=self.version,
                     **{"not": "" if ins.value else "NOT "})
        else:
            self.add("wait_input_plain", **fields, condition=condition)

    @emit.register
    def _(self, ins: Gripper, i: int) -> None:
        part = "" if ins.part is None else f" part={ins.part}"
        self.add("gripper", action=ins.action.upper(), tool=ins.tool, part=part)

    @emit.register
    def _(self, ins: Comment, i: int) -> None:
        for line in ins.text.split("\n") or [""]:
            self.add("comment", text=self._text(line))

    # -- points and data --------------------------------------------------------------------

    def _point_name(self, original: str) -> str:
        return self.names.name(original, "point", self.prefixes)

    def _declared(self, item: TargetSolution, fdat: tuple[int, int] | None) -> str:
        """The name of a declared point holding `item`, declaring it (and its FDAT) on first use.
        A point reached with different S/T, tool or base gets a second declaration."""
        kind, text = self._decl(item)
        original = item.point
        dat = self.m.dat
        if original is None:  # an inline target: a fresh P<n> (not a taught point's name), declared once
            n, points = self.counts["auto"] + 1, self.program.points
            original = f"P{n}"
            while original in points:
                n += 1
                original = f"P{n}"
            self.counts["auto"] = n
            name = self._point_name(original)
            dat.append(f"DECL {kind} {'X' if self.inline else ''}{name}={text}")
            if fdat is not None:
                dat.append(f"DECL FDAT F{name}={data.fdat(*fdat)}")
            return name
        variants = self.variants.get(original)
        if variants is None:
            variants = self.variants[original] = []
            name = self._point_name(original)
        else:
            for v in variants:
                if v.decl == text and (fdat is None or v.fdat is None or _same_fdat(v.fdat, fdat, item)):
                    if fdat is not None and v.fdat is None:
                        v.fdat = fdat
                        self._declare_fdat(v)
                    return v.name
            name = self.names.name(f"{original}_{len(variants) + 1}", "point", self.prefixes)
            self._issue("info", "point_copy", f"{label(self.program, self.i)}: point {original!r} is declared "
                        f"again as {name!r}: this move reaches it with a different configuration, tool or base")
        v = _Variant(name, text, fdat)
        variants.append(v)
        dat.append(f"DECL {kind} {'X' if self.inline else ''}{name}={text}")
        if fdat is not None:
            dat.append(f"DECL FDAT F{name}={data.fdat(*fdat)}")
        return name

    def _declare_fdat(self, v: _Variant) -> None:
        self.m.dat.append(f"DECL FDAT F{v.name}={data.fdat(*v.fdat)}")

    def _decl(self, item: TargetSolution) -> tuple[str, str]:
        ext = () if item.ext is None else self.solution.ext_display(item)
        if item.pose is None:
            return "E6AXIS", data.e6axis(self.solution.robot.to_controller_deg(item.joints_sim), ext)
        flags = item.flags
        if flags is None:
            return "E6POS", data.e6pos(item.text, None, None, ext)
        kuka = flags.kuka
        return "E6POS", data.e6pos(item.text, kuka and kuka.s, kuka and kuka.t, ext)

    def _target(self, item: TargetSolution, fdat: tuple[int, int] | None = None) -> str:
        """A point name for a plain statement; an inline target is written as a literal; a
        target computed at run time (structured programs) as its expression."""
        if item.runtime is not None:
            return self._runtime_target(item.runtime)
        if self.inline or item.point is not None:
            name = self._declared(item, fdat)
            return f"X{name}" if self.inline else name
        if not item.cartesian:
            degrees = self.solution.robot.to_controller_deg(item.joints_sim)
            return "{" + ",".join(f"A{a} {fixed(v, 4, 1)}" for a, v in enumerate(degrees, 1)) + "}"
        x, y, z, a, b, c = item.text
        status = "" if item.flags is None else f",S {item.flags.kuka.s},T {item.flags.kuka.t}"
        return f"{{X {x},Y {y},Z {z},A {a},B {b},C {c}{status}}}"

    def _counted(self, key: str, stem: str, prefix: str) -> str:
        """PDAT7 (declared as PPDAT7), CPDAT3 (LCPDAT3): numbered as the pendant numbers them."""
        self.counts[key] += 1
        name = f"{stem}{self.counts[key]}"
        if self.names.take(prefix + name):
            return name
        return self.names.name(name, key, (prefix,))

    # -- tool, base, speeds -----------------------------------------------------------------

    def _number(self, kind: str, name: str) -> int | None:
        key = (kind, name)
        if key not in self._numbers:
            self._numbers[key] = (self.cell.tool(name) if kind == "tool" else self.cell.frame(name)).number
        return self._numbers[key]

    def _tool_no(self, tool: str) -> int | None:
        return self._selected("tool", tool)

    def _base_no(self, item: TargetSolution) -> int | None:
        if item.pose is None:
            return self.current_base if self.current_base is not None else 0
        self.current_base = number = self._selected("frame", item.frame)
        return number

    def _selected(self, kind: str, name: str) -> int | None:
        """The TOOL_DATA / BASE_DATA number of tool or frame `name` (0: the flange, the world), kept
        per name; the first use of one without a number says so (inline style)."""
        key = (kind, name)
        if key in self._selected_nos:
            return self._selected_nos[key]
        if name == (FLANGE if kind == "tool" else WORLD):
            number = 0
        else:
            number = self._number(kind, name)
            if number is None and self.inline:
                system, data = ("$TOOL", "tools") if kind == "tool" else ("$BASE", "bases")
                self._once((kind if kind == "tool" else "base", name), "warning", "inline_frame",
                           f"{kind} {name!r} has no controller number: its moves are written as plain statements "
                           f"with {system} as a frame (inline forms select {data} by number)")
        self._selected_nos[key] = number
        return number

    def _tool_lines(self, tool: str) -> list[str]:
        value, lines = self._frame_lines("tool", tool)
        return self.state.need("tool", value, list(lines))

    def _base_lines(self, frame: str) -> list[str]:
        value, lines = self._frame_lines("base", frame)
        return self.state.need("base", value, list(lines))

    def _frame_lines(self, kind: str, name: str) -> tuple[str, tuple[str, ...]]:
        """The value of $TOOL (kind "tool") or $BASE ("base") for tool or frame `name` and the lines
        that set it, made once per name."""
        key = (kind, name)
        known = self._frame_texts.get(key)
        if known is not None:
            return known
        if kind == "tool":
            if name == FLANGE:
                known = "$NULLFRAME", ("$TOOL = $NULLFRAME",)
            elif (number := self.cell.tool(name).number) is None:
                value = data.frame(self.cell.tool(name).tcp)
                known = value, (f"$TOOL = {value}",)
            else:
                load = (f"$LOAD = LOAD_DATA[{number}]",) if self.settings["load_data"] else ()
                known = f"TOOL_DATA[{number}]", (f"$TOOL = TOOL_DATA[{number}]", *load)
        elif name == WORLD:
            known = "$NULLFRAME", ("$BASE = $NULLFRAME",)
        else:
            number = self.cell.frame(name).number
            value = data.frame(self.cell.frame_pose(name)) if number is None else f"BASE_DATA[{number}]"
            known = value, (f"$BASE = {value}",)
        self._frame_texts[key] = known
        return known

    def _cp_setup(self, tool, frame, vel: str, ins, ori: str, zone_mm) -> list[str]:
        setup = self._tool_lines(tool) + self._base_lines(frame)
        setup += self.state.need("vel_cp", vel, [f"$VEL.CP = {vel}"])
        if ins.acceleration is None:
            acc = fixed(float(self.settings["cp_acceleration_max"]), 4)
            setup += self.state.need("acc_cp", "default", [f"$ACC.CP = {acc}"])
        else:
            acc = fixed(ins.acceleration, 4)
            setup += self.state.need("acc_cp", acc, [f"$ACC.CP = {acc}"])
        setup += self.state.need("ori_type", ori, [f"$ORI_TYPE = {ori}"])
        if zone_mm is not None:
            setup += self.state.need("apo_cdis", fixed(zone_mm, 3), [f"$APO.CDIS = {fixed(zone_mm, 3)}"])
        return setup

    def _cp_acceleration_percent(self, ins) -> float:
        if ins.acceleration is None:
            return 100.0
        full = float(self.settings["cp_acceleration_max"])
        if ins.acceleration > full:
            self._issue("warning", "clipped", f"{label(self.program, self.i)}: acceleration "
                        f"{ins.acceleration:g} m/s^2 is above the {full:g} m/s^2 of ACC 100 %; written as 100 %")
        return min(100.0, ins.acceleration / full * 100.0)

    def _orientation(self, ins) -> tuple[str, str]:
        key = (isinstance(ins, Circ), ins.orientation)
        if key not in self._orientations:
            if ins.orientation == "joint":
                ori = str(self.settings["joint_orientation"])
            else:
                ori = ORI_TYPES[ins.orientation]
            self._orientations[key] = ori, "#PATH" if key == (True, "constant") else "#BASE"
        return self._orientations[key]

    # -- helpers ----------------------------------------------------------------------------

    def _text(self, text: str) -> str:
        safe, changed = encodable(text, ENCODING)
        if changed:
            self._once(("encoding", text), "warning", "encoding",
                       f"{text!r}: characters outside {ENCODING} are written as '?'")
        return safe

    def _issue(self, severity: str, kind: str, message: str) -> None:
        self.issues.append(Issue(severity, kind, message, getattr(self, "i", None)))

    def _once(self, key, severity: str, kind: str, message: str) -> None:
        if key not in self._reported:
            self._reported.add(key)
            self._issue(severity, kind, message)


def _same_fdat(a: tuple[int, int], b: tuple[int, int], item: TargetSolution) -> bool:
    """An axis-specific point ignores the base: only the tool must match."""
    return a == b or (not item.cartesian and a[0] == b[0])


def _block(lines: list[str]) -> str:
    return "".join(line + "\n" for line in lines)
