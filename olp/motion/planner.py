"""Plan a whole program: targets resolved through the cell, moves generated, blended and timed.

    traj = plan(program, cell)                       # the cell gives robot, tools and frames
    traj = plan_instructions(robot, [Ptp(...), Lin(...)], start=q0)   # no cell: pendant, tests

Targets are resolved by `olp.motion.resolve` (frames, tools, robot base). Moves that end in a zone
are chained with the next move (unless a WAIT or WAIT FOR stops the advance run, or the tool
changes); a chain is timed as one path. Outputs, gripper actions and comments become events at
the time the motion before them ends (or enters its zone); WAIT FOR takes no time in simulation.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from olp.motion.base import MoveRequest
from olp.motion.blending import chain_pieces, wants_blend
from olp.motion.circ import CircGenerator
from olp.issues import Issue
from olp.motion.errors import MotionError, ZeroLengthMove, instruction_label
from olp.motion.lin import LinGenerator
from olp.motion.options import MotionOptions
from olp.motion.ptp import PtpGenerator
from olp.motion.resolve import TargetResolver
from olp.motion.spline import SplineGenerator
from olp.motion.timing import sample_times, time_chain, time_ptp
from olp.motion.trajectory import Blend, Event, JointSolution, Segment, Trajectory
from olp.program.instructions import (
    Circ, Comment, Gripper, Lin, Ptp, SetOutput, Spline, Wait, WaitInput, keyword, targets_of,
)
from olp.robot.batch import tcp_jacobian

GENERATORS = {Ptp: PtpGenerator, Lin: LinGenerator, Circ: CircGenerator, Spline: SplineGenerator}
EVENT_KINDS = {SetOutput: "output", WaitInput: "input", Gripper: "gripper", Comment: "comment"}


def plan(program, cell=None, robot=None, override: float = 1.0, start=None,
         options: MotionOptions | None = None, progress=None) -> Trajectory:
    """Plan `program` in `cell` (robot placement, tools, frames). Without a cell, `robot` is needed
    and world is the robot base. `start`: joints at the start (default: the robot's home).
    `progress(fraction)`, if given, is called before each instruction (a caller may raise from it
    to stop the planning)."""
    placement = None
    if cell is not None:
        placement = cell.robot(program.robot)
        if robot is None:
            from olp.robot.library import load_robot

            robot = load_robot(placement.model)
    if robot is None:
        raise ValueError("plan() needs a cell or a robot")
    if placement is not None and placement.external_mechanisms:  # a track, a positioner: olp.motion.external
        from olp.motion.external import plan_external

        return plan_external(program, cell, robot, placement, override=override, start=start, options=options)
    if cell is not None:
        resolver = TargetResolver.from_cell(robot, program, cell, placement)
    else:
        resolver = TargetResolver(robot, program.points)
    return plan_instructions(robot, program.instructions, start, resolver=resolver, override=override,
                             options=options, progress=progress)


def plan_instructions(robot, instructions, start=None, *, resolver: TargetResolver | None = None,
                      override: float = 1.0, options: MotionOptions | None = None, progress=None) -> Trajectory:
    """Plan a list of instructions from joints `start` (default home)."""
    if not (math.isfinite(override) and 0.0 < override <= 1.0):
        raise ValueError(f"override must be in (0, 1], not {override!r}")
    q = robot.home.copy() if start is None else np.asarray(start, dtype=float)
    if q.shape != (robot.dof,):
        raise ValueError(f"start joints need {robot.dof} values, got shape {q.shape}")
    return _Planner(robot, list(instructions), resolver or TargetResolver(robot), override,
                    options or MotionOptions()).run(q, progress)


class _Planner:
    def __init__(self, robot, instructions, resolver, override, options) -> None:
        self.robot, self.instructions, self.resolver = robot, instructions, resolver
        self.override, self.options = override, options
        self.parts: list[tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        self.time = 0.0
        self.segments: dict[int, tuple[float, float]] = {}
        self.events: list[Event] = []
        self.blends: list[Blend] = []
        self.warnings: list[Issue] = []
        self.chain = []  # MovePaths waiting to be timed together
        self.pending = []  # (instruction index, move index it follows) for events inside a chain
        self.tools: dict[int, np.ndarray] = {}
        self.slot_joints: dict[tuple[int, int], np.ndarray] = {}  # (instruction, slot) -> joints there

    # -- the instruction loop ------------------------------------------------------------------

    def run(self, q, progress=None) -> Trajectory:
        self.q = q
        count = max(1, len(self.instructions))
        for i, ins in enumerate(self.instructions):
            if progress is not None:
                progress(i / count)
            if type(ins) in GENERATORS:
                self._move(i, ins)
            elif isinstance(ins, Wait):
                self._flush()
                self._still(i, ins.seconds)
            elif type(ins) in EVENT_KINDS:
                if isinstance(ins, WaitInput):
                    self._flush()
                if self.chain:
                    self.pending.append((i, self.chain[-1].index))
                else:
                    self._event(i, self.time)
            else:
                raise TypeError(f"instruction {i + 1} has unknown type {type(ins).__name__}")
        self._flush()
        return self._trajectory()

    def _locate(self, error: MotionError, i: int) -> MotionError:
        ins = self.instructions[i]
        return error.located(instruction=i, label=instruction_label(ins, i), time=self.time,
                             source=getattr(ins, "source", None))

    def _move(self, i: int, ins) -> None:
        try:
            tool = self.resolver.tool(ins.tool)
            targets = tuple(self.resolver.resolve(t, tool) for t in targets_of(ins))
        except (KeyError, ValueError) as err:
            message = err.args[0] if err.args else str(err)
            raise self._locate(MotionError(message, hint="check the program against the cell"), i) from None
        if self.chain and tool is not self.chain[-1].tool and not np.allclose(tool, self.chain[-1].tool):
            self._warn("zone_ignored", "the tool changes: the move before stops exactly", self.chain[-1].index)
            self._flush()
        generator = GENERATORS[type(ins)](self.robot, self.options)
        self.tools[i] = tool  # a move already at its target holds its tool too
        try:
            path = generator.plan(MoveRequest(ins, i, self.q, tool, targets))
        except ZeroLengthMove as error:
            self._record(i, [self.q] * len(targets))
            if not isinstance(ins, Ptp):  # PTP HOME where the robot already is: routine, no warning
                self._warn("zero_length_move", f"{instruction_label(ins, i)}: {error.message}; it takes no time", i)
            if self.chain:
                self.pending.append((i, self.chain[-1].index))
            else:
                self.segments[i] = (self.time, self.time)
            return
        except MotionError as error:
            raise self._locate(error, i) from None
        self._record(i, path.slot_joints)
        self.warnings.extend(path.warnings)
        self.chain.append(path)
        self.q = path.q_end
        if not (wants_blend(ins) and self._blend_possible(i)):
            self._flush()

    def _record(self, i: int, joints) -> None:
        """The joint solution taken at each target slot of move `i` (their configuration codes, all
        at once, in `_solutions`)."""
        for slot, q in enumerate(joints):
            self.slot_joints[(i, slot)] = np.array(q, dtype=float)

    def _solutions(self) -> dict[tuple[int, int], JointSolution]:
        """Trajectory.solutions: the recorded joints with their codes (`Robot.branch_codes` of all
        slots in one batch, the same as JointSolution.of one by one)."""
        if not self.slot_joints:
            return {}
        codes = self.robot.branch_codes(np.array(list(self.slot_joints.values()))).tolist()
        return {key: JointSolution(q, code) for (key, q), code in zip(self.slot_joints.items(), codes)}

    def _blend_possible(self, i: int) -> bool:
        """A zone blends when the next move follows without WAIT or WAIT FOR in between."""
        for ins in self.instructions[i + 1:]:
            if type(ins) in GENERATORS:
                return True
            if isinstance(ins, (Wait, WaitInput)):
                self._warn("zone_ignored", f"{keyword(ins)} stops the advance run: the move before stops "
                           "exactly", i)
                return False
        return False

    # -- timing --------------------------------------------------------------------------------

    def _flush(self) -> None:
        if not self.chain:
            return
        moves, self.chain = self.chain, []
        chains = chain_pieces(self.robot, moves, self.options, self.warnings)
        for pieces in chains:
            first = pieces[0].index
            try:
                if len(pieces) == 1 and self._is_whole_ptp(pieces[0], moves):
                    timed = time_ptp(self.robot, pieces[0], self.options, self.override)
                else:
                    timed = time_chain(self.robot, pieces, self.options, self.override)
            except MotionError as error:
                raise self._locate(error, first) from None
            self.parts.append((self.time, timed.t, timed.q, timed.qd, timed.qdd, timed.owner))
            for index, (t0, t1) in timed.segments.items():
                self.segments[index] = (self.time + t0, self.time + t1)
            self.blends += [Blend(i, self.time + t0, self.time + t1) for i, t0, t1 in timed.blends]
            self.warnings.extend(timed.warnings)
            self.time += timed.duration
        for i, after in self.pending:
            if type(self.instructions[i]) in GENERATORS:  # a zero-length move
                self.segments[i] = (self.segments[after][1],) * 2
            else:
                self._event(i, self.segments[after][1])
        self.pending = []

    @staticmethod
    def _is_whole_ptp(piece, moves) -> bool:
        """A PTP that stops at both ends: timed by the profiles."""
        move = next(m for m in moves if m.index == piece.index)
        return move.kind == "joint" and not piece.is_blend and len(piece.q) == len(move.q)

    def _still(self, i: int, seconds: float) -> None:
        """The robot stands where it is for `seconds` (a WAIT)."""
        seconds = seconds if seconds > 1e-9 else 0.0
        t = sample_times(seconds, self.options.dt) if seconds > 0 else np.zeros(1)
        q = np.repeat(self.q[None], len(t), 0)
        zero = np.zeros_like(q)
        self.parts.append((self.time, t, q, zero, zero, np.full(len(t), i)))
        self.segments[i] = (self.time, self.time + seconds)
        self.time += seconds

    def _event(self, i: int, time: float) -> None:
        self.events.append(Event(time, i, EVENT_KINDS[type(self.instructions[i])], self.instructions[i]))
        self.segments[i] = (time, time)

    def _warn(self, kind: str, message: str, i: int) -> None:
        source = getattr(self.instructions[i], "source", None)
        self.warnings.append(Issue("warning", kind, message, i, source=source))

    # -- result --------------------------------------------------------------------------------

    def _trajectory(self) -> Trajectory:
        robot = self.robot
        if not self.parts:
            self._still(-1, 0.0)
        ts, qs, qds, qdds, owners = [], [], [], [], []
        for offset, t, q, qd, qdd, owner in self.parts:
            skip = 1 if ts and len(t) > 1 else 0  # the first sample repeats the last one
            if ts and len(t) == 1:
                continue
            ts.append(offset + t[skip:])
            qs.append(q[skip:])
            qds.append(qd[skip:])
            qdds.append(qdd[skip:])
            owners.append(owner[skip:])
        t, q = np.concatenate(ts), np.vstack(qs)
        owner = np.concatenate(owners)
        qd = np.vstack(qds)
        tcp, velocity = self._tcp(q, qd, owner)
        warnings = [self._placed(w) for w in self.warnings]
        segments = [Segment(i, keyword(self.instructions[i]), t0, t1, getattr(self.instructions[i], "source", None))
                    for i, (t0, t1) in sorted(self.segments.items()) if i >= 0]
        return Trajectory(t, q, qd, np.vstack(qdds), tcp, owner, segments,
                          sorted(self.events, key=lambda e: (e.time, e.instruction)), warnings, velocity,
                          self.blends, tuple(robot.joint_names), self.resolver.base, robot.name,
                          solutions=self._solutions())

    def _placed(self, warning: Issue) -> Issue:
        """The warning with the time and source line of its instruction filled in."""
        i = warning.instruction
        if i is None or i < 0:
            return warning
        time = warning.time if warning.time is not None else self.segments.get(i, (None,))[0]
        source = warning.source or getattr(self.instructions[i], "source", None)
        return replace(warning, time=time, source=source)

    def _tcp(self, q, qd, owner) -> tuple[np.ndarray, np.ndarray]:
        """TCP poses and velocities in world; each sample with the tool of its move (waits and
        events keep the tool of the move before; before the first move, the start has its tool)."""
        current = self.tools[min(self.tools)] if self.tools else np.eye(4)
        tool_of = {-1: current}
        for i in range(len(self.instructions)):
            current = self.tools.get(i, current)
            tool_of[i] = current
        base = self.resolver.base.matrix
        tcp, velocity = np.empty((len(q), 4, 4)), np.empty((len(q), 3))
        groups: dict[bytes, list[int]] = {}
        for i in np.unique(owner):
            groups.setdefault(tool_of[int(i)].tobytes(), []).append(int(i))
        for indices in groups.values():
            sel = np.isin(owner, indices)
            poses, jac = tcp_jacobian(self.robot.chain, q[sel], tool_of[indices[0]])
            tcp[sel] = base @ poses
            velocity[sel] = np.einsum("nij,nj->ni", jac[:, :3], qd[sel]) @ base[:3, :3].T
        return tcp, velocity
