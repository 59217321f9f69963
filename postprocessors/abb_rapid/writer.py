"""Writing a program as one RAPID module: data declarations, then the entry procedure (and, for a
long program, parts called from it). Speeds and zones use the predefined names where a value
matches exactly and declared speeddata/zonedata otherwise; acceleration settings (AccSet,
PathAccLim) are written only when they change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import singledispatchmethod

import numpy as np

from olp.cell.model import FLANGE, WORLD
from olp.geometry import Pose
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
from olp.postprocessors.abb_rapid import data
from olp.postprocessors.abb_rapid.language import RULES, SPEEDS, ZONES
from olp.postprocessors.abb_rapid.templates import TEMPLATES
from olp.postprocessors.abb_rapid.write_structure import RapidStructure

ENCODING = "iso-8859-1"
MIN_MASS = 0.001  # kg; the controller rejects a tool without mass
MIN_COG_MM = 1.0  # mm; nor one whose centre of gravity is at the flange
COLLINEAR_MM = 0.1


@dataclass
class _Variant:
    name: str
    decl: str


class RapidWriter(RapidStructure):
    def __init__(self, program, cell, options, solution: Solution, issues: list[Issue]) -> None:
        self.program, self.cell, self.options = program, cell, options
        self.settings = options.settings
        self.templates = Templates(TEMPLATES, options.templates)
        self.solution = solution
        self.issues = issues
        self.names = NameTable(RULES)
        # cell names first and in this order: the importer rebuilds the same table to map back
        for kind, items in (("tool", cell.tools), ("frame", cell.frames), ("signal", cell.signals)):
            for item in items:
                self.names.name(item.name, kind)
        self.entry = str(self.settings["entry"])
        self.names.reserve([self.entry])
        self.module = self.names.name(program.name, "module")
        for point in program.points:
            self.names.name(point, "point")
        self.decls: dict[str, list[str]] = {k: [] for k in ("tool", "wobj", "speed", "zone", "target")}
        self.declared: set[str] = set()
        self.variants: dict[str, list[_Variant]] = {}
        self._data_names: dict[tuple[str, float | None], str] = {}  # (speed/zone, value) -> its name
        self.i = None
        self._reported: set = set()

    # -- the module -------------------------------------------------------------------------

    def files(self) -> tuple[dict[str, str], str]:
        parts = split_points(self.program.instructions, self.options.max_moves_per_part)
        procs: list[tuple[str, list[str]]] = []
        conf = "On" if self.settings["conf"] else "Off"
        main = self._indented(self.templates.lines("main_start", conf=conf), 8)
        self.acc = {"accset": "100", "pathacc": "off"}
        if len(parts) == 1:
            main += self._body(parts[0])
        else:
            base = sanitise(self.program.name, RULES, room=len(f"_{len(parts)}"))
            names = [self.names.name(f"{base}_{n}", "proc") for n in range(1, len(parts) + 1)]
            for name in names:
                main += self._indented(self.templates.lines("call", name=name), 8)
            for name, part in zip(names, parts):
                self.acc = {}
                procs.append((name, self._body(part)))
            self._issue("info", "split", f"{len(self.program.moves())} moves are split into {len(parts)} "
                        f"procedures of at most {self.options.max_moves_per_part} moves, called from {self.entry}")
        main += self._indented(self.templates.lines("main_end"), 8)
        self.i = None
        lines = [f"MODULE {self.module}"]
        lines += self._indented(self.templates.lines("module_header", name=self.module), 4)
        for text in self.program.description.splitlines() + rule_lines(self.program):
            lines += self._indented(self.templates.lines("description", text=self._text(text)), 4)
        for kind in ("tool", "wobj", "speed", "zone", "target"):
            lines += ["    " + d for d in self.decls[kind]]
        for name, body in [(self.entry, main)] + procs:
            lines += ["", f"    PROC {name}()"] + body + ["    ENDPROC"]
        lines += self._indented(self.templates.lines("module_footer", name=self.module), 4)
        lines.append("ENDMODULE")
        self._report_renames()
        file = f"{self.module}.mod"
        return {file: "\n".join(lines) + "\n"}, file

    def _body(self, indices: range) -> list[str]:
        self.lines: list[str] = []
        emit_each(self, indices)
        return self._indented(self.lines, 8)

    def add(self, template: str, **fields) -> None:
        text = self.templates.fill(template, fields)
        if not text:
            return
        depth = getattr(self, "depth", 0)  # inside the blocks of a structured program
        if depth:
            pad = "    " * depth
            self.lines.extend(pad + line if line else line for line in text.split("\n"))
        else:
            self.lines.extend(text.split("\n"))

    @staticmethod
    def _indented(lines: list[str], n: int) -> list[str]:
        pad = " " * n
        return [pad + line if line else line for line in lines]

    # -- instructions -----------------------------------------------------------------------

    @singledispatchmethod
    def emit(self, ins, i: int) -> None:
        raise TypeError(f"the RAPID post-processor cannot write {type(ins).__name__}")

    @emit.register
    def _(self, ins: Ptp, i: int) -> None:
        item = self.solution.at(i, 0)
        self._acceleration(ptp=None if ins.acceleration is None else ins.acceleration * 100.0, cp=None)
        speed = self._speed(ins.speed * float(self.settings["ptp_full_speed"]))
        if ins.zone_fraction is not None:
            zone = self._zone(ins.zone_fraction * float(self.settings["ptp_zone_full"]) / 1000.0)
        else:
            zone = self._zone(ins.zone)
        tool = self._tool(ins.tool)
        if item.cartesian:
            self.add("movej", target=self._target(item), speed=speed, zone=zone, tool=tool,
                     wobj=self._wobj(item.frame))
        else:
            self.add("moveabsj", target=self._target(item), speed=speed, zone=zone, tool=tool)

    @emit.register
    def _(self, ins: Lin, i: int) -> None:
        item = self.solution.at(i, 0)
        self._acceleration(ptp=None, cp=ins.acceleration)
        self.add("movel", target=self._target(item), speed=self._speed(ins.speed * 1000.0),
                 zone=self._zone(ins.zone), tool=self._tool(ins.tool), wobj=self._wobj(item.frame))

    @emit.register
    def _(self, ins: Circ, i: int) -> None:
        via, item = self.solution.at(i, 0), self.solution.at(i, 1)
        self._acceleration(ptp=None, cp=ins.acceleration)
        self.add("movec", via=self._target(via), target=self._target(item), speed=self._speed(ins.speed * 1000.0),
                 zone=self._zone(ins.zone), tool=self._tool(ins.tool), wobj=self._wobj(item.frame))

    @emit.register
    def _(self, ins: Spline, i: int) -> None:
        """MoveC arcs through consecutive point pairs (MoveL where three points are collinear)."""
        items = self.solution.of(i)
        frame = items[-1].frame
        self._acceleration(ptp=None, cp=ins.acceleration)
        speed, tool, wobj = self._speed(ins.speed * 1000.0), self._tool(ins.tool), self._wobj(frame)
        inner = self._zone(float(self.settings["spline_zone"]) / 1000.0)
        previous = self._previous_position(i, frame)
        self.add("spline_begin", count=len(items))
        k = 0
        while k < len(items):
            pair = k + 2 <= len(items) and not _collinear(previous, items[k], items[k + 1])
            end = items[k + 1] if pair else items[k]
            zone = self._zone(ins.zone) if end is items[-1] else inner
            if pair:
                self.add("movec", via=self._target(items[k]), target=self._target(end), speed=speed, zone=zone,
                         tool=tool, wobj=wobj)
            else:
                self.add("movel", target=self._target(end), speed=speed, zone=zone, tool=tool, wobj=wobj)
            previous = _position(end)
            k += 2 if pair else 1
        self.add("spline_end")

    @emit.register
    def _(self, ins: SetOutput, i: int) -> None:
        self.add("set_output", signal=self._signal(ins.signal, "out"), value=int(ins.value))

    @emit.register
    def _(self, ins: Wait, i: int) -> None:
        self.add("wait", seconds=fixed(ins.seconds, 3))

    @emit.register
    def _(self, ins: WaitInput, i: int) -> None:
        fields = dict(signal=self._signal(ins.signal, "in"), value=int(ins.value))
        if ins.timeout is None:
            self.add("wait_input", **fields)
        else:
            self.add("wait_input_timeout", seconds=fixed(ins.timeout, 3), **fields)

    @emit.register
    def _(self, ins: Gripper, i: int) -> None:
        part = "" if ins.part is None else f" part={ins.part}"
        self.add("gripper", action=ins.action.upper(), tool=ins.tool, part=part)

    @emit.register
    def _(self, ins: Comment, i: int) -> None:
        for line in ins.text.split("\n"):
            self.add("comment", text=self._text(line))

    # -- data -------------------------------------------------------------------------------

    def _tool(self, tool: str) -> str:
        if tool == FLANGE:
            return "tool0"
        name = self.names.name(tool, "tool")
        if ("tool", name) not in self.declared:
            self.declared.add(("tool", name))
            t = self.cell.tool(tool)
            mass, cog = t.mass, [v * 1000.0 for v in t.cog]
            if mass < MIN_MASS or math.dist(cog, (0, 0, 0)) < MIN_COG_MM:
                self._issue("warning", "tool_load", f"tool {tool!r} has no mass or its centre of gravity is at "
                            "the flange; the controller rejects that: written with 0.001 kg and 1 mm, "
                            "enter the real load data")
                mass = max(mass, MIN_MASS)
                if math.dist(cog, (0, 0, 0)) < MIN_COG_MM:
                    cog = [0.0, 0.0, MIN_COG_MM]
            self.decls["tool"].append(f"PERS tooldata {name}:={data.tooldata(t.tcp, mass, cog)};")
        return name

    def _wobj(self, frame: str) -> str:
        if frame == WORLD:
            return "wobj0"
        name = self.names.name(frame, "frame")
        if ("wobj", name) not in self.declared:
            self.declared.add(("wobj", name))
            self.decls["wobj"].append(f"TASK PERS wobjdata {name}:={self._wobjdata(frame)};")
        return name

    def _speed(self, mm_s: float) -> str:
        known = self._data_names.get(("speed", mm_s))
        if known is None:
            known = self._data_names[("speed", mm_s)] = self._speed_name(mm_s)
        return known

    def _speed_name(self, mm_s: float) -> str:
        for v in SPEEDS:
            if math.isclose(mm_s, v, rel_tol=1e-9):
                return f"v{v}"
        text = fixed(mm_s, 3)
        name = self.names.name(f"v{text.replace('.', '_')}", "speed")
        if ("speed", name) not in self.declared:
            self.declared.add(("speed", name))
            self.decls["speed"].append(f"CONST speeddata {name}:={data.speeddata(float(text))};")
        return name

    def _zone(self, zone_m: float | None) -> str:
        known = self._data_names.get(("zone", zone_m))
        if known is None:
            known = self._data_names[("zone", zone_m)] = self._zone_name(zone_m)
        return known

    def _zone_name(self, zone_m: float | None) -> str:
        if zone_m is None:
            return "fine"
        mm = zone_m * 1000.0
        for name, values in ZONES.items():
            if math.isclose(mm, values[0], rel_tol=1e-9, abs_tol=1e-12):
                return name
        text = fixed(mm, 3)
        name = self.names.name(f"z{text.replace('.', '_')}", "zone")
        if ("zone", name) not in self.declared:
            self.declared.add(("zone", name))
            self.decls["zone"].append(f"CONST zonedata {name}:={data.zonedata(float(text))};")
        return name

    def _wobjdata(self, frame: str) -> str:
        """A frame on a positioner is a coordinated work object of the positioner's mechanical unit
        (named as the cell's mechanism, upper case): uframe in its turning plate, ufprog FALSE."""
        mechanism = self.cell.moving_frame(frame)
        if mechanism is None or self.cell.kinematics().kind(mechanism) == "track":
            return data.wobjdata(self.cell.frame_pose(frame))
        tree = self.cell.kinematics()
        in_plate = np.linalg.inv(tree.mount_matrix(mechanism)) @ tree.frame_matrix(frame)
        return data.wobjdata(Pose.from_matrix(in_plate), mechanism.upper())

    def _target(self, item: TargetSolution) -> str:
        if item.runtime is not None:  # structured programs: computed when the program runs
            return self._runtime_target(item.runtime)
        if item.cartesian:
            cf = (0, 0, 0, 0) if item.flags is None else _cf(item.flags.abb)
            kind, value = "robtarget", data.robtarget(item.text, cf, () if item.ext is None
                                                      else self.solution.ext_display(item))
        else:
            kind, value = "jointtarget", data.jointtarget(self.solution.robot.to_controller_deg(item.joints_sim),
                                                          self.solution.ext_display(item))
        if item.point is None:
            return value
        variants = self.variants.setdefault(item.point, [])
        for v in variants:
            if v.decl == value:
                return v.name
        if variants:
            name = self.names.name(f"{item.point}_{len(variants) + 1}", "point")
            self._issue("info", "point_copy", f"{label(self.program, self.i)}: point {item.point!r} is declared "
                        f"again as {name!r}: this move reaches it with another configuration or in another frame")
        else:
            name = self.names.name(item.point, "point")
        variants.append(_Variant(name, value))
        self.decls["target"].append(f"CONST {kind} {name}:={value};")
        return name

    def _signal(self, signal: str, direction: str) -> str:
        if self.settings["signal_names"] == "number":
            return f"d{'o' if direction == 'out' else 'i'}{self.cell.signal(signal).number}"
        return self.names.name(signal, "signal")

    def _acceleration(self, ptp: float | None, cp: float | None) -> None:
        """AccSet for PTP moves (percent), PathAccLim for path moves (m/s^2); both reset otherwise."""
        accset = "100" if ptp is None else fixed(ptp, 3)
        if self.acc.get("accset") != accset:
            self.acc["accset"] = accset
            self.add("accset", acc=accset)
        pathacc = "off" if cp is None else fixed(cp, 4)
        if self.acc.get("pathacc") != pathacc:
            self.acc["pathacc"] = pathacc
            if cp is None:
                self.add("pathacclim_off")
            else:
                self.add("pathacclim_on", acc=pathacc)

    def _previous_position(self, i: int, frame: str):
        earlier = [t for t in self.solution.items if t.index < i]
        if not earlier:
            return None
        t = earlier[-1]
        robot, cell = self.solution.robot, self.cell
        if t.cartesian:
            world = cell.frame_pose(t.frame) @ t.pose
        else:
            world = self.solution.base @ robot.fk(t.joints_sim) @ cell.tool(self.program.instructions[t.index].tool).tcp
        return np.array(cell.express(world, frame).position)

    # -- helpers ----------------------------------------------------------------------------

    def _text(self, text: str) -> str:
        safe, changed = encodable(text, ENCODING)
        if changed:
            self._once(("encoding", text), "warning", "encoding",
                       f"{text!r}: characters outside {ENCODING} are written as '?'")
        return safe

    def _report_renames(self) -> None:
        kinds = {"point": self.program.points, "tool": {t.name for t in self.cell.tools},
                 "frame": {f.name for f in self.cell.frames}, "signal": {s.name for s in self.cell.signals},
                 "module": {self.program.name}}
        for kind, original, written in self.names.renamed():
            if original in kinds.get(kind, ()) and (kind != "signal" or self.settings["signal_names"] == "name"):
                self._issue("info", "renamed", f"{kind} {original!r} is written as {written!r} (RAPID names: at "
                            f"most {RULES.max_length} characters, unique, no reserved words or predefined data)")

    def _issue(self, severity: str, kind: str, message: str) -> None:
        self.issues.append(Issue(severity, kind, message, self.i))

    def _once(self, key, severity: str, kind: str, message: str) -> None:
        if key not in self._reported:
            self._reported.add(key)
            self._issue(severity, kind, message)


def _cf(abb) -> tuple[int, int, int, int]:
    return abb.cf1, abb.cf4, abb.cf6, abb.cfx


def _position(item: TargetSolution):
    return None if item.pose is None else np.array(item.pose.position)


def _collinear(a, item_b: TargetSolution, item_c: TargetSolution) -> bool:
    """Whether an arc from a through b to c is too flat (or too short) for MoveC."""
    b, c = _position(item_b), _position(item_c)
    if a is None or b is None or c is None:
        return False  # no start known: leave the arc to the controller
    a, b, c = a * 1000.0, b * 1000.0, c * 1000.0
    chord = np.linalg.norm(c - a)
    if chord < COLLINEAR_MM or np.linalg.norm(b - a) < COLLINEAR_MM or np.linalg.norm(c - b) < COLLINEAR_MM:
        return True
    return np.linalg.norm(np.cross(b - a, c - a)) / chord < COLLINEAR_MM
