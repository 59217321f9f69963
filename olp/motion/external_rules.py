"""The external axes' values at every target: given by the target, or chosen by the program's rules.

`resolve_external` walks the program's moves once and gives, per move, the external axis values
(SI) at its target, and per SPLINE point those it has of its own. Precedence: a target's
`ext="..."`; else the rule of the mechanism (`olp.program.external_rules`); else the values the
moves before left ("fixed"). JointTargets without `ext` keep the axes where they are.

- follow_tcp (a one-axis track): E such that the TCP is `offset` m ahead of the robot's base along
  the track's axis; the track is linear in its axis, so two base positions give the axis' direction
  and scale. Beyond the travel: clamped, one warning at the move.
- seam_flat (a positioner carrying the rule's frame): per target in that frame (or a frame on the
  same mechanism) the axis values solving, by least squares from a grid of starts, "the tool's z
  axis points down (world -z) and the seam tangent is horizontal"; every solution and its turns
  by whole revolutions within the limits is a candidate. Which candidate each target takes is
  chosen for the program as a whole (dynamic programming over the targets in order): the least
  axis travel, where a LIN, CIRC or SPLINE between two targets must also keep the seam flat at
  its quarter points with the axes moving linearly (as the coordinated move turns them), so a
  turn of 180 deg is taken in the direction the seam runs. Where no candidate meets the rule the
  best approximation is used and one warning at the move says by how much it misses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from olp.cell.model import WORLD
from olp.geometry import Pose, flange_of
from olp.issues import Issue
from olp.motion.errors import MotionError, instruction_label
from olp.program.instructions import Circ, Lin, Spline, targets_of
from olp.program.targets import CartesianTarget, PointRef

MET = math.radians(0.1)  # rad: the torch this near down and the seam this near level meet the rule
ON_PATH = math.radians(2.0)  # rad: between two targets the seam stays this flat for a candidate pair
SAME = 1e-6  # m or rad: a rule value this near the previous one keeps the previous one
PATH_PENALTY = 10.0  # cost of a quarter point off the rule (against rad or m of axis travel)
NEAR_HOME = 1e-3  # cost per rad or m from home: of two equal ways the one nearer the middle
BASIN = 0.3  # sum of squared residuals at a grid point worth refining (a met rule has 0 within a grid step)
DOWN = np.array([0.0, 0.0, -1.0])
UNIT = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


@dataclass
class ExternalSchedule:
    """`at_move`: move index -> the axes at its (last) target; `at_point`: (move, k) -> the axes
    at SPLINE point k when the point gives or a rule chooses them; `issues`: rule warnings."""

    start: np.ndarray
    at_move: dict[int, np.ndarray] = field(default_factory=dict)
    at_point: dict[tuple[int, int], np.ndarray] = field(default_factory=dict)
    issues: list[Issue] = field(default_factory=list)

    def before(self, index: int) -> np.ndarray:
        """The axes where the moves before instruction `index` leave them (`start` before the first)."""
        earlier = [i for i in self.at_move if i < index]
        return self.at_move[max(earlier)] if earlier else self.start


@dataclass
class _Bound:
    rule: object
    mechanism: str
    axes: list[int]  # indices into the robot's external axes


@dataclass
class _Slot:
    """A target a seam_flat rule gives values to (or one that gives its own)."""

    move: int
    k: int
    candidates: list[np.ndarray]
    pose: np.ndarray | None  # the TCP in the rule's frame
    path: object = None  # the move's path in the rule's frame when it starts at the slot before
    miss: tuple[float, float] | None = None  # (torch, seam) rad when the rule is not met


def resolve_external(program, cell, placement, *, strict: bool = True) -> ExternalSchedule:
    """The external axes at every move of `program` (see the module text). `strict`: a wrong
    ext (count, unit, travel) or rule raises a located MotionError; else it is passed over (for
    checks that must not fail, such as reach)."""
    return _Resolver(program, cell, placement, strict).run()


class _Resolver:
    def __init__(self, program, cell, placement, strict: bool) -> None:
        self.program, self.cell, self.placement, self.strict = program, cell, placement, strict
        self.tree = cell.kinematics()
        self.axes = self.tree.external_axes(placement.name)
        self.instructions = list(program.instructions)
        self.issues: list[Issue] = []
        self.bound = self.bind()

    # -- errors and warnings ---------------------------------------------------------------------

    def error(self, i: int, message: str, hint: str | None = None) -> MotionError:
        ins = self.instructions[i]
        return MotionError(message, hint=hint).located(instruction=i, label=instruction_label(ins, i), time=None,
                                                       source=getattr(ins, "source", None))

    def warn(self, i: int, message: str) -> None:
        self.issues.append(Issue("warning", "external_rule", message, i,
                                 source=getattr(self.instructions[i], "source", None)))

    def rule_error(self, rule, message: str, hint: str) -> MotionError:
        return MotionError(f"external_rule {rule.kind}: {message}", hint=hint, source=rule.source)

    # -- the rules, bound to the robot's mechanisms --------------------------------------------------

    def bind(self) -> list[_Bound]:
        bound, taken = [], {}
        for rule in getattr(self.program, "external_rules", ()) or ():
            try:
                item = self.bind_one(rule)
            except MotionError:
                if self.strict:
                    raise
                continue
            if item is None:
                continue
            if item.mechanism in taken:
                if self.strict:
                    raise self.rule_error(rule, f"{item.mechanism} has a rule already ({taken[item.mechanism]})",
                                          "state one rule per mechanism")
                continue
            taken[item.mechanism] = rule.kind
            bound.append(item)
        return sorted(bound, key=lambda b: b.rule.kind != "seam_flat")  # the positioner first: the TCP rides on it

    def bind_one(self, rule) -> _Bound | None:
        mine = self.placement.external_mechanisms
        if rule.kind == "fixed":
            if rule.mechanism is not None and rule.mechanism not in mine:
                raise self.rule_error(rule, f"{rule.mechanism!r} drives no external axis of robot "
                                      f"{self.placement.name!r}", f"name one of: {', '.join(mine) or 'none'}")
            return None
        if rule.kind == "follow_tcp":
            mechanism = rule.mechanism or self.placement.on
            if mechanism is None or mechanism not in mine or self.tree.kind(mechanism) != "track":
                raise self.rule_error(rule, f"robot {self.placement.name!r} stands on no track"
                                      + (f" {mechanism!r}" if mechanism else ""),
                                      "follow_tcp moves the track the robot stands on")
            axes = [k for k, a in enumerate(self.axes) if a.mechanism == mechanism]
            if len(axes) != 1 or not self.axes[axes[0]].prismatic:
                raise self.rule_error(rule, f"{mechanism} is not a one-axis sliding track",
                                      "follow_tcp moves a one-axis track")
            return _Bound(rule, mechanism, axes)
        if not self.cell.has_frame(rule.frame):
            raise self.rule_error(rule, f"unknown frame {rule.frame!r}", "name the workpiece frame on the positioner")
        mechanism = self.tree.moves(rule.frame)
        if mechanism is None or (rule.mechanism is not None and rule.mechanism != mechanism):
            raise self.rule_error(rule, f"frame {rule.frame!r} is not mounted on "
                                  f"{rule.mechanism or 'a positioner'}",
                                  "seam_flat turns the positioner the seam's frame is mounted on")
        if mechanism not in mine:
            raise self.rule_error(rule, f"{mechanism} drives no external axis of robot {self.placement.name!r}",
                                  "list the positioner in the robot's external mechanisms")
        return _Bound(rule, mechanism, [k for k, a in enumerate(self.axes) if a.mechanism == mechanism])

    # -- the walk ------------------------------------------------------------------------------------

    def point(self, ref):
        return self.program.resolve(ref) if isinstance(ref, PointRef) else ref

    def slots(self):
        """(move, k, target, ins) of every target that sets the axes: a move's last, a SPLINE's all."""
        for i, ins in enumerate(self.instructions):
            refs = targets_of(ins)
            if not refs:
                continue
            ks = range(len(refs)) if isinstance(ins, Spline) else [len(refs) - 1]
            for k in ks:
                yield i, k, self.point(refs[k]), ins

    def given(self, i: int, target) -> np.ndarray | None:
        ext = getattr(target, "ext", None)
        if ext is None:
            return None
        problem = None
        if len(ext) != len(self.axes):
            problem = (f"the target gives {len(ext)} external axis values, robot {self.placement.name!r} has "
                       f"{len(self.axes)} ({', '.join(a.name for a in self.axes)})", "give one value per external axis")
        else:
            for axis, unit, value in zip(self.axes, ext.units, ext.values):
                if unit != axis.unit:
                    problem = (f"{axis.name} ({axis.mechanism}) is a {'sliding' if axis.prismatic else 'turning'} "
                               f"axis in {axis.unit}, the target gives {unit}", f"write the {axis.name} value in "
                               f"{axis.unit}")
                    break
                if not axis.lower - 1e-9 <= value <= axis.upper + 1e-9:
                    problem = (f"{axis.name} ({axis.mechanism}) target {axis.to_display(value):.1f} {axis.unit} is "
                               f"outside its limits [{axis.to_display(axis.lower):.1f}, "
                               f"{axis.to_display(axis.upper):.1f}] {axis.unit}", "move the point within the travel")
                    break
        if problem is not None:
            if self.strict:
                raise self.error(i, *problem)
            return None
        return np.array(ext.values, dtype=float)

    def run(self) -> ExternalSchedule:
        schedule = ExternalSchedule(self.tree.home_external(self.placement.name))
        slots = list(self.slots())
        given = {(i, k): self.given(i, t) for i, k, t, _ in slots}
        flat = {(i, k): v for b in self.bound if b.rule.kind == "seam_flat"
                for (i, k), v in self.seam_flat(b, slots, given, schedule.start).items()}
        current = schedule.start.copy()
        for i, k, target, ins in slots:
            value = given[(i, k)]
            if value is None:
                value = current.copy()
                if isinstance(target, CartesianTarget):
                    for b in self.bound:
                        if b.rule.kind == "seam_flat" and (i, k) in flat:
                            value[b.axes] = flat[(i, k)]
                        elif b.rule.kind == "follow_tcp":
                            value[b.axes] = self.follow_tcp(b, i, target, value)
                    value = np.where(np.abs(value - current) < SAME, current, value)
                elif k < len(targets_of(ins)) - 1:  # a SPLINE's joint point: the axes pass it on the way
                    continue
            if k < len(targets_of(ins)) - 1:
                schedule.at_point[(i, k)] = value
            else:
                schedule.at_move[i] = value
            current = value
        schedule.issues = self.issues
        return schedule

    # -- follow the TCP ----------------------------------------------------------------------------------

    def follow_tcp(self, b: _Bound, i: int, target: CartesianTarget, values: np.ndarray) -> float:
        (k,) = b.axes
        axis = self.axes[k]
        known = target.frame == WORLD or self.cell.has_frame(target.frame) or self.cell.has_mechanism(target.frame)
        if not known:
            return float(values[k])  # the planner says so at the move
        at = values.copy()
        tcp = self.tree.frame_matrix(target.frame, self.tree.axes_of(self.placement.name, at)) @ target.pose.matrix
        at[k] = 0.0
        b0 = self.tree.robot_base(self.placement.name, self.tree.axes_of(self.placement.name, at))[:3, 3]
        at[k] = 1.0
        b1 = self.tree.robot_base(self.placement.name, self.tree.axes_of(self.placement.name, at))[:3, 3]
        d = b1 - b0
        scale = float(np.linalg.norm(d))
        value = (float((tcp[:3, 3] - b0) @ d) / scale - b.rule.offset) / scale
        if not axis.lower <= value <= axis.upper:
            clamped = min(max(value, axis.lower), axis.upper)
            self.warn(i, f"follow the TCP: {axis.name} ({axis.mechanism}) would be {axis.to_display(value):.1f} "
                         f"{axis.unit}, beyond its travel [{axis.to_display(axis.lower):.1f}, "
                         f"{axis.to_display(axis.upper):.1f}] {axis.unit}: clamped to {axis.to_display(clamped):.1f} "
                         f"{axis.unit}")
            value = clamped
        return value

    # -- keep the seam flat ------------------------------------------------------------------------------

    def seam_flat(self, b: _Bound, slots, given, start) -> dict[tuple[int, int], np.ndarray]:
        """The positioner's values at each target the rule governs (see the module text)."""
        rule, frame = b.rule, b.rule.frame
        mech_axes = [self.axes[k] for k in b.axes]
        seq: list[_Slot] = []
        previous_pose, previous_move = None, None
        cache: dict = {}
        for i, k, target, ins in slots:
            ext = given[(i, k)]
            pose = None
            if isinstance(target, CartesianTarget) and self.tree.moves(target.frame) == b.mechanism:
                # both on the mechanism: the same at any axis values
                pose = self.cell.express(target.pose, frame, target.frame, tree=self.tree).matrix
            if ext is not None:
                slot = _Slot(i, k, [ext[b.axes]], pose)
            elif pose is not None:
                key = pose.round(12).tobytes()
                if key not in cache:
                    cache[key] = self.flat_candidates(b, mech_axes, pose)
                candidates, miss = cache[key]
                reached = [c for c in candidates if self.reaches(ins, target, start, b, c)]
                slot = _Slot(i, k, reached or candidates, pose, miss=miss)
            else:
                previous_pose, previous_move = None, i
                continue
            if pose is not None and previous_pose is not None and isinstance(ins, (Lin, Circ, Spline)) and (
                    previous_move == i or self._only_logic_between(previous_move, i)):
                slot.path = self._path(ins, frame, previous_pose, pose)
            seq.append(slot)
            previous_pose, previous_move = pose, i
        if not seq:
            return {}
        choice = self._choose(b, mech_axes, seq, np.asarray(start)[b.axes])
        out = {}
        for slot, value in zip(seq, choice):
            if given[(slot.move, slot.k)] is None:
                out[(slot.move, slot.k)] = value
                if slot.miss is not None:
                    names = " ".join(a.name for a in mech_axes)
                    nearest = ", ".join(f"{a.name} {a.to_display(v):.1f} {a.unit}" for a, v in zip(mech_axes, value))
                    self.warn(slot.move, f"keep the seam flat (frame {frame}): no {names} within their limits put "
                                         f"the torch down with the seam level at this target; the nearest, {nearest}, "
                                         f"has the torch {math.degrees(slot.miss[0]):.1f} deg from down and the seam "
                                         f"{math.degrees(slot.miss[1]):.1f} deg from level")
        return out

    def reaches(self, ins, target: CartesianTarget, values: np.ndarray, b: _Bound, c: np.ndarray) -> bool:
        """Can the arm take `target` with the rule's mechanism at c (the other axes at `values`)?"""
        if not hasattr(self, "robot"):
            from olp.robot.library import load_robot

            self.robot = load_robot(self.placement.model)
            self.tool_matrices = {t.name: t.tcp.matrix for t in self.cell.tools}
        ext = np.array(values, dtype=float)
        ext[b.axes] = c
        axes = self.tree.axes_of(self.placement.name, ext)
        tool = self.tool_matrices.get(getattr(ins, "tool", None), np.eye(4))
        tcp = self.cell.express(target.pose, self.placement.name, target.frame, axes, tree=self.tree)
        flange = flange_of(tcp.matrix, tool)
        return bool(self.robot.ik(flange))

    def _only_logic_between(self, a: int | None, b: int) -> bool:
        if a is None:
            return False
        return all(not targets_of(ins) for ins in self.instructions[a + 1:b])

    def _path(self, ins, frame: str, start: np.ndarray, end: np.ndarray):
        """The move's TCP path in the rule's `frame` when it is a LIN, a CIRC with its auxiliary point
        on the same mechanism, or a SPLINE's stretch between two points (taken as a line)."""
        from olp.motion.circ import ArcPath
        from olp.motion.lin import LinePath

        try:
            if isinstance(ins, Circ):
                via = self.point(ins.via)
                if not isinstance(via, CartesianTarget) or self.tree.moves(via.frame) != self.tree.moves(frame):
                    return None
                via_in_frame = self.cell.express(via.pose, frame, via.frame, tree=self.tree).position
                return ArcPath(start, via_in_frame, end, ins.orientation, getattr(ins, "angle", None))
            if isinstance(ins, (Lin, Spline)):
                return LinePath(start, end, ins.orientation if ins.orientation != "joint" else "slerp")
        except Exception:  # no circle through the points: the planner says so at the move
            return None
        return None

    def rotations(self, b: _Bound, x: np.ndarray) -> np.ndarray:
        """The rule frame's rotations in world (N, 3, 3) at the mechanism's values x (N, n), batched."""
        from olp.robot.batch import flange_poses

        mounted = self.tree.mechanisms[b.mechanism]
        if "rel" not in b.__dict__:
            b.rel = self.cell.express(Pose(), b.mechanism, b.rule.frame, tree=self.tree).matrix  # in the mount
        return (mounted.base @ flange_poses(mounted.chain, np.atleast_2d(x)) @ b.rel)[:, :3, :3]

    def flat_candidates(self, b: _Bound, mech_axes, pose: np.ndarray):
        """(candidates, None) where the rule is met; ([the best], (torch, seam) rad) where not.
        A grid over the axes (one turn of each turning axis) finds the basins, least squares
        refines the best few, their turns by whole revolutions within the limits are candidates."""
        from scipy.optimize import least_squares

        torch, tangent = pose[:3, 2], self.tangent(b.rule, pose[:3, 3])
        if tangent is None:
            return [np.array([a.home for a in mech_axes])], (math.pi, math.pi)

        def residuals(x):
            r = self.rotations(b, x)
            return np.concatenate([r @ torch - DOWN, (r @ tangent)[:, 2:]], axis=1)

        grids = []
        for a in mech_axes:
            if a.prismatic or a.upper - a.lower <= 2 * math.pi:
                grids.append(np.linspace(a.lower, a.upper, 25))
            else:
                grids.append(np.linspace(-math.pi, math.pi, 25))
        mesh = np.array(np.meshgrid(*grids, indexing="ij"))
        cost = np.sum(residuals(mesh.reshape(len(mech_axes), -1).T) ** 2, axis=1).reshape(mesh.shape[1:])
        minima = np.ones(cost.shape, dtype=bool)  # no grid neighbour lower
        for axis in range(cost.ndim):
            for step in (1, -1):
                shifted = np.roll(cost, step, axis=axis)
                edge = [slice(None)] * cost.ndim
                edge[axis] = 0 if step == 1 else -1
                shifted[tuple(edge)] = np.inf
                minima &= cost <= shifted
        order = [idx for idx in np.argsort(cost, axis=None) if minima.flat[idx]][:8]
        order = order[:1] + [idx for idx in order[1:] if cost.flat[idx] < BASIN]
        found, best = [], None
        for idx in order:
            x0 = mesh.reshape(len(mech_axes), -1)[:, idx]
            x = least_squares(lambda v: residuals(v)[0], x0, xtol=1e-13, ftol=1e-13, gtol=1e-13).x
            miss = self.miss(b, torch, tangent, x)
            if best is None or sum(miss) < sum(best[1]):
                best = (x, miss)
            if max(miss) <= MET:
                found += self.turns(mech_axes, x)
        unique = []
        for x in found:
            if not any(np.max(np.abs(x - u)) < 1e-6 for u in unique):
                unique.append(x)
        if unique:
            return unique, None
        x = np.clip(best[0], [a.lower for a in mech_axes], [a.upper for a in mech_axes])
        return [x], self.miss(b, torch, tangent, x)

    def miss(self, b: _Bound, torch, tangent, x) -> tuple[float, float]:
        r = self.rotations(b, x)[0]
        down = math.acos(float(np.clip(-(r @ torch)[2], -1.0, 1.0)))
        level = math.asin(float(np.clip(abs((r @ tangent)[2]), 0.0, 1.0)))
        return down, level

    @staticmethod
    def turns(mech_axes, x) -> list[np.ndarray]:
        """x and its turns by whole revolutions of the turning axes, within the limits."""
        options = []
        for a, v in zip(mech_axes, x):
            if a.prismatic:
                options.append([v] if a.lower - 1e-9 <= v <= a.upper + 1e-9 else [])
                continue
            base = v - 2 * math.pi * math.floor((v - a.lower) / (2 * math.pi))
            options.append([base + 2 * math.pi * n for n in range(8) if base + 2 * math.pi * n <= a.upper + 1e-9])
        grid = np.array(np.meshgrid(*options, indexing="ij")).reshape(len(mech_axes), -1).T if all(options) else []
        return [np.array(g) for g in grid]

    @staticmethod
    def tangent(rule, position: np.ndarray) -> np.ndarray | None:
        axis = UNIT[rule.axis]
        if rule.seam == "line":
            return axis
        t = np.cross(axis, position)
        n = float(np.linalg.norm(t))
        return None if n < 1e-9 else t / n

    def _choose(self, b: _Bound, mech_axes, seq: list[_Slot], start: np.ndarray) -> list[np.ndarray]:
        """The candidate of each slot: least travel, the seam flat along the paths between them."""
        home = np.array([a.home for a in mech_axes])

        def near(c):
            return NEAR_HOME * float(np.sum(np.abs(c - home)))

        costs = [np.array([float(np.sum(np.abs(c - start))) + near(c) for c in seq[0].candidates])]
        back = []
        for j in range(1, len(seq)):
            here, before = seq[j], seq[j - 1]
            table = np.empty((len(before.candidates), len(here.candidates)))
            for p, a in enumerate(before.candidates):
                for q, c in enumerate(here.candidates):
                    table[p, q] = costs[-1][p] + float(np.sum(np.abs(c - a))) + near(c) + self.off_path(b, here, a, c)
            back.append(np.argmin(table, axis=0))
            costs.append(np.min(table, axis=0))
        pick = [int(np.argmin(costs[-1]))]
        for j in range(len(seq) - 2, -1, -1):
            pick.append(int(back[j][pick[-1]]))
        pick.reverse()
        return [slot.candidates[p] for slot, p in zip(seq, pick)]

    def off_path(self, b: _Bound, slot: _Slot, a: np.ndarray, c: np.ndarray) -> float:
        if slot.path is None:
            return 0.0
        u = np.array([0.25, 0.5, 0.75])
        positions, rotations = slot.path.positions(u), slot.path.rotations(u)
        penalty = 0.0
        for uk, p, r in zip(u, positions, rotations):
            tangent = self.tangent(b.rule, p)
            if tangent is None:
                continue
            if max(self.miss(b, r[:, 2], tangent, a + uk * (c - a))) > ON_PATH:
                penalty += PATH_PENALTY
        return penalty


def rule_tangent(rule, position) -> np.ndarray | None:
    """The seam's unit tangent at `position` (in the rule's frame), None on a circle's axis."""
    return _Resolver.tangent(rule, np.asarray(position, dtype=float))


__all__ = ["ExternalSchedule", "resolve_external", "rule_tangent"]
