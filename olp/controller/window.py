"""The program window the executor plays: planning it from where the robot stands, and the Plan.

Motion is planned by olp.motion in windows that start and end at rest: in motion-step mode one
motion (its zone dropped, as the controllers do in single step), in GO mode up to the next exact
stop; a BCO run drives to the end point of the motion at the pointer (its own motion type, a PTP
if a straight line is impossible). A robot with external axes is planned with them from where they
stand (olp.motion.external).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from olp.controller.speed import chord_speeds
from olp.controller.stepping import window_end
from olp.errors import OlpError
from olp.motion import TargetResolver, plan_instructions
from olp.program.instructions import MOVES, Lin, Ptp, Wait, WaitInput, targets_of
from olp.program.targets import JointTarget

AT_REST = 1e-3  # rad/s (joint speed norm): the plan stands still here, the rate may jump
ON_PATH_POSITION = 1e-4  # m
ON_PATH_ANGLE = 2e-4  # rad
ON_PATH_JOINTS = 1e-4  # rad


@dataclass
class Plan:
    """A planned window of the program, played along tau (s at 100 % programmed speed)."""

    kind: str  # "bco" or "program"
    t: np.ndarray
    q: np.ndarray
    instruction: np.ndarray  # program line of each sample
    segments: list  # (line, start, end) of the motion lines
    events: list  # (time, line, kind, item)
    speed: np.ndarray  # (N-1,) fastest of TCP and flange between samples at rate 1 (m/s)
    joint_speed: np.ndarray  # (N,) |qd| (rad/s) at rate 1
    origin: int | None  # the line whose end the window starts at
    last: int  # the last line of the window
    version: int
    tau: float = 0.0
    fired: set = field(default_factory=set)  # events already executed
    qd: np.ndarray | None = None  # (N, dof) dq/dtau at rate 1 (rad/s): the brakes need them
    qdd: np.ndarray | None = None  # (N, dof) d2q/dtau2 (rad/s^2)
    ext: np.ndarray | None = None  # (N, n_ext) the external axes per sample (SI), for a robot with any

    @property
    def end(self) -> float:
        return float(self.t[-1])

    def q_at(self, tau: float) -> np.ndarray:
        return _sample(self.t, self.q, tau)

    def ext_at(self, tau: float) -> np.ndarray | None:
        """The external axes at tau (None: the plan has none)."""
        return None if self.ext is None else _sample(self.t, self.ext, tau)

    def derivatives_at(self, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """dq/dtau and d2q/dtau2 at tau (zeros where the plan has none)."""
        n = self.q.shape[1]
        if self.qd is None or len(self.t) < 2:
            return np.zeros(n), np.zeros(n)
        t = self.t
        i = min(max(int(np.searchsorted(t, tau, side="right")) - 1, 0), len(t) - 2)
        x = min(max((tau - t[i]) / max(t[i + 1] - t[i], 1e-12), 0.0), 1.0)
        qd = (1.0 - x) * self.qd[i] + x * self.qd[i + 1]
        qdd = (1.0 - x) * self.qdd[i] + x * self.qdd[i + 1]
        return qd, qdd

    def line_at(self, tau: float) -> int:
        i = min(int(np.searchsorted(self.t, tau, side="left")), len(self.t) - 1)
        return int(self.instruction[i])

    def rest_at(self, tau: float) -> bool:
        i = min(int(np.searchsorted(self.t, tau, side="left")), len(self.t) - 1)
        return bool(self.joint_speed[i] < AT_REST)

    def cap_rate(self, a: float, b: float, cap: float) -> float:
        """The highest rate that keeps both points under `cap` while tau sweeps [a, b]."""
        if len(self.t) < 2:
            return math.inf
        lo, hi = min(a, b), max(a, b)
        i = max(int(np.searchsorted(self.t, lo, side="right")) - 1, 0)
        j = min(max(int(np.searchsorted(self.t, hi, side="left")), i + 1), len(self.speed))
        fastest = float(self.speed[i:j].max()) if j > i else 0.0
        return math.inf if fastest <= 0.0 else cap / fastest


class WindowPlanner:
    """Plans the executor's windows. `context()` returns (robot, program, cell, placement, document
    version) at call time, `external()` the robot's external axes now (SI, empty without any),
    `origins()` (optional) where each program line came from, for stepping over and out of calls."""

    def __init__(self, context, external, origins=None) -> None:
        self._context = context
        self._external = external
        self._origins = origins

    def next_plan(self, q, pointer: int, *, bco: bool, step_mode: bool, step_kind: str) -> Plan | str:
        """The window to play from `pointer` (a BCO run when `bco` or the robot is not where the
        line before left it), or why there is none."""
        robot, program, cell, placement, version = self._context()
        lines = program.instructions
        if not bco and self.at_end_of(pointer, q):
            start = pointer + 1
            if start >= len(lines):
                return "Program end reached"
            stop = self._window_end(lines, start, pointer, step_mode, step_kind)
            window = [_stepped(ins) if step_mode else ins for ins in lines[start:stop + 1]]
            return self._plan(window, start, q, "program", origin=pointer, last=stop)
        target = next((i for i in range(pointer, len(lines)) if isinstance(lines[i], MOVES)), None)
        if target is None:
            return "No motion instruction at or after the pointer"
        return self._bco_plan(lines[target], target, q)

    def on(self, plan: Plan, q) -> bool:
        """Does the robot (and its external axes) stand where the plan is now?"""
        ext = plan.ext_at(plan.tau)
        if ext is not None and np.max(np.abs(ext - self._external()), initial=0.0) > ON_PATH_JOINTS:
            return False
        return bool(np.max(np.abs(plan.q_at(plan.tau) - q)) <= ON_PATH_JOINTS)

    def at_end_of(self, line: int, q) -> bool:
        """Does the robot stand where the program is after `line` (the end of its last motion)?"""
        robot, program, cell, placement, _ = self._context()
        motion = next((i for i in range(line, -1, -1) if isinstance(program.instructions[i], MOVES)), None)
        if motion is None:
            return False
        ins = program.instructions[motion]
        target = targets_of(ins)[-1]
        ext = self._external()
        if len(ext):  # the external axes must stand where that motion left them too
            from olp.motion.external import move_external_values

            there = move_external_values(program, cell, placement).get(motion)
            if there is not None and np.max(np.abs(np.asarray(there) - ext)) > ON_PATH_JOINTS:
                return False
        resolver = self.resolver()
        try:
            resolved = resolver.resolve(target, resolver.tool(ins.tool))
        except (KeyError, ValueError):
            return False
        if isinstance(program.resolve(target), JointTarget):
            return bool(np.max(np.abs(resolved.joints - q)) <= ON_PATH_JOINTS)
        tcp = robot.fk_matrix(q) @ resolver.tool(ins.tool)
        gap = np.linalg.norm(tcp[:3, 3] - resolved.tcp[:3, 3])
        turn = np.arccos(np.clip((np.trace(tcp[:3, :3].T @ resolved.tcp[:3, :3]) - 1.0) / 2.0, -1.0, 1.0))
        return bool(gap <= ON_PATH_POSITION and turn <= ON_PATH_ANGLE)

    def resolver(self) -> TargetResolver:
        robot, program, cell, placement, _ = self._context()
        ext = self._external()
        if len(ext):
            from olp.motion.external import resolver_at

            return resolver_at(cell, placement, robot, ext, program.points)
        return TargetResolver.from_cell(robot, program, cell, placement)

    def _window_end(self, lines, start: int, here: int | None, step_mode: bool, step_kind: str) -> int:
        if step_mode:
            return window_end(self._origins() if self._origins else [], lines, start, here, step_kind)
        for i in range(start, len(lines)):
            ins = lines[i]
            if isinstance(ins, MOVES) and not _blends(ins):
                return i
            if isinstance(ins, (Wait, WaitInput)):
                return i
        return len(lines) - 1

    def _bco_plan(self, ins, line: int, q) -> Plan:
        end = targets_of(ins)[-1]
        if isinstance(ins, Ptp):
            moves = [replace(ins, zone=None, zone_fraction=None)]
        else:
            moves = [Lin(end, speed=ins.speed, tool=ins.tool, orientation=getattr(ins, "orientation", "slerp"))]
        try:
            return self._plan(moves, line, q, "bco", origin=None, last=line)
        except OlpError:
            if isinstance(moves[0], Ptp):
                raise
            return self._plan([Ptp(end, speed=1.0, tool=ins.tool)], line, q, "bco", origin=None, last=line)

    def _plan(self, instructions, offset: int, q, kind: str, *, origin, last) -> Plan:
        robot, program, cell, placement, version = self._context()
        ext = self._external()
        if len(ext):
            return self._plan_external(instructions, offset, q, ext, kind, origin=origin, last=last)
        traj = plan_instructions(robot, instructions, start=q, resolver=self.resolver())
        flange = np.einsum("ij,njk->nik", placement.base.matrix, robot.fk_batch(traj.q))[:, :3, 3]
        return _plan_of(traj, instructions, offset, kind, origin, last, version, flange)

    def _plan_external(self, instructions, offset: int, q, ext, kind: str, *, origin, last) -> Plan:
        """A window for a robot with external axes: planned with them from where they stand
        (olp.motion.external: moves that move them coordinated, exact stops at both ends)."""
        from olp.motion.external import plan_external

        robot, program, cell, placement, version = self._context()
        window = replace(program, instructions=list(instructions))
        traj = plan_external(window, cell, robot, placement, start=q, ext_start=ext)
        e = np.asarray(traj.ext, dtype=float).reshape(len(traj.t), -1)
        tree = cell.kinematics()
        if placement.on is None:
            bases = np.broadcast_to(placement.base.matrix, (len(traj.t), 4, 4))
        else:  # the robot rides on its track
            bases = np.array([tree.robot_base(placement.name, tree.axes_of(placement.name, v)) for v in e])
        flange = np.einsum("nij,njk->nik", bases, robot.fk_batch(traj.q))[:, :3, 3]
        plan = _plan_of(traj, instructions, offset, kind, origin, last, version, flange)
        if len(traj.t) > 1:  # standing still means the external axes too
            plan.joint_speed = plan.joint_speed + np.linalg.norm(np.gradient(e, traj.t, axis=0), axis=1)
        plan.ext = e
        return plan


def _plan_of(traj, instructions, offset, kind, origin, last, version, flange) -> Plan:
    """The Plan of a planned window: program lines, motion segments and events shifted by `offset`,
    speeds of TCP and flange (`flange`: (N, 3) in the world) between samples at rate 1."""
    index = np.where(traj.instruction >= 0, traj.instruction + offset, offset if origin is None else origin)
    motion_lines = {offset + i for i, ins in enumerate(instructions) if isinstance(ins, MOVES)}
    segments = [(s.instruction + offset, s.start, s.end) for s in traj.segments
                if s.instruction + offset in motion_lines]
    events = [(e.time, e.instruction + offset, e.kind, e.item) for e in traj.events]
    points = np.stack([traj.tcp[:, :3, 3], flange], axis=1)
    speed = chord_speeds(points, traj.t) if len(traj.t) > 1 else np.zeros(0)
    joint_speed = np.linalg.norm(traj.qd, axis=1)
    return Plan(kind, traj.t - traj.t[0], traj.q, index, segments, events, speed, joint_speed,
                origin, last, version, qd=traj.qd, qdd=traj.qdd)


def _stepped(ins):
    """Single step drops the zones: every motion ends exactly at its point."""
    if isinstance(ins, Ptp):
        return replace(ins, zone=None, zone_fraction=None)
    if isinstance(ins, MOVES):
        return replace(ins, zone=None)
    return ins


def _sample(t: np.ndarray, values: np.ndarray, tau: float) -> np.ndarray:
    """values (N, n) at samples t, linearly interpolated at tau (held beyond the ends)."""
    if len(t) == 1 or tau <= t[0]:
        return values[0].copy()
    if tau >= t[-1]:
        return values[-1].copy()
    i = int(np.searchsorted(t, tau, side="right")) - 1
    x = (tau - t[i]) / (t[i + 1] - t[i])
    return (1.0 - x) * values[i] + x * values[i + 1]


def _blends(ins) -> bool:
    return ins.zone is not None or getattr(ins, "zone_fraction", None) is not None
