"""What the checks need from a planned trajectory: times, joints, the instruction of each sample,
the gripper events and the planner's joint solution at each target slot. `JointPath.from_trajectory`
adapts `olp.motion`'s Trajectory; tests build one directly. Between samples the joints are taken
to move linearly.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class GripperEvent:
    time: float  # s
    instruction: int
    action: str  # "close" or "open"
    tool: str
    part: str | None


@dataclass(frozen=True)
class JointPath:
    t: np.ndarray  # (N,) s, non-decreasing
    q: np.ndarray  # (N, dof) rad
    instruction: np.ndarray  # (N,) index of the instruction each sample belongs to
    events: tuple[GripperEvent, ...] = ()
    qd: np.ndarray | None = field(default=None, repr=False)
    qdd: np.ndarray | None = field(default=None, repr=False)
    segments: tuple[tuple[int, float, float], ...] = ()  # (instruction, start, end) if known
    # external axes (a track, a positioner): (N, n) values in m or rad, and their ExternalAxis
    # descriptions (olp.cell.kinematics); None for a robot without them
    ext: np.ndarray | None = field(default=None, repr=False)
    external_axes: tuple = ()
    # the planner's joint solution per (instruction, target slot) (olp.motion.trajectory's
    # JointSolution): the reach check reads these instead of solving the targets again
    solutions: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        q = np.asarray(self.q, dtype=float)
        instruction = np.asarray(self.instruction, dtype=int)
        if t.ndim != 1 or len(t) < 1 or q.shape[0] != len(t) or instruction.shape != t.shape:
            raise ValueError(f"path arrays disagree: t {t.shape}, q {q.shape}, instruction {instruction.shape}")
        if np.any(np.diff(t) < 0):
            raise ValueError("path times must not decrease")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "instruction", instruction)
        object.__setattr__(self, "events", tuple(sorted(self.events, key=lambda e: e.time)))

    def digest(self) -> bytes:
        """A digest of the samples (times and joints): equal digests, equal samples (what checks
        derive from the samples alone is kept under it between checks of the same path). Worked
        out once: a JointPath is a value, its arrays are not changed in place."""
        found = self.__dict__.get("_digest")
        if found is None:
            hashed = hashlib.blake2b(digest_size=20)
            for array in (self.t, self.q):
                hashed.update(repr(array.shape).encode())
                hashed.update(np.ascontiguousarray(array).tobytes())
            found = hashed.digest()
            object.__setattr__(self, "_digest", found)
        return found

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def at(self, time: float) -> np.ndarray:
        """Joints at `time`, linear between samples."""
        j = int(np.clip(np.searchsorted(self.t, time, side="right"), 1, len(self.t) - 1))
        t0, t1 = self.t[j - 1], self.t[j]
        s = 0.0 if t1 <= t0 else float(np.clip((time - t0) / (t1 - t0), 0.0, 1.0))
        return self.q[j - 1] + s * (self.q[j] - self.q[j - 1])

    def instruction_at(self, time: float) -> int:
        j = int(np.clip(np.searchsorted(self.t, time, side="right") - 1, 0, len(self.t) - 1))
        return int(self.instruction[j])

    def span(self, index: int) -> tuple[float, float] | None:
        """When instruction `index` starts and ends: the planner's segment, else its samples."""
        for instruction, start, end in self.segments:
            if instruction == index:
                return (start, end)
        hit = np.nonzero(self.instruction == index)[0]
        return None if len(hit) == 0 else (float(self.t[hit[0]]), float(self.t[hit[-1]]))

    @classmethod
    def from_trajectory(cls, trajectory, program) -> JointPath:
        """Adapt a planned Trajectory (arrays t, q, instruction; optional qd, qdd, events)."""
        segments = tuple((int(s.instruction), float(s.start), float(s.end))
                         for s in getattr(trajectory, "segments", None) or ())
        path = cls(trajectory.t, trajectory.q, trajectory.instruction,
                   qd=getattr(trajectory, "qd", None), qdd=getattr(trajectory, "qdd", None), segments=segments)
        events = _gripper_events(getattr(trajectory, "events", None) or (), program)
        if not events:
            events = derive_gripper_events(path, program)
        return cls(path.t, path.q, path.instruction, tuple(events), path.qd, path.qdd, segments,
                   getattr(trajectory, "ext", None), tuple(getattr(trajectory, "external_axes", ()) or ()),
                   dict(getattr(trajectory, "solutions", None) or {}))


def _gripper_events(events, program) -> list[GripperEvent]:
    from olp.program.instructions import Gripper

    out = []
    for event in events:
        index = getattr(event, "instruction", None)
        if index is None or not 0 <= index < len(program.instructions):
            continue
        ins = program.instructions[index]
        if isinstance(ins, Gripper):
            out.append(GripperEvent(float(event.time), index, ins.action, ins.tool, ins.part))
    return out


def derive_gripper_events(path: JointPath, program) -> list[GripperEvent]:
    """Gripper instructions happen once the moves before them are done: at the first sample of a
    later instruction (or at the end)."""
    from olp.program.instructions import Gripper

    out = []
    for index, ins in enumerate(program.instructions):
        if isinstance(ins, Gripper):
            later = np.nonzero(path.instruction > index)[0]
            time = float(path.t[later[0]]) if len(later) else float(path.t[-1])
            out.append(GripperEvent(time, index, ins.action, ins.tool, ins.part))
    return out
