"""Where targets are: TCP and flange poses in the robot base frame, through the cell's frames
and tools. The one home of this (planning, checks, reach, posts, import, teach and the session
use it, one target or many at once).

A CartesianTarget is the TCP pose in its frame; in world that is frame @ pose, in the robot base
base^-1 @ frame @ pose; IK solves for the flange, that @ tcp^-1. A JointTarget is where forward
kinematics puts the TCP. PointRefs name the program's points. Each frame and tool is looked up
once per resolver and kept as its matrix.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olp.cell.model import FLANGE, WORLD
from olp.geometry import Pose, flange_of, tool_inverse
from olp.program.targets import CartesianTarget, JointTarget, PointRef

__all__ = ["ResolvedTarget", "TargetResolver", "flange_of", "tool_inverse"]  # the tool algebra: olp.geometry.pose


@dataclass(frozen=True)
class ResolvedTarget:
    """A target as the planner resolved it: TCP pose (4x4) in the robot base frame; `joints` when
    the target gave axis values; `branch`, vendor `flags` (KUKA S/T, ABB confdata) and `hint`
    (taught joints) when it gave them."""

    tcp: np.ndarray
    joints: np.ndarray | None = None
    branch: object = None
    hint: np.ndarray | None = None
    flags: object = None


class TargetResolver:
    """Turns targets into TCP poses in the robot base frame. Without a cell: frames and tools are
    given as dicts of Poses (tool: TCP in the flange frame; frame: in world), `base` is the
    robot's base in world (default identity, so world = robot base)."""

    def __init__(self, robot, points=None, tools=None, frames=None, base: Pose = Pose()) -> None:
        self.robot = robot
        self.points = dict(points or {})
        self.tools = {FLANGE: Pose(), **(tools or {})}
        self.frames = {WORLD: Pose(), **(frames or {})}
        self.base = base
        self._base_inv = base.inv().matrix
        self._in_base: dict[str, np.ndarray] = {}
        self._tool_inv: dict[str, np.ndarray] = {}
        self._tool: dict[str, np.ndarray] = {}

    @classmethod
    def from_cell(cls, robot, program, cell, placement) -> TargetResolver:
        return cls.for_cell(cell, placement.base, robot, program.points)

    @classmethod
    def for_cell(cls, cell, base: Pose, robot=None, points=None) -> TargetResolver:
        """The cell's frames and tools; `base`: the robot's base in world (its placement's)."""
        tools = {t.name: t.tcp for t in cell.tools}
        frames = {f.name: cell.frame_pose(f.name) for f in cell.frames}
        return cls(robot, points, tools, frames, base)

    def tool(self, name: str) -> np.ndarray:
        """The tool's TCP in the flange frame (4x4; one array per tool and resolver: do not change it)."""
        matrix = self._tool.get(name)
        if matrix is None:
            if name not in self.tools:
                raise KeyError(f"unknown tool {name!r} (known: {', '.join(self.tools)})")
            matrix = self._tool[name] = self.tools[name].matrix
            matrix.flags.writeable = False
        return matrix

    def tool_inverse(self, name: str) -> np.ndarray:
        if name not in self._tool_inv:
            self._tool_inv[name] = tool_inverse(self.tool(name))
        return self._tool_inv[name]

    def frame_in_base(self, name: str) -> np.ndarray:
        """base^-1 @ frame: the frame's pose in the robot base (4x4)."""
        if name not in self._in_base:
            if name not in self.frames:
                raise KeyError(f"unknown frame {name!r} (known: {', '.join(self.frames)})")
            self._in_base[name] = self._base_inv @ self.frames[name].matrix
        return self._in_base[name]

    def flange(self, target: CartesianTarget, tool: str) -> np.ndarray:
        """The flange pose (4x4, robot base) that puts the tool's TCP on a Cartesian target."""
        return self.frame_in_base(target.frame) @ target.pose.matrix @ self.tool_inverse(tool)

    def flanges(self, frames, poses: np.ndarray, tools) -> np.ndarray:
        """`flange` for N targets at once: frame and tool names (N each), poses in frame (N, 4, 4)."""
        left = np.stack([self.frame_in_base(f) for f in frames]) if len(frames) else np.zeros((0, 4, 4))
        right = np.stack([self.tool_inverse(t) for t in tools]) if len(tools) else np.zeros((0, 4, 4))
        return left @ np.asarray(poses, dtype=float) @ right

    def resolve(self, target, tool: np.ndarray) -> ResolvedTarget:
        if isinstance(target, PointRef):
            if target.name not in self.points:
                raise KeyError(f"unknown point {target.name!r}")
            target = self.points[target.name]
        if isinstance(target, JointTarget):
            q = np.asarray(target.joints, dtype=float)
            if q.shape != (self.robot.dof,):
                raise ValueError(f"joint target has {len(q)} values, the robot has {self.robot.dof} axes")
            return ResolvedTarget(self.robot.fk_matrix(q) @ tool, joints=q)
        if isinstance(target, CartesianTarget):
            if target.frame not in self.frames:
                raise KeyError(f"unknown frame {target.frame!r} (known: {', '.join(self.frames)})")
            tcp = self.frame_in_base(target.frame) @ target.pose.matrix
            hint = None if target.joints_hint is None else np.asarray(target.joints_hint, dtype=float)
            return ResolvedTarget(tcp, branch=target.branch, hint=hint, flags=target.flags)
        raise TypeError(f"cannot resolve a target of type {type(target).__name__}")
