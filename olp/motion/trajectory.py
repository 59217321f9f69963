"""`Trajectory`: the planned motion of a program, sampled in time.

Arrays over samples: t (s), joints q, qd, qdd (rad, rad/s, rad/s^2), TCP poses in world (N, 4, 4)
and the index of the instruction each sample belongs to (a blend belongs to the move it leads
into, as a controller's program pointer moves on when the blend starts). `segments` give each
instruction's start and end time, `events` the outputs, inputs, gripper actions and comments
with their times, `warnings` what planning had to work around. `duration` is the cycle time.
`solutions` holds, per move and target slot (a CIRC has its auxiliary point in slot 0 and its end
point in slot 1, a SPLINE one slot per point), the joint solution the planner took there and its
configuration code (`JointSolution`; `Trajectory.solution(instruction, slot)` reads one): at the
last slot where the robot stops, or would stop if the move did not blend into the next; at a CIRC's
auxiliary point or a SPLINE's inner points the joints the arm has where the path passes the point.
Checks, posts and teaching read these instead of solving the targets again (the external-axes
planner records them at every slot too, olp.motion.external). `target_joints` is the last slot's
joints per move.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from olp.geometry import Pose
from olp.issues import Issue
from olp.robot.configuration import Branch


@dataclass(frozen=True)
class Segment:
    """Instruction `instruction` runs from `start` to `end` (s); `kind` is its keyword."""

    instruction: int
    kind: str
    start: float
    end: float
    source: object = None

    @property
    def duration(self) -> float:
        return self.end - self.start


@dataclass(frozen=True)
class Blend:
    """The robot rounds the corner into instruction `instruction` from `start` to `end` (s)."""

    instruction: int
    start: float
    end: float


@dataclass(frozen=True)
class Event:
    """A zero-duration instruction (output, input wait, gripper, comment) at `time`."""

    time: float
    instruction: int
    kind: str
    item: object = None


@dataclass(frozen=True, eq=False)
class JointSolution:
    """The joints (rad) the planner took at one target and their configuration: `code` is the
    branch code of olp.robot.configuration (4 * shoulder back + 2 * elbow down + wrist flip, the
    bits of ABB's cfx), `branch` the same as a Branch. Compared by identity (joints are floats:
    compare them within a tolerance)."""

    joints: np.ndarray
    code: int

    @property
    def branch(self) -> Branch:
        return Branch.of_code(self.code)

    @classmethod
    def of(cls, robot, joints) -> JointSolution:
        """The solution `joints` of `robot`, its code from `Robot.branch`."""
        q = np.array(joints, dtype=float)
        return cls(q, robot.branch(q).code)


@dataclass
class Trajectory:
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tcp: np.ndarray
    instruction: np.ndarray
    segments: list[Segment] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)
    warnings: list[Issue] = field(default_factory=list)
    tcp_velocity: np.ndarray | None = None  # (N, 3) m/s in world, J(q) qd of the TCP point
    blends: list[Blend] = field(default_factory=list)
    joint_names: tuple[str, ...] = ()
    base: Pose = field(default_factory=Pose)
    robot: str = ""
    target_joints: dict[int, np.ndarray] = field(default_factory=dict)  # instruction -> rad at its last slot
    # external axes (olp.motion.external): values per sample (N, n_ext) in m or rad, the axes
    # (olp.cell.kinematics.ExternalAxis: names E1.., units), the robot base in world per sample
    # when it rides a track (N, 4, 4; else `base` holds), and per move the values at its target
    ext: np.ndarray | None = None
    external_axes: tuple = ()
    bases: np.ndarray | None = None
    target_ext: dict[int, np.ndarray] = field(default_factory=dict)
    slot_ext: dict[tuple[int, int], np.ndarray] = field(default_factory=dict)  # (instruction, slot) -> the
    # values where the path passes a SPLINE's inner point while the axes move (else target_ext holds)
    solutions: dict[tuple[int, int], JointSolution] = field(default_factory=dict)  # (instruction, slot) ->

    def __post_init__(self) -> None:
        if self.solutions and not self.target_joints:
            last: dict[int, int] = {}  # instruction -> its last slot (Trajectory.solution(i), for all at once)
            for i, k in self.solutions:
                if k > last.get(i, -1):
                    last[i] = k
            self.target_joints = {i: self.solutions[(i, last[i])].joints for i in sorted(last)}

    def solution(self, instruction: int, slot: int = -1) -> JointSolution:
        """The joints and configuration code the planner took at target `slot` of `instruction`
        (-1: its last target, where the move ends). KeyError if the plan has none there."""
        if slot < 0:
            slots = sorted(k for i, k in self.solutions if i == instruction)
            if len(slots) < -slot:
                raise KeyError(f"instruction {instruction} has no planned target solution")
            slot = slots[slot]
        try:
            return self.solutions[(instruction, slot)]
        except KeyError:
            raise KeyError(f"instruction {instruction} has no planned solution at target {slot + 1}") from None

    @property
    def ext_names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.external_axes)

    # -- summary -------------------------------------------------------------------------------

    @property
    def duration(self) -> float:
        """Cycle time (s)."""
        return float(self.t[-1] - self.t[0]) if len(self.t) else 0.0

    @property
    def tcp_positions(self) -> np.ndarray:
        return self.tcp[:, :3, 3]

    @property
    def tcp_speed(self) -> np.ndarray:
        """|TCP velocity| (m/s); by differences of the positions if no velocity was stored."""
        v = self.tcp_velocity
        if v is None:
            v = np.gradient(self.tcp_positions, self.t, axis=0) if len(self.t) > 1 else np.zeros((len(self.t), 3))
        return np.linalg.norm(v, axis=1)

    @property
    def qddd(self) -> np.ndarray:
        """Joint jerk by differences of qdd (large where the acceleration steps)."""
        if len(self.t) < 2:
            return np.zeros_like(self.q)
        return np.gradient(self.qdd, self.t, axis=0)

    @property
    def max_jerk(self) -> np.ndarray:
        """Largest |jerk| per axis (rad/s^3)."""
        return np.abs(self.qddd).max(axis=0) if len(self.t) else np.zeros(len(self.joint_names))

    def segment(self, instruction: int) -> Segment:
        for seg in self.segments:
            if seg.instruction == instruction:
                return seg
        raise KeyError(f"instruction {instruction} has no segment in this trajectory")

    # -- access ----------------------------------------------------------------------------------

    def sample(self, time) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, qd, qdd at `time` (scalar or array): cubic Hermite in q, linear in qd and qdd."""
        time = np.asarray(time, dtype=float)
        scalar = time.ndim == 0
        tt = np.clip(np.atleast_1d(time), self.t[0], self.t[-1])
        i = np.clip(np.searchsorted(self.t, tt, side="right") - 1, 0, len(self.t) - 2)
        h = self.t[i + 1] - self.t[i]
        x = ((tt - self.t[i]) / h)[:, None]
        h = h[:, None]
        q0, q1, v0, v1 = self.q[i], self.q[i + 1], self.qd[i], self.qd[i + 1]
        h00, h10 = 2 * x**3 - 3 * x**2 + 1, x**3 - 2 * x**2 + x
        h01, h11 = -2 * x**3 + 3 * x**2, x**3 - x**2
        q = h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1
        qd = (1 - x) * v0 + x * v1
        qdd = (1 - x) * self.qdd[i] + x * self.qdd[i + 1]
        return (q[0], qd[0], qdd[0]) if scalar else (q, qd, qdd)

    def window(self, start: float, end: float) -> Trajectory:
        """The samples with start <= t <= end (times kept as they are)."""
        keep = (self.t >= start - 1e-12) & (self.t <= end + 1e-12)
        kept = {s.instruction for s in self.segments if s.end >= start and s.start <= end}
        return replace(
            self, t=self.t[keep], q=self.q[keep], qd=self.qd[keep], qdd=self.qdd[keep], tcp=self.tcp[keep],
            tcp_velocity=None if self.tcp_velocity is None else self.tcp_velocity[keep],
            instruction=self.instruction[keep],
            ext=None if self.ext is None else self.ext[keep],
            bases=None if self.bases is None else self.bases[keep],
            segments=[s for s in self.segments if s.end >= start and s.start <= end],
            events=[e for e in self.events if start <= e.time <= end],
            blends=[b for b in self.blends if b.end >= start and b.start <= end],
            warnings=list(self.warnings),
            target_joints={i: q for i, q in self.target_joints.items() if i in kept},
            solutions={key: s for key, s in self.solutions.items() if key[0] in kept})

    def at_instruction(self, index: int) -> Trajectory:
        """The part of the trajectory that instruction `index` runs (blend into it included)."""
        seg = self.segment(index)
        return self.window(seg.start, seg.end)
