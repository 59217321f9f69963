"""Planning with external axes: a robot on a track, a workpiece on a turntable or positioner.

A robot whose placement names mechanisms (`RobotPlacement.external_mechanisms`) has external axes
E1..En (`olp.cell.kinematics`). Their values at each target come from `olp.motion.external_rules`:
the target's `ext`, else the program's rule (follow the TCP, keep the seam flat), else the values
the moves before left ("fixed"). The program is planned in runs:

- moves between which the external axes stand still are planned by the ordinary planner, with the
  frames and the robot base where the mechanisms stand (blends, timing and events as always);
- a move that moves external axes is coordinated:
  * PTP: the arm's and the external axes' joints on one straight line in joint space, fully
    synchronised (olp.motion.profiles: the same acceleration and cruise times, so they start and
    end together);
  * LIN, CIRC and SPLINE: the TCP on the line, arc or spline (and its orientation) in the target's
    frame: relative to the workpiece when that frame is mounted on a mechanism (it moves with the
    positioner), in world otherwise (the track moves the robot under a TCP that stays on its world
    line); the external axes move linearly with the path fraction (a SPLINE: through its points'
    own or rule values at their fractions of the path, by a monotone cubic), and the arm is solved
    by IK at every trajectory sample against the frame and base where the mechanisms are at that
    instant. The path fraction follows a trapezoid limited by the programmed speed and
    acceleration along the path, the external axes' speeds and accelerations and the arm's axis
    speeds. A CIRC's auxiliary point and a SPLINE's points must be poses in the target's frame (or
    one moving with it);
  * zones: LIN, CIRC and SPLINE moves joined by zones, in one frame with one tool, are planned as
    one coordinated path when one of them moves the external axes (a move whose axes stand still
    joins too): each corner is rounded as olp.motion.blending rounds the robot's (the quintic
    cross-fade from where the TCP enters the zone's sphere to where it leaves it, orientations
    slerped, so the blend stays in the sphere relative to the workpiece), the external axes
    cross-faded with the same weight; one speed profile runs along the whole path at the slowest
    of the moves' speeds. A zone larger than half a move is cut to it with a warning. PTPs joined
    by zones, one of them moving the external axes, are one synchronised motion in the joint
    space of arm and external axes, each corner cross-faded as the robot's PTP blends are (inside
    the zone's sphere round the corner, in the corner target's frame; shrunk until it fits; a
    C_PTP fraction as in olp.motion.blending), paced by one profile. Not blended (exact stop, a
    warning saying why): a PTP into a path move or back, a change of tool or of the path's frame,
    an instruction between the moves.

The Trajectory carries the external axes' values per sample (`ext`, SI) and their names, and per
move the values at its target (`target_ext`: a blended corner's own, which the posts write). As the
ordinary planner, it records the joints at every target slot (`Trajectory.solutions`, with their
configuration code): a CIRC's auxiliary point and a SPLINE's inner points where the coordinated path
passes them (the path pose there with the external axes there, solved on the configuration of the
joints interpolated there), a move's end where it stops (a blended corner: solved at the corner).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from olp.cell.model import WORLD
from olp.issues import Issue
from olp.motion.base import ResolvedTarget
from olp.motion.errors import ConfigurationChange, MotionError, NoIkSolution, instruction_label
from olp.geometry import CollinearPointsError, flange_of
from olp.motion.circ import MIN_RADIUS, ArcPath
from olp.motion.errors import CircleTooSmall, CollinearCircle
from olp.motion.external_rules import resolve_external
from olp.motion.lin import LinePath
from olp.motion.profiles import JointProfilePtp, trapezoid
from olp.motion.ptp import target_joints
from olp.motion.resolve import TargetResolver
from olp.motion.timing import sample_times
from olp.motion.trajectory import Blend, JointSolution, Segment, Trajectory
from olp.program.instructions import Circ, Lin, Ptp, Spline, keyword, targets_of
from olp.program.targets import CartesianTarget, JointTarget, PointRef

MOVE_TOLERANCE = 1e-9  # m or rad: external axes closer than this stand still
IK_JUMP = math.radians(20.0)  # rad between two samples: the arm would flip configuration


def has_external_axes(cell, placement) -> bool:
    return cell is not None and bool(placement.external_mechanisms)


def plan_external(program, cell, robot, placement, *, override: float = 1.0, start=None, ext_start=None,
                  options=None) -> Trajectory:
    """Plan `program` for a robot with external axes (see the module text). `start`: arm joints
    (default home); `ext_start`: external axis values, SI (default the mechanisms' home)."""
    from olp.motion.options import MotionOptions

    return _ExternalPlanner(program, cell, robot, placement, override, options or MotionOptions()).run(
        start, ext_start)


def move_external_values(program, cell, placement) -> dict[int, np.ndarray]:
    """Per move instruction, the external axis values at its target (SI): the target's ext, else
    the program's rule, else the values the moves before left (from the mechanisms' home;
    `olp.motion.external_rules`). For checks that resolve targets without planning (reach) and
    the posts; a wrong value or rule is passed over here (the planner reports it)."""
    return resolve_external(program, cell, placement, strict=False).at_move


def external_values(program, cell, placement) -> tuple[dict[int, np.ndarray], dict[tuple[int, int], np.ndarray]]:
    """(`move_external_values`, the values at every SPLINE's inner points: (move, slot) -> SI) for
    the posts without a plan. An inner point without values of its own or from a rule gets them
    between its neighbours' in proportion to the chord lengths (the planned path has them at the
    points' arc-length fractions: Trajectory.slot_ext)."""
    schedule = resolve_external(program, cell, placement, strict=False)
    slots, before = {}, schedule.start
    for i, ins in enumerate(program.instructions):
        if i not in schedule.at_move:
            continue
        if isinstance(ins, Spline):
            points = [program.resolve(t) for t in ins.targets]
            known = [before] + [schedule.at_point.get((i, k)) for k in range(len(points) - 1)] + [schedule.at_move[i]]
            where = [np.zeros(3)] + [p.pose.position if isinstance(p, CartesianTarget) else None for p in points]
            if all(w is not None for w in where[1:]):
                where[0] = where[1]  # the start's pose is the arm's: the first chord counts from point 1
                run = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(np.array(where), axis=0), axis=1))])
            else:
                run = np.arange(len(known), dtype=float)
            have = [k for k, v in enumerate(known) if v is not None]
            for k in range(len(points) - 1):
                value = known[k + 1]
                if value is None:
                    value = np.array([np.interp(run[k + 1], run[have], [known[h][a] for h in have])
                                      for a in range(len(before))])
                slots[(i, k)] = value
        before = schedule.at_move[i]
    return schedule.at_move, slots


def resolver_at(cell, placement, robot, ext, points=None) -> TargetResolver:
    """The ordinary resolver with frames and the robot base where external axes `ext` put them."""
    from olp.geometry import Pose

    tree = cell.kinematics()
    axes = tree.axes_of(placement.name, ext)
    frames = {f.name: Pose.from_matrix(tree.frame_matrix(f.name, axes)) for f in cell.frames}
    tools = {t.name: t.tcp for t in cell.tools}
    return TargetResolver(robot, points, tools, frames, Pose.from_matrix(tree.robot_base(placement.name, axes)))


class _ExternalPlanner:
    def __init__(self, program, cell, robot, placement, override, options) -> None:
        self.program, self.cell, self.robot, self.placement = program, cell, robot, placement
        self.override, self.options = override, options
        self.tree = cell.kinematics()
        self.axes = self.tree.external_axes(placement.name)
        self.instructions = list(program.instructions)
        self.tools = {t.name: t.tcp for t in cell.tools}
        self.pieces: list[tuple[list[int], Trajectory, np.ndarray]] = []  # (global indices, piece, ext)
        self.schedule = resolve_external(program, cell, placement)
        self.warnings: list[Issue] = list(self.schedule.issues)

    # -- resolving at given external axis values ---------------------------------------------------

    def mechanism_axes(self, ext) -> dict:
        return self.tree.axes_of(self.placement.name, ext)

    def base(self, ext) -> np.ndarray:
        return self.bases(np.asarray(ext, dtype=float)[None])[0]

    def frame(self, name: str, ext) -> np.ndarray:
        return self.frames(name, np.asarray(ext, dtype=float)[None])[0]

    # batched: the same as CellTree.robot_base / frame_matrix for many external axis values (N, n)

    def _mounts(self, mechanism: str, ext: np.ndarray) -> np.ndarray:
        from olp.robot.batch import flange_poses

        mounted = self.tree.mechanisms[mechanism]
        idx = [k for k, a in enumerate(self.axes) if a.mechanism == mechanism]
        if not idx:  # not one of this robot's: at its home
            return np.broadcast_to(mounted.mount(None), (len(ext), 4, 4))
        return mounted.base @ flange_poses(mounted.chain, ext[:, idx])

    def _relative(self, name: str) -> tuple[np.ndarray, str | None]:
        """Frame `name` in the mount of the mechanism it hangs from (or in world, None)."""
        cache = self.__dict__.setdefault("_relatives", {})
        if name not in cache:
            pose, at = np.eye(4), name
            while at != WORLD and at not in self.tree.mechanisms:
                frame = self.cell.frame(at)
                pose, at = frame.pose.matrix @ pose, frame.parent
            cache[name] = (pose, None if at == WORLD else at)
        return cache[name]

    def frames(self, name: str, ext: np.ndarray) -> np.ndarray:
        rel, mechanism = self._relative(name)
        if mechanism is None:
            return np.broadcast_to(rel, (len(ext), 4, 4))
        return self._mounts(mechanism, ext) @ rel

    def bases(self, ext: np.ndarray) -> np.ndarray:
        if "_base" not in self.__dict__:
            self._base = self.placement.base.matrix
        if self.placement.on is None:
            return np.broadcast_to(self._base, (len(ext), 4, 4))
        return self._mounts(self.placement.on, ext) @ self._base

    # between frames, the mechanisms at `ext` (one set (n,) for 4x4 poses, or N sets (N, n) for N
    # poses): the batched, matrix form of Cell.express, base^-1 frame P and frame^-1 W

    def in_base(self, frame: str, ext, poses: np.ndarray) -> np.ndarray:
        """Poses given in `frame` expressed in the robot base."""
        ext = np.asarray(ext, dtype=float)
        if ext.ndim == 1:
            return np.linalg.inv(self.base(ext)) @ self.frame(frame, ext) @ poses
        return np.linalg.inv(self.bases(ext)) @ self.frames(frame, ext) @ poses

    def in_frame(self, frame: str, ext, world: np.ndarray) -> np.ndarray:
        """Poses given in world expressed in `frame`."""
        ext = np.asarray(ext, dtype=float)
        return np.linalg.inv(self.frame(frame, ext) if ext.ndim == 1 else self.frames(frame, ext)) @ world

    def tcp_in(self, frame: str, ext, q, tool: np.ndarray) -> np.ndarray:
        """The TCP of arm joints `q` in `frame` (4x4), the mechanisms at `ext` (one set)."""
        return self.in_frame(frame, ext, self.base(ext)) @ self.robot.fk_matrix(q) @ tool

    def resolver(self, ext) -> TargetResolver:
        """The ordinary resolver with the frames and the robot base where the mechanisms stand."""
        return resolver_at(self.cell, self.placement, self.robot, ext, self.program.points)

    def point(self, target):
        if isinstance(target, PointRef):
            if target.name not in self.program.points:
                raise KeyError(f"unknown point {target.name!r}")
            return self.program.points[target.name]
        return target

    def target_ext(self, i: int, current: np.ndarray) -> np.ndarray:
        """Where the external axes go with move i: its target's ext, else the program's rule, else
        they stay (`olp.motion.external_rules`, which also refuses wrong values at the move)."""
        return self.schedule.at_move.get(i, current)

    def moves_axes(self, i: int, e: np.ndarray, e1: np.ndarray) -> bool:
        """Does move i move the external axes (to its target, or through a SPLINE point's own values)?"""
        values = [e1] + [v for (m, _), v in self.schedule.at_point.items() if m == i]
        return any(np.max(np.abs(v - e), initial=0.0) > MOVE_TOLERANCE for v in values)

    def error(self, i: int, message: str, hint: str | None = None) -> MotionError:
        ins = self.instructions[i]
        return MotionError(message, hint=hint).located(instruction=i, label=instruction_label(ins, i), time=None,
                                                       source=getattr(ins, "source", None))

    # -- the runs ----------------------------------------------------------------------------------

    def run(self, start, ext_start) -> Trajectory:
        q = self.robot.home.copy() if start is None else np.asarray(start, dtype=float)
        e = self.tree.home_external(self.placement.name) if ext_start is None else np.asarray(ext_start, float)
        if start is not None and ext_start is None:  # a cycle starts at its first PTP: the axes there too
            first = next((i for i, ins in enumerate(self.instructions) if targets_of(ins)), None)
            if first is not None and isinstance(self.instructions[first], Ptp):
                e = self.schedule.at_move.get(first, e)
        if e.shape != (len(self.axes),):
            raise ValueError(f"ext_start needs {len(self.axes)} values, got shape {e.shape}")
        run: list[int] = []
        i = 0
        while i < len(self.instructions):
            ins = self.instructions[i]
            if targets_of(ins):
                chain = self.chain(i, e)
                if chain is not None:
                    q = self.flush(run, q, e)
                    run = []
                    self.zone_before(i)
                    blend = self.blended_ptp if isinstance(self.instructions[i], Ptp) else self.blended
                    q, e = blend(chain, q, e)
                    i = chain[-1] + 1
                    continue
                e1 = self.target_ext(i, e)
                if self.moves_axes(i, e, e1):
                    q = self.flush(run, q, e)
                    run = []
                    self.zone_before(i)
                    q = self.coordinated(i, ins, q, e, e1)
                    e = e1
                    i += 1
                    continue
            run.append(i)
            i += 1
        self.flush(run, q, e)
        return self.join()

    def frame_of(self, ins) -> str | None:
        """The frame of a path move's (last) target; None for a joint target."""
        target = self.point(targets_of(ins)[-1])
        return target.frame if isinstance(target, CartesianTarget) else None

    def joins(self, a: int) -> str | None:
        """Why move a does not blend into the move after it as one coordinated motion (None: it does)."""
        ins = self.instructions[a]
        if a + 1 >= len(self.instructions) or not targets_of(self.instructions[a + 1]):
            return "the next instruction is not a move"
        nxt = self.instructions[a + 1]
        if isinstance(ins, Ptp) != isinstance(nxt, Ptp):
            return (f"a {keyword(ins)} and a {keyword(nxt)} do not blend with moving external axes (PTP into PTP "
                    "and LIN, CIRC, SPLINE into each other do)")
        if nxt.tool != ins.tool:
            return "the tool changes"
        if isinstance(ins, Ptp):
            return None
        if self.frame_of(ins) is None or self.frame_of(nxt) != self.frame_of(ins):
            return ("the next move's target is in another frame (the blend is made in one frame moving with its "
                    "mechanism)")
        return None

    def chain(self, i: int, e: np.ndarray) -> list[int] | None:
        """The path moves from i on joined by zones, in one frame with one tool, when one of them
        moves the external axes: they are planned as one coordinated path with rounded corners."""
        members = [i]
        while isinstance(self.instructions[members[-1]], (Ptp, Lin, Circ, Spline)) \
                and _zoned(self.instructions[members[-1]]) and self.joins(members[-1]) is None:
            members.append(members[-1] + 1)
        if len(members) < 2:
            return None
        moving, current = False, e
        for m in members:
            e1 = self.target_ext(m, current)
            moving = moving or self.moves_axes(m, current, e1)
            current = e1
        return members if moving else None

    def zone_before(self, i: int) -> None:
        """The move before a coordinated one (or a blended chain of them) stops exactly."""
        before = next((k for k in range(i - 1, -1, -1) if targets_of(self.instructions[k])), None)
        if before is None or not _zoned(self.instructions[before]):
            return
        if any(w.instruction == before and w.kind == "zone_ignored" for w in self.warnings):
            return  # said already (a coordinated move's own zone)
        why = self.joins(before) if before == i - 1 else "an instruction between them stops the blend"
        self._warn(before, "zone_ignored", f"this move stops exactly: the external axes move with the next move "
                   f"and {why or 'it is planned as a coordinated move'}")

    def _warn(self, i: int, kind: str, message: str) -> None:
        self.warnings.append(Issue("warning", kind, message, i, source=getattr(self.instructions[i], "source", None)))

    def flush(self, run: list[int], q: np.ndarray, e: np.ndarray) -> np.ndarray:
        """Plan a run in which the external axes stand still with the ordinary planner."""
        if not run:
            return q
        from olp.motion.planner import plan_instructions

        try:
            piece = plan_instructions(self.robot, [self.instructions[i] for i in run], q, resolver=self.resolver(e),
                                      override=self.override, options=self.options)
        except MotionError as err:
            if err.instruction is not None and 0 <= err.instruction < len(run):  # the run's index: the program's
                local = err.instruction
                err.message = err.message.replace(f"#{local + 1}", f"#{run[local] + 1}", 1)
                err.args = (err.message,)
                err.instruction = run[local]
            raise
        self.pieces.append((run, piece, np.repeat(e[None], len(piece.t), 0)))
        return piece.q[-1].copy()

    # -- a coordinated move ------------------------------------------------------------------------

    def coordinated(self, i: int, ins, q0: np.ndarray, e0: np.ndarray, e1: np.ndarray) -> np.ndarray:
        if not isinstance(ins, (Ptp, Lin, Circ, Spline)):
            raise self.error(i, f"{keyword(ins)} with moving external axes is not planned yet",
                             "move the external axes with a PTP or LIN before it and keep them still here")
        if _zoned(ins):
            self._warn(i, "zone_ignored", f"a move of the external axes stops exactly here: {self.joins(i)}")
        if ins.tool not in self.tools and ins.tool != "tool0":
            raise self.error(i, f"unknown tool {ins.tool!r}", "check the program against the cell")
        tool = self.tools[ins.tool].matrix if ins.tool in self.tools else np.eye(4)
        target = self.point(targets_of(ins)[-1])
        try:
            slots, inner = {}, []
            if isinstance(ins, Ptp):
                t, q, e = self.ptp(ins, target, tool, q0, e0, e1)
            else:
                t, q, e, slots, inner = self.cartesian(i, ins, target, tool, q0, e0, e1)
        except MotionError as err:
            raise err.located(instruction=i, label=instruction_label(ins, i), time=None,
                              source=getattr(ins, "source", None)) from None
        qd, qdd = _derivatives(t, q)
        piece = Trajectory(t, q, qd, qdd, self.world_tcp(q, e, tool), np.full(len(t), 0),
                           [Segment(0, keyword(ins), 0.0, float(t[-1]), getattr(ins, "source", None))],
                           joint_names=tuple(self.robot.joint_names), robot=self.robot.name,
                           target_joints={0: q[-1].copy()}, slot_ext={(0, k): v for k, v in slots.items()},
                           solutions=self.solutions({0: [*inner, q[-1]]}))
        self.pieces.append(([i], piece, e))
        return q[-1].copy()

    def solutions(self, slots: dict[int, list[np.ndarray]]) -> dict[tuple[int, int], JointSolution]:
        """Trajectory.solutions of a piece: per move (its index in the piece) the joints at each of
        its target slots, in slot order, with their configuration code."""
        return {(k, slot): JointSolution.of(self.robot, q) for k, joints in slots.items()
                for slot, q in enumerate(joints)}

    def passing(self, path, ext_of, frame: str, tool, fractions, guesses) -> list[np.ndarray]:
        """The joints where the coordinated path passes the fractions of `path` (a CIRC's auxiliary
        point, a SPLINE's inner points), as the flat planner's MoveGenerator.joints_at: the path pose
        there (outside [0, 1]: where the path's geometry continues) with the external axes there,
        solved on the configuration of `guesses` (the joints interpolated there), nearest to them."""
        robot, out = self.robot, []
        for f, guess in zip(fractions, guesses):
            at = np.array([float(f)])
            flange = flange_of(self.in_base(frame, ext_of(at), path.matrices(at))[0], tool)
            result = robot.ik(flange, near=guess, branch=robot.branch(guess) if robot.closed_form else None)
            out.append(result.best if result else guess)
        return out

    def blended(self, chain: list[int], q0: np.ndarray, e0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Path moves joined by zones, one of them moving the external axes, as one coordinated path
        (olp.motion.external's module text): each move's path in their frame, each corner rounded
        as the robot's blends are (olp.motion.blending: the quintic cross-fade from where the TCP
        enters the zone's sphere to where it leaves it, orientations slerped), the external axes
        cross-faded with the same weight; one profile along the whole path."""
        first = self.instructions[chain[0]]
        tool = self.tools[first.tool].matrix if first.tool in self.tools else np.eye(4)
        frame = self.frame_of(first)
        parts, ends, current, slot_ext = [], [], e0, {}
        start = self.tcp_in(frame, e0, q0, tool)
        try:
            for m in chain:
                ins = self.instructions[m]
                if ins.tool not in self.tools and ins.tool != "tool0":
                    raise MotionError(f"unknown tool {ins.tool!r}", hint="check the program against the cell")
                e1 = self.target_ext(m, current)
                end = self.point(targets_of(ins)[-1]).pose.matrix
                try:
                    path = self.path(ins, start, end, frame, e1)
                    ext_of, _ = self.ext_along(m, ins, path, current, e1)
                except MotionError as err:
                    raise err.located(instruction=m, label=instruction_label(ins, m), time=None,
                                      source=getattr(ins, "source", None)) from None
                parts.append((path, ext_of))
                ends.append((end, e1))
                slot_ext.update({(len(parts) - 1, k): v for k, v in _inner_slots(ins, path, ext_of).items()})
                start, current = end, e1
        except MotionError as err:
            if err.instruction is None:
                raise self.error(chain[0], err.message, err.hint) from None
            raise
        moves = [self.instructions[m] for m in chain]

        def shrunk(k: int, zone: float, used: float) -> None:
            self._warn(chain[k], "zone_shrunk", f"zone {zone * 1000:.1f} mm is larger than half a move it joins: "
                       f"blended with {used * 1000:.1f} mm")

        path = _BlendedPath(parts, [ins.zone for ins in moves[:-1]], shrunk)
        dense = np.linspace(0.0, 1.0, 801)
        de = np.max(np.abs(np.diff(path.ext(dense), axis=0)), axis=0) / np.diff(dense)[0]
        accelerations = [ins.acceleration for ins in moves if ins.acceleration is not None]
        try:
            t, q, u = self.follow(path, path.ext, de, frame, tool, q0, min(ins.speed for ins in moves),
                                  min(accelerations) if accelerations else None)
        except MotionError as err:
            k = chain[path.owner(np.array([err.fraction or 0.0]))[0]]
            raise err.located(instruction=k, label=instruction_label(self.instructions[k], k), time=None,
                              source=getattr(self.instructions[k], "source", None)) from None
        e = path.ext(u)
        owner = path.owner(u)
        qd, qdd = _derivatives(t, q)
        segments, target_joints, target_ext, t_start, slots = [], {}, {}, 0.0, {}
        for k, ins in enumerate(moves):
            mine = np.flatnonzero(owner == k)
            t_end = float(t[mine[-1]]) if len(mine) else t_start
            if k == len(moves) - 1:
                t_end = float(t[-1])
            segments.append(Segment(k, keyword(ins), t_start, t_end, getattr(ins, "source", None)))
            t_start = t_end
            end, ek = ends[k]
            target_ext[k] = ek.copy()
            if k == len(moves) - 1:
                target_joints[k] = q[-1].copy()
            else:  # the corner the blend rounds: solved there, from where the blend passes it
                near = q[mine[-1]] if len(mine) else q0
                flange = flange_of(self.in_base(frame, ek, end), tool)
                result = self.robot.ik(flange, near=near)
                target_joints[k] = (result.best if result else near).copy()
            part, ext_of = parts[k]
            fractions = _inner_fractions(ins, part, self.point)  # of the move's own path; seeded where
            # the joined path runs there (an inner point inside a zone is not passed: from the blend's end)
            inner = self.passing(part, ext_of, frame, tool, fractions, _interpolated(u, q, path.on_path(k, fractions)))
            slots[k] = [*inner, target_joints[k]]
        blends = [Blend(k, float(np.interp(ua, u, t)), float(np.interp(ub, u, t))) for k, ua, ub in path.blend_spans()]
        piece = Trajectory(t, q, qd, qdd, self.world_tcp(q, e, tool), owner, segments,
                           joint_names=tuple(self.robot.joint_names), robot=self.robot.name,
                           target_joints=target_joints, blends=blends, target_ext=target_ext, slot_ext=slot_ext,
                           solutions=self.solutions(slots))
        self.pieces.append((list(chain), piece, e))
        return q[-1].copy(), ends[-1][1].copy()

    def blended_ptp(self, chain: list[int], q0: np.ndarray, e0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """PTPs joined by zones, one of them moving the external axes, as one synchronised motion
        of the arm and the external axes in joint space: each corner rounded as the robot's PTP
        blends are (olp.motion.blending: the quintic cross-fade in joint space from where the TCP
        enters the zone's sphere round the corner to where it leaves it, the sphere in the corner
        target's frame moving with its mechanism, the zone shrunk until the blend stays in it; a
        C_PTP fraction blends that part of each move's half); the external axes are joints of it
        and blend with the same weight. One profile runs along the whole motion at the slowest of
        the PTPs' velocities, every axis within its speed and acceleration."""
        from olp.motion.blending import MIN_ZONE, SHRINK, SHRINK_TRIES, ZONE_SLACK
        from olp.robot.batch import flange_poses

        moves = [self.instructions[m] for m in chain]
        if moves[0].tool not in self.tools and moves[0].tool != "tool0":
            raise self.error(chain[0], f"unknown tool {moves[0].tool!r}", "check the program against the cell")
        tool = self.tools[moves[0].tool].matrix if moves[0].tool in self.tools else np.eye(4)
        n = self.robot.dof
        xs, q, e, frames, ends = [np.concatenate([q0, e0])], q0, e0, [], []
        for m, ins in zip(chain, moves):
            target = self.point(targets_of(ins)[-1])
            e1 = self.target_ext(m, e)
            try:
                q = target_joints(self.robot, self.target_in_base(target, tool, e1), tool, q)
            except MotionError as err:
                raise err.located(instruction=m, label=instruction_label(ins, m), time=None,
                                  source=getattr(ins, "source", None)) from None
            e = e1
            xs.append(np.concatenate([q, e]))
            frames.append(self.frame_of(ins) or WORLD)
            ends.append((q.copy(), e.copy()))

        def tcp_in(frame: str, x: np.ndarray) -> np.ndarray:
            x = np.atleast_2d(x)
            world = self.bases(x[:, n:]) @ flange_poses(self.robot.chain, x[:, :n]) @ tool
            return self.in_frame(frame, x[:, n:], world)[:, :3, 3]

        path = _JointChain(xs)
        for k, ins in enumerate(moves[:-1]):
            corner = tcp_in(frames[k], xs[k + 1])[0]

            def dist(line: int, u: np.ndarray) -> np.ndarray:
                return np.linalg.norm(tcp_in(frames[k], path.line(line, u)) - corner, axis=1)

            if ins.zone_fraction is not None:
                path.corner(k, 1.0 - ins.zone_fraction / 2.0, ins.zone_fraction / 2.0)
                continue
            radius = ins.zone
            for _ in range(SHRINK_TRIES):
                ua, ub = _crossing_on(lambda u: dist(k, u), radius, False), _crossing_on(lambda u: dist(k + 1, u),
                                                                                        radius, True)
                if radius < MIN_ZONE or ua >= 1.0 or ub <= 0.0:
                    break
                blend = path.blend_points(k, ua, ub, np.linspace(0.0, 1.0, 65))
                if np.linalg.norm(tcp_in(frames[k], blend) - corner, axis=1).max() <= radius + ZONE_SLACK:
                    if radius < ins.zone * (1 - 1e-6):
                        self._warn(chain[k], "zone_shrunk", f"zone shrunk from {1000 * ins.zone:.1f} mm to "
                                   f"{1000 * radius:.1f} mm: the joint-space blend would leave it")
                    path.corner(k, ua, ub)
                    break
                radius *= SHRINK
            else:
                self._warn(chain[k], "zone_ignored", "no joint-space blend of the arm and the external axes fits "
                           "into the zone: the robot stops exactly")
        speed = min(ins.speed for ins in moves)
        accelerations = [ins.acceleration for ins in moves if ins.acceleration is not None]
        v, a = self.limits(min(accelerations) if accelerations else None, speed)
        path.build(v)
        dense = np.linspace(0.0, 1.0, 2001)
        slope = np.abs(np.gradient(path(dense), dense, axis=0))  # dx/du per axis
        rate = float(np.min(v[None] / np.maximum(slope, 1e-12)))
        accel = float(np.min(a[None] / np.maximum(slope, 1e-12)))
        profile = trapezoid(1.0, rate, accel)
        t = sample_times(profile.t_e, self.options.dt)
        u, _, _ = profile.at(t)
        u[-1] = 1.0
        x = path(u)
        x[-1] = xs[-1]
        q, e = x[:, :n], x[:, n:]
        owner = path.owner(u)
        qd, qdd = _derivatives(t, q)
        segments, t_start = [], 0.0
        for k, ins in enumerate(moves):
            mine = np.flatnonzero(owner == k)
            t_end = float(t[-1]) if k == len(moves) - 1 else (float(t[mine[-1]]) if len(mine) else t_start)
            segments.append(Segment(k, keyword(ins), t_start, t_end, getattr(ins, "source", None)))
            t_start = t_end
        blends = [Blend(k, float(np.interp(ua, u, t)), float(np.interp(ub, u, t))) for k, ua, ub in path.blend_spans()]
        piece = Trajectory(t, q, qd, qdd, self.world_tcp(q, e, tool), owner, segments,
                           joint_names=tuple(self.robot.joint_names), robot=self.robot.name,
                           target_joints={k: qk for k, (qk, _) in enumerate(ends)}, blends=blends,
                           target_ext={k: ek for k, (_, ek) in enumerate(ends)},
                           solutions=self.solutions({k: [qk] for k, (qk, _) in enumerate(ends)}))
        self.pieces.append((list(chain), piece, e))
        return q[-1].copy(), ends[-1][1].copy()

    def target_in_base(self, target, tool, e1) -> ResolvedTarget:
        if isinstance(target, JointTarget):
            joints = np.asarray(target.joints, dtype=float)
            return ResolvedTarget(self.robot.fk_matrix(joints) @ tool, joints=joints)
        if not isinstance(target, CartesianTarget):
            raise MotionError(f"cannot resolve a target of type {type(target).__name__}")
        if target.frame != WORLD and not self.cell.has_frame(target.frame) and not self.cell.has_mechanism(target.frame):
            raise MotionError(f"unknown frame {target.frame!r}", hint="check the program against the cell")
        tcp = self.in_base(target.frame, e1, target.pose.matrix)
        hint = None if target.joints_hint is None else np.asarray(target.joints_hint, dtype=float)
        return ResolvedTarget(tcp, branch=target.branch, hint=hint, flags=target.flags)

    def limits(self, acceleration: float | None, speed_fraction: float):
        acc = 1.0 if acceleration is None else acceleration
        v = np.concatenate([self.robot.velocity_limits, [a.velocity for a in self.axes]]) * speed_fraction
        a = np.concatenate([self.robot.acceleration_limits, [a.acceleration for a in self.axes]]) * acc
        return v * self.override, a * self.override**2

    def ptp(self, ins, target, tool, q0, e0, e1):
        """Arm and external axes on one line in joint space, fully synchronised."""
        q1 = target_joints(self.robot, self.target_in_base(target, tool, e1), tool, q0)
        n = self.robot.dof
        v, a = self.limits(ins.acceleration, ins.speed)
        motion = JointProfilePtp(np.concatenate([q0, e0]), np.concatenate([q1, e1]), v, a,
                                 self.options.ptp_profile if self.options.ptp_profile != "jerk" else "trapezoid",
                                 "full")
        t = sample_times(motion.duration, self.options.dt)
        x, _, _ = motion.sample(t)
        x[-1] = np.concatenate([q1, e1])
        return t, x[:, :n], x[:, n:]

    def cartesian(self, i, ins, target, tool, q0, e0, e1):
        """The TCP on a line, arc or spline in the target's frame (moving with its mechanism), IK per sample."""
        if isinstance(target, JointTarget):
            frame = WORLD
            end = self.tcp_in(frame, e1, np.asarray(target.joints, float), tool)
        else:
            frame = target.frame
            end = target.pose.matrix
        start = self.tcp_in(frame, e0, q0, tool)
        path = self.path(ins, start, end, frame, e1)
        ext_of, de = self.ext_along(i, ins, path, e0, e1)
        t, q, u = self.follow(path, ext_of, de, frame, tool, q0, ins.speed, ins.acceleration)
        fractions = _inner_fractions(ins, path, self.point)
        inner = self.passing(path, ext_of, frame, tool, fractions, _interpolated(u, q, fractions))
        return t, q, ext_of(u), _inner_slots(ins, path, ext_of), inner

    def follow(self, path, ext_of, de, frame: str, tool, q0, speed: float, acceleration: float | None):
        """(t, q, u): the path in `frame` with the external axes at ext_of(u), IK per sample, the
        path fraction u on a trapezoid within the speed and acceleration along the path, the external
        axes' and the arm's axis limits."""
        if path.mode == "joint":
            raise MotionError("joint-interpolated orientation with moving external axes is not planned yet",
                              hint="use slerp or constant orientation")
        branch = self.robot.branch(q0) if self.robot.closed_form else None

        def solve(u: np.ndarray, near: np.ndarray, checked: bool = True) -> np.ndarray:
            out, q = np.empty((len(u), self.robot.dof)), near
            ek = ext_of(u)
            flanges = flange_of(self.in_base(frame, ek, path.matrices(u)), tool)
            for k, (uk, flange) in enumerate(zip(u, flanges)):
                result = self.robot.ik(flange, near=q, branch=branch)
                if not result:
                    raise NoIkSolution(f"the robot cannot follow the path with the external axes moving "
                                       f"({result.reason})", fraction=float(uk),
                                       hint="change the external axis values of the target or the path")
                if checked and np.max(np.abs(result.best - q)) > IK_JUMP:
                    raise ConfigurationChange("the arm would change configuration along the coordinated path",
                                              fraction=float(uk), hint="split the move or use PTP")
                out[k] = q = result.best
            return out

        # the path fraction's limits: speed and acceleration along the path, external axes, arm axes
        v_lim, a_lim = self.limits(acceleration, 1.0)
        rates, accels = [], []
        speed = speed * self.override
        acc = (acceleration if acceleration is not None else self.options.path_acceleration) * self.override**2
        if path.length > 1e-9 or path.turning > 1e-9:
            rates.append(speed / path.length)
            accels.append(acc / path.length)
        if path.angle > 1e-9:
            rates.append(self.options.orientation_speed * self.override / path.angle)
        moving = de > MOVE_TOLERANCE
        rates += list(v_lim[self.robot.dof:][moving] / de[moving])
        accels += list(a_lim[self.robot.dof:][moving] / de[moving])
        coarse = np.linspace(0.0, 1.0, max(8, int(math.ceil(max(path.length / self.options.position_step,
                                                                path.angle / self.options.angle_step,
                                                                float(np.max(de, initial=0.0)) / self.options.joint_step)))
                                              + 1))
        qc = solve(coarse, q0)
        dq_du = np.max(np.abs(np.diff(qc, axis=0)), axis=0) / np.diff(coarse)[0]
        arm = dq_du > 1e-12
        rates += list(v_lim[:self.robot.dof][arm] / dq_du[arm])
        accels += list(a_lim[:self.robot.dof][arm] / dq_du[arm])
        profile = trapezoid(1.0, min(rates), min(accels))
        t = sample_times(profile.t_e, self.options.dt)
        u, _, _ = profile.at(t)
        u[-1] = 1.0
        q = solve(u, q0)
        return t, q, u

    def ext_along(self, i: int, ins, path, e0: np.ndarray, e1: np.ndarray):
        """(the external axes as a function of the path fraction, the largest |de/du| per axis).
        LIN and CIRC: linear in the fraction. SPLINE: through the values its points give or its rule
        chooses, at the points' fractions of the path (those without: between their neighbours'),
        by a monotone cubic (PCHIP: no overshoot past the values, so within the limits)."""
        if not isinstance(ins, Spline):
            return (lambda u: e0 + np.asarray(u, dtype=float)[:, None] * (e1 - e0)), np.abs(e1 - e0)
        from scipy.interpolate import PchipInterpolator

        nodes = np.asarray(path.node_fractions, dtype=float)
        n = len(ins.targets)
        known = [e0] + [self.schedule.at_point.get((i, k)) for k in range(n - 1)] + [e1]
        have = [k for k, v in enumerate(known) if v is not None]
        values = np.array([[np.interp(nodes[k], nodes[have], [known[h][a] for h in have])
                            for a in range(len(e0))] if known[k] is None else known[k] for k in range(n + 1)])
        if np.max(np.ptp(values, axis=0), initial=0.0) <= MOVE_TOLERANCE:
            return (lambda u: np.repeat(e0[None], len(np.atleast_1d(u)), 0)), np.zeros_like(e0)
        curve = PchipInterpolator(nodes, values, axis=0)
        dense = np.linspace(0.0, 1.0, 401)
        return (lambda u: curve(np.clip(np.asarray(u, dtype=float), 0.0, 1.0))), \
            np.max(np.abs(curve.derivative()(dense)), axis=0)

    def path(self, ins, start, end, frame: str, e1):
        if isinstance(ins, Lin):
            return LinePath(start, end, ins.orientation)
        if isinstance(ins, Spline):
            return self.spline_path(ins, start, frame, e1)
        via = self.point(ins.via)
        if not isinstance(via, CartesianTarget) or via.frame != frame:
            raise MotionError("with moving external axes the CIRC auxiliary point must be a pose in the target's "
                              f"frame ({frame})", hint="teach the auxiliary point in the target's frame")
        try:
            path = ArcPath(start, via.pose.matrix[:3, 3], end, ins.orientation, ins.angle)
        except CollinearPointsError:
            raise CollinearCircle("start, auxiliary and target point lie on one line or coincide: they define no "
                                  "circle", hint="move the auxiliary point off the line from start to target") from None
        if path.radius < MIN_RADIUS:
            raise CircleTooSmall(f"the circle's radius is {1000 * path.radius:.3f} mm",
                                 hint="spread the three points further apart")
        return path

    def spline_path(self, ins, start, frame: str, e1):
        """The SPLINE through its points in the last point's frame (a point in another frame on
        the same mechanism, or fixed when that one is, is expressed there: their relation is fixed)."""
        from olp.motion.base import ZERO_LENGTH
        from olp.motion.errors import ZeroLengthMove
        from olp.motion.spline import SplinePath

        poses = [start]
        for k, ref in enumerate(ins.targets):
            t = self.point(ref)
            if not isinstance(t, CartesianTarget) or self.tree.moves(t.frame) != self.tree.moves(frame):
                raise MotionError(f"with moving external axes every SPLINE point is a pose in the target's frame "
                                  f"({frame}) or one moving with it; point {k + 1} is not",
                                  hint="teach the spline's points in the workpiece frame")
            poses.append(self.in_frame(frame, e1, self.frame(t.frame, e1)) @ t.pose.matrix)
        poses = np.stack(poses)
        gaps = np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1)
        if np.any(gaps < ZERO_LENGTH):
            k = int(np.flatnonzero(gaps < ZERO_LENGTH)[0])
            where = "the start and point 1" if k == 0 else f"points {k} and {k + 1}"
            raise ZeroLengthMove(f"{where} of the spline coincide", hint="delete the repeated point")
        return SplinePath(poses, ins.orientation, self.options.spline, self.options.bezier_tau)

    def world_tcp(self, q: np.ndarray, e: np.ndarray, tool: np.ndarray) -> np.ndarray:
        from olp.robot.batch import flange_poses

        flanges = flange_poses(self.robot.chain, q) @ tool
        bases = self.bases(np.asarray(e, dtype=float))
        return bases @ flanges

    # -- joining the pieces ------------------------------------------------------------------------

    def join(self) -> Trajectory:
        ts, qs, qds, qdds, tcps, owners, exts = [], [], [], [], [], [], []
        segments, events, blends, warnings = [], [], [], list(self.warnings)
        target_joints, ext_given, slot_ext, solutions = {}, {}, {}, {}
        offset = 0.0
        for indices, piece, ext in self.pieces:
            def glob(k):
                return indices[k] if 0 <= k < len(indices) else (indices[-1] if k >= 0 else -1)
            skip = 1 if ts and len(piece.t) > 1 else 0
            if ts and len(piece.t) == 1:
                skip = 1
            ts.append(offset + piece.t[skip:])
            qs.append(piece.q[skip:])
            qds.append(piece.qd[skip:])
            qdds.append(piece.qdd[skip:])
            tcps.append(piece.tcp[skip:])
            exts.append(ext[skip:])
            owners.append(np.array([glob(int(k)) for k in piece.instruction[skip:]], dtype=int))
            segments += [replace(s, instruction=glob(s.instruction), start=s.start + offset, end=s.end + offset)
                         for s in piece.segments]
            events += [replace(ev, instruction=glob(ev.instruction), time=ev.time + offset) for ev in piece.events]
            blends += [Blend(glob(b.instruction), b.start + offset, b.end + offset) for b in piece.blends]
            warnings += [replace(w, instruction=None if w.instruction is None else glob(w.instruction),
                                 time=None if w.time is None else w.time + offset) for w in piece.warnings]
            target_joints.update({glob(k): v for k, v in piece.target_joints.items()})
            ext_given.update({glob(k): v for k, v in (piece.target_ext or {}).items()})
            slot_ext.update({(glob(k), s): v for (k, s), v in (piece.slot_ext or {}).items()})
            solutions.update({(glob(k), s): v for (k, s), v in piece.solutions.items()})  # runs of the planner
            offset += piece.duration
        t = np.concatenate(ts)
        q = np.vstack(qs)
        tcp = np.concatenate(tcps)
        velocity = np.gradient(tcp[:, :3, 3], t, axis=0) if len(t) > 1 else np.zeros((len(t), 3))
        ext = np.vstack(exts)
        from olp.geometry import Pose

        return Trajectory(t, q, np.vstack(qds), np.vstack(qdds), tcp, np.concatenate(owners),
                          sorted(segments, key=lambda s: (s.start, s.instruction)),
                          sorted(events, key=lambda ev: (ev.time, ev.instruction)), warnings, velocity, blends,
                          tuple(self.robot.joint_names), Pose.from_matrix(self.base(ext[0])), self.robot.name,
                          target_joints, ext=ext, external_axes=self.axes,
                          bases=self.bases(ext).copy() if self.placement.on else None,
                          target_ext={**{i: ext[np.flatnonzero(np.concatenate(owners) == i)[-1]].copy()
                                         for i in target_joints if np.any(np.concatenate(owners) == i)},
                                      **ext_given}, slot_ext=slot_ext, solutions=solutions)


def _zoned(ins) -> bool:
    """Does the move end in a zone (a distance, or a PTP's C_PTP fraction)?"""
    return getattr(ins, "zone", None) is not None or getattr(ins, "zone_fraction", None) is not None


def _crossing_on(dist, radius: float, leaving: bool) -> float:
    """On one half of a move (u in [0.5, 1] entering, [0, 0.5] leaving) the fraction at which
    dist(u) crosses `radius`: where the TCP enters (leaves) the zone's sphere; the half's end when it
    stays inside."""
    u = np.linspace(0.0, 0.5, 65) if leaving else np.linspace(0.5, 1.0, 65)
    outside = np.flatnonzero(dist(u) >= radius)
    if not len(outside):
        return 0.5
    j = int(outside[0]) if leaving else int(outside[-1])
    if (leaving and j == 0) or (not leaving and j == len(u) - 1):
        return float(u[j])
    lo, hi = (u[j - 1], u[j]) if leaving else (u[j], u[j + 1])
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        inside = dist(np.array([mid]))[0] < radius
        if leaving:
            lo, hi = (mid, hi) if inside else (lo, mid)
        else:
            lo, hi = (lo, mid) if inside else (mid, hi)
    return float(hi if leaving else lo)


class _JointChain:
    """Straight lines in the joint space of the arm and the external axes through xs, corners
    rounded by the quintic cross-fade (`corner`, then `build`); u in [0, 1] runs over the stretches
    in proportion to the time their slowest axis needs at full speed (`build(speeds)`), so one
    trapezoid in u keeps each stretch near its synchronised PTP's time."""

    def __init__(self, xs) -> None:
        self.xs = [np.asarray(x, dtype=float) for x in xs]
        self.lo, self.hi, self.corners = [0.0] * (len(xs) - 1), [1.0] * (len(xs) - 1), {}

    def line(self, k: int, u) -> np.ndarray:
        u = np.atleast_1d(np.asarray(u, dtype=float))
        return self.xs[k] + u[:, None] * (self.xs[k + 1] - self.xs[k])

    def blend_points(self, k: int, ua: float, ub: float, s) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        w = _smoothstep(s)[:, None]
        return (1.0 - w) * self.line(k, ua + s * (1.0 - ua)) + w * self.line(k + 1, s * ub)

    def corner(self, k: int, ua: float, ub: float) -> None:
        self.hi[k], self.lo[k + 1], self.corners[k] = ua, ub, (ua, ub)

    def build(self, speeds: np.ndarray) -> None:
        self.stretches = []
        for k in range(len(self.lo)):
            self.stretches.append(("move", k, self.lo[k], self.hi[k]))
            if k in self.corners:
                self.stretches.append(("blend", k, *self.corners[k]))
        lengths, self.arc = [], {}  # arc: blend stretch -> (time fractions, weights s): even pace through it
        for j, (kind, k, a, b) in enumerate(self.stretches):
            s = np.linspace(0.0, 1.0, 2 if kind == "move" else 257)
            pts = self.line(k, a + s * (b - a)) if kind == "move" else self.blend_points(k, a, b, s)
            run = np.concatenate([[0.0], np.cumsum(np.max(np.abs(np.diff(pts, axis=0)) / speeds, axis=1))])
            lengths.append(float(run[-1]))
            if kind == "blend" and run[-1] > 1e-12:
                self.arc[j] = (run / run[-1], s)
        lengths = np.maximum(np.array(lengths), 1e-12)
        self.bounds = np.concatenate([[0.0], np.cumsum(lengths) / np.sum(lengths)])

    def _where(self, u):
        u = np.clip(np.atleast_1d(np.asarray(u, dtype=float)), 0.0, 1.0)
        idx = np.clip(np.searchsorted(self.bounds, u, side="right") - 1, 0, len(self.stretches) - 1)
        return idx, np.clip((u - self.bounds[idx]) / (self.bounds[idx + 1] - self.bounds[idx]), 0.0, 1.0)

    def __call__(self, u) -> np.ndarray:
        idx, local = self._where(u)
        out = np.empty((len(idx), len(self.xs[0])))
        for j in np.unique(idx):
            sel = idx == j
            kind, k, a, b = self.stretches[j]
            if kind == "move":
                out[sel] = self.line(k, a + local[sel] * (b - a))
            else:
                out[sel] = self.blend_points(k, a, b, np.interp(local[sel], *self.arc[j]) if j in self.arc
                                             else local[sel])
        return out

    def owner(self, u) -> np.ndarray:
        idx, local = self._where(u)
        return np.array([self.stretches[j][1] + (1 if self.stretches[j][0] == "blend" and s >= 0.5 else 0)
                         for j, s in zip(idx, local)], dtype=int)

    def blend_spans(self) -> list[tuple[int, float, float]]:
        return [(k, float(self.bounds[j]), float(self.bounds[j + 1]))
                for j, (kind, k, _, _) in enumerate(self.stretches) if kind == "blend"]


def _inner_fractions(ins, path, point) -> list[float]:
    """The path fractions of a move's targets before its last: a CIRC's auxiliary point (by its
    angle on the arc), a SPLINE's inner points."""
    if isinstance(ins, Circ):
        return [path.fraction_of(point(ins.via).pose.matrix[:3, 3])]
    if isinstance(ins, Spline):
        return [float(f) for f in path.node_fractions[1:-1]]
    return []


def _interpolated(u: np.ndarray, q: np.ndarray, fractions) -> list[np.ndarray]:
    """The joints (N, n) of samples at path fractions u (rising), interpolated at each fraction
    (clipped to the samples' range)."""
    out = []
    for f in fractions:
        f = min(max(float(f), float(u[0])), float(u[-1]))
        out.append(np.array([np.interp(f, u, q[:, j]) for j in range(q.shape[1])]))
    return out


def _inner_slots(ins, path, ext_of) -> dict[int, np.ndarray]:
    """A SPLINE's inner points (slot k: 0 .. n-2): the external axes where the path passes them."""
    if not isinstance(ins, Spline):
        return {}
    nodes = np.asarray(path.node_fractions, dtype=float)
    return {k: ext_of(nodes[k + 1:k + 2])[0].copy() for k in range(len(ins.targets) - 1)}


def _smoothstep(s: np.ndarray) -> np.ndarray:
    """The quintic w(s) = 10 s^3 - 15 s^4 + 6 s^5 (w', w'' = 0 at both ends), as olp.motion.blending."""
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


class _BlendedPath:
    """Coordinated path moves in one frame, their corners rounded: u in [0, 1] runs over the
    stretches (a move's own path between the blends at its ends, a blend) in proportion to
    their lengths. `ext(u)`: the external axes, `owner(u)`: the move (0..) a sample belongs to
    (a blend's first half to the move before the corner). A zone is cut to half of the shorter
    move it joins (`shrunk(k, zone, used)` says so)."""

    def __init__(self, parts, zones, shrunk) -> None:
        from olp.motion.blending import MIN_ZONE

        self.parts = parts
        self.mode = "joint" if any(p.mode == "joint" for p, _ in parts) else "slerp"
        lo, hi, corners = [0.0] * len(parts), [1.0] * len(parts), {}
        for k, zone in enumerate(zones):
            a, b = parts[k][0], parts[k + 1][0]
            used = min(zone, 0.5 * a.length, 0.5 * b.length)
            if used < zone - 1e-9:
                shrunk(k, zone, used)
            if used < MIN_ZONE:
                continue
            hi[k], lo[k + 1] = _enters(a, used), _leaves(b, used)
            corners[k] = (hi[k], lo[k + 1])
        self.stretches = []  # (kind, k, from, to)
        for k in range(len(parts)):
            self.stretches.append(("move", k, lo[k], hi[k]))
            if k in corners:
                self.stretches.append(("blend", k, *corners[k]))
        lengths, self.arc = [], {}  # arc: blend stretch -> (length fractions, weights s) to run it at even speed
        for j, (kind, k, a, b) in enumerate(self.stretches):
            if kind == "move":
                lengths.append(parts[k][0].length * (b - a))
            else:
                s = np.linspace(0.0, 1.0, 257)
                pts = self._blend(k, a, b, s)[0]
                run = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
                lengths.append(float(run[-1]))
                if run[-1] > 1e-12:
                    self.arc[j] = (run / run[-1], s)
        lengths = np.maximum(np.array(lengths), 1e-9)
        self.length = float(np.sum(lengths))
        self.bounds = np.concatenate([[0.0], np.cumsum(lengths) / self.length])
        self.angle = float(sum(p.angle for p, _ in parts))
        self.turning = float(sum(getattr(p, "turning", 0.0) for p, _ in parts))

    def _blend(self, k: int, ua: float, ub: float, s: np.ndarray):
        from scipy.spatial.transform import Rotation

        (a, ea), (b, eb) = self.parts[k], self.parts[k + 1]
        w = _smoothstep(s)
        sa, sb = ua + s * (1.0 - ua), s * ub
        positions = (1.0 - w)[:, None] * a.positions(sa) + w[:, None] * b.positions(sb)
        ra, rb = Rotation.from_matrix(a.rotations(sa)), Rotation.from_matrix(b.rotations(sb))
        rotations = (ra * Rotation.from_rotvec((ra.inv() * rb).as_rotvec() * w[:, None])).as_matrix()
        ext = (1.0 - w)[:, None] * ea(sa) + w[:, None] * eb(sb)
        return positions, rotations, ext

    def _where(self, u):
        u = np.clip(np.atleast_1d(np.asarray(u, dtype=float)), 0.0, 1.0)
        idx = np.clip(np.searchsorted(self.bounds, u, side="right") - 1, 0, len(self.stretches) - 1)
        local = (u - self.bounds[idx]) / (self.bounds[idx + 1] - self.bounds[idx])
        return idx, np.clip(local, 0.0, 1.0)

    def _evaluate(self, u):
        idx, local = self._where(u)
        n = len(idx)
        positions, rotations = np.empty((n, 3)), np.empty((n, 3, 3))
        ext = np.empty((n, len(self.parts[0][1](np.zeros(1))[0])))
        for j in np.unique(idx):
            sel = idx == j
            kind, k, a, b = self.stretches[j]
            if kind == "move":
                path, ext_of = self.parts[k]
                s = a + local[sel] * (b - a)
                positions[sel], rotations[sel], ext[sel] = path.positions(s), path.rotations(s), ext_of(s)
            else:
                s = local[sel] if j not in self.arc else np.interp(local[sel], *self.arc[j])
                positions[sel], rotations[sel], ext[sel] = self._blend(k, a, b, s)
        return positions, rotations, ext

    def positions(self, u):
        return self._evaluate(u)[0]

    def rotations(self, u):
        return self._evaluate(u)[1]

    def matrices(self, u) -> np.ndarray:
        positions, rotations, _ = self._evaluate(u)
        out = np.zeros((len(positions), 4, 4))
        out[:, :3, :3], out[:, :3, 3], out[:, 3, 3] = rotations, positions, 1.0
        return out

    def ext(self, u) -> np.ndarray:
        return self._evaluate(u)[2]

    def owner(self, u) -> np.ndarray:
        idx, local = self._where(u)
        kinds = [(kind, k) for kind, k, _, _ in self.stretches]
        return np.array([k if kind == "move" or s < 0.5 else k + 1 for (kind, k), s in
                         zip((kinds[j] for j in idx), local)], dtype=int)  # half the blend's length each

    def blend_spans(self) -> list[tuple[int, float, float]]:
        """(move before the corner, u where the blend starts, u where it ends)."""
        return [(k, float(self.bounds[j]), float(self.bounds[j + 1]))
                for j, (kind, k, _, _) in enumerate(self.stretches) if kind == "blend"]

    def on_path(self, k: int, fractions) -> list[float]:
        """u of the joined path where move k's own path is at `fractions` of it (clipped to the
        stretch it runs between its blends)."""
        j = next(j for j, (kind, m, _, _) in enumerate(self.stretches) if kind == "move" and m == k)
        _, _, a, b = self.stretches[j]
        lo, hi = self.bounds[j], self.bounds[j + 1]
        return [float(lo + (min(max(f, a), b) - a) / (b - a) * (hi - lo)) if b > a else float(lo) for f in fractions]


def _enters(path, zone: float) -> float:
    """The last fraction of `path` at which its TCP is `zone` from its end (it enters the sphere)."""
    u = np.linspace(0.0, 1.0, 257)
    d = np.linalg.norm(path.positions(u) - path.positions(np.ones(1)), axis=1)
    outside = np.flatnonzero(d >= zone)
    if not len(outside):
        return 0.0
    j = int(outside[-1])
    lo, hi = u[j], u[min(j + 1, len(u) - 1)]
    end = path.positions(np.ones(1))[0]
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if np.linalg.norm(path.positions(np.array([mid]))[0] - end) >= zone else (lo, mid)
    return float(lo)


def _leaves(path, zone: float) -> float:
    """The first fraction of `path` at which its TCP is `zone` from its start (it leaves the sphere)."""
    u = np.linspace(0.0, 1.0, 257)
    start = path.positions(np.zeros(1))[0]
    d = np.linalg.norm(path.positions(u) - start, axis=1)
    outside = np.flatnonzero(d >= zone)
    if not len(outside):
        return 1.0
    j = int(outside[0])
    lo, hi = u[max(j - 1, 0)], u[j]
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if np.linalg.norm(path.positions(np.array([mid]))[0] - start) >= zone else (mid, hi)
    return float(hi)


def _derivatives(t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if len(t) < 2:
        return np.zeros_like(q), np.zeros_like(q)
    qd = np.gradient(q, t, axis=0)
    qd[0] = qd[-1] = 0.0
    qdd = np.gradient(qd, t, axis=0)
    return qd, qdd


__all__ = ["external_values", "has_external_axes", "move_external_values", "plan_external", "resolver_at"]
