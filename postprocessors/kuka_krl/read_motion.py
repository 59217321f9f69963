"""KRL motion statements and their targets (declared points, literals, relative moves); a mixin
of the reader, which provides state, data, points, moves, log and robot."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.cell.model import WORLD
from olp.geometry import Pose
from olp.geometry import rotations as rot
from olp.post.importing import olp_name
from olp.program.instructions import SourceLocation
from olp.program.targets import PointRef
from postprocessors.kuka_krl import syntax
from postprocessors.kuka_krl.data import AggregateError, parse_aggregate


@dataclass
class Point:
    """A parsed target before its joints are solved. Cartesian points keep their X..C values and
    become Poses in one batch at the end (one Pose.from_kuka_abc per point is slow)."""

    values: tuple[float, ...] | None = None  # X, Y, Z mm, A, B, C deg
    frame: str = WORLD
    joints: tuple[float, ...] | None = None  # rad, joint targets
    s: int | None = None
    t: int | None = None
    ticket: int | None = None
    where: SourceLocation | None = None
    _pose: Pose | None = None

    @property
    def pose(self) -> Pose | None:
        if self._pose is None and self.values is not None:
            self._pose = Pose.from_kuka_abc(*self.values)
        return self._pose

    @classmethod
    def of_pose(cls, pose: Pose, frame: str, where) -> Point:
        return cls(values=pose.to_kuka_abc(), frame=frame, where=where, _pose=pose)


def make_poses(points: list[Point]) -> None:
    pending = [p for p in points if p._pose is None and p.values is not None]
    if not pending:
        return
    values = np.array([p.values for p in pending])
    a, b, c = np.radians(values[:, 3:]).T
    quats = rot.matrix_to_quat(rot.abc_to_matrix(a, b, c))
    for p, position, q in zip(pending, (values[:, :3] / 1000.0).tolist(), quats.tolist()):
        p._pose = Pose(position, q)


class MotionStatements:
    def _move(self, kind: str, relative: bool, rest: str, where) -> None:
        rest, with_clause = syntax.split_with(rest)
        if with_clause:
            self._with(kind, with_clause, where)
        targets_text, approx, angle = syntax.motion_arguments(rest)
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
        m = syntax.ENDSPLINE.match(line)
        if m:
            st = self.state
            zone = st.cdis / 1000.0 if "C_SPL" in m.group(1).upper() else None
            if len(spline["targets"]) >= 2:
                fields = dict(speed=st.cp_vel, acceleration=st.cp_acc, zone=zone, tool=st.tool, orientation=st.ori)
                self.moves.append(("spline", fields, spline["targets"], spline["where"]))
            else:
                self.log.add("warning", "syntax", "a spline needs at least 2 points", spline["where"])
            return None
        m = syntax.SEGMENT.match(line)
        if not m:
            self.log.add("warning", "unmapped", f"not imported inside SPLINE: {line[:60]}", where)
            return spline
        rest, _ = syntax.split_with(m.group(2))
        targets, _, _ = syntax.motion_arguments(rest)
        if m.group(1).upper() != "SPL":
            self.log.add("info", "approximated", f"{m.group(1).upper()} segments in a SPLINE block are imported "
                         "as spline points", where, once="spline-segments")
        for text in targets:
            target = self._target(text, where)
            if target is not None:
                spline["targets"].append(target)
                self.last = self._point_of(target)
        return spline

    def _point_of(self, target) -> Point:
        return self.points[target.name] if isinstance(target, PointRef) else target

    def _with(self, kind: str, clause: str, where) -> None:
        m = syntax.WITH_CP.search(clause)
        if m:
            self.state.cp_vel = float(m.group(1) or m.group(2))
        m = syntax.WITH_JOINT.search(clause)
        if m:
            self.state.ptp_vel = float(m.group(1))
        self.log.add("info", "approximated", "of the WITH clauses of spline motions only the speed is imported",
                     where, once="with")

    def _target(self, text: str, where):
        """A PointRef to a declared point, or an inline Point from a literal."""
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

    def _unique_point_name(self, name: str, point: Point) -> str:
        base, n = name, 1
        while name in self.points:
            old = self.points[name]
            if old.values == point.values and old.joints == point.joints and old.frame == point.frame:
                return name
            n += 1
            name = f"{base}_{n}"
        return name

    def _literal(self, values: dict, where, partial: bool = True) -> Point | None:
        axes = [k for k in values if syntax.AXIS_KEY.fullmatch(k)]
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
            return Point(joints=self._from_deg(degrees), where=where)
        if not cart:
            self.log.add("warning", "syntax", "neither axis values (A1..A6) nor a pose (X..C)", where)
            return None
        frame = self.state.base
        if len(cart) < 6:
            last = self.last
            if not partial or last is None or last.values is None or last.frame != frame:
                self.log.add("warning", "partial", "an incomplete pose with no previous pose in the same base "
                             "to complete it", where)
                return None
            filled = dict(zip("XYZABC", last.values))
            filled.update({k: values[k] for k in cart})
            values = {**values, **filled}
        try:
            numbers = tuple(float(values[k]) for k in "XYZABC")
        except (TypeError, ValueError) as err:
            self.log.add("warning", "syntax", f"not a pose: {err}", where)
            return None
        if not all(math.isfinite(v) for v in numbers):
            self.log.add("warning", "syntax", "not a pose: a value is not finite", where)
            return None
        s = int(values["S"]) if isinstance(values.get("S"), (int, float)) else None
        t = int(values["T"]) if isinstance(values.get("T"), (int, float)) else None
        return Point(values=numbers, frame=frame, s=s, t=t, where=where)

    def _relative(self, kind: str, text: str, where):
        try:
            values = parse_aggregate(text.split("#")[0].strip())
        except AggregateError as err:
            self.log.add("warning", "syntax", str(err), where)
            return None
        last = self.last
        if any(syntax.AXIS_KEY.fullmatch(k) for k in values):
            if last is None or last.joints is None:
                self.log.add("warning", "relative", f"{kind}_REL needs a previous axis point", where)
                return None
            degrees = [d + float(values.get(f"A{a}", 0.0)) for a, d in enumerate(self._to_deg(last.joints), 1)]
            return Point(joints=self._from_deg(degrees), where=where)
        if last is None or last.values is None:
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
        return Point.of_pose(pose, last.frame, where)

    def _to_deg(self, joints) -> list[float]:
        if self.robot is not None:
            return [float(v) for v in self.robot.to_controller_deg(joints)]
        return [math.degrees(v) for v in joints]

    def _from_deg(self, degrees) -> tuple[float, ...]:
        if self.robot is not None:
            return tuple(float(v) for v in self.robot.from_controller_deg(degrees))
        return tuple(math.radians(v) for v in degrees)
