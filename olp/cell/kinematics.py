"""The cell's kinematic tree: where frames and robot bases are for given external axis values.

A cell's fixed frames hang from world; a mechanism (track, turntable, positioner from the robot
library, `robots/` with a [mechanism] table) stands in world and moves its mount link with its
axes; a robot may stand on a track's mount, a frame (and the parts on it) on a turntable's or a
positioner's. Each robot's external axes E1..E6 are the axes of its mechanisms in the order the
cell names them (KUKA's $EX_AX_NUM order; ABB's mechanical units), each mechanism's axes in chain
order. Values are SI: m for sliding axes, rad for turning ones; `to_display`/`from_display` give
the mm and degrees a pendant or a file shows.

    tree = cell.kinematics()
    tree.external_axes("r1")                  # (ExternalAxis('E1', 'positioner1', 0, ...), ...)
    tree.frame_matrix("part_frame", {"positioner1": [0.3, 1.2]})   # 4x4 in world
    tree.robot_base("r1", tree.axes_of("r1", ext))                 # the robot's base in world
    cell.express(pose, "part_frame", axes=tree.axes_of("r1", ext), tree=tree)  # a world pose there
    cell.express(tcp, "part_frame", "r1", tree.axes_of("r1", ext), tree=tree)   # a TCP in r1's base there
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.cell.model import MAX_EXTERNAL_AXES, WORLD, Cell, ModelError
from olp.geometry import Pose
from olp.robot.kinematics import build_chain

# what a mechanism of each kind may carry
CARRIES_ROBOT = ("track",)
CARRIES_FRAMES = ("turntable", "positioner")


@dataclass(frozen=True)
class ExternalAxis:
    """External axis `name` (E1..E6) of a robot: axis `index` of `mechanism`."""

    name: str
    mechanism: str
    index: int
    prismatic: bool
    lower: float  # m or rad
    upper: float
    velocity: float  # m/s or rad/s
    acceleration: float  # m/s^2 or rad/s^2
    home: float

    @property
    def unit(self) -> str:
        return "mm" if self.prismatic else "deg"

    def to_display(self, value: float) -> float:
        return value * 1000.0 if self.prismatic else math.degrees(value)

    def from_display(self, value: float) -> float:
        return value / 1000.0 if self.prismatic else math.radians(value)


class _Mounted:
    """A mechanism placed in the cell: its library entry and the chain to its mount link."""

    def __init__(self, placement, robot) -> None:
        self.placement = placement
        self.robot = robot
        self.chain = build_chain(robot.urdf, robot.controller.mount)
        self.base = placement.base.matrix

    def mount(self, q) -> np.ndarray:
        q = self.robot.home if q is None else np.asarray(q, dtype=float)
        return self.base @ self.chain.fk(q)


class CellTree:
    """World poses through the cell's frames and mechanisms (mechanisms loaded from the library
    once per tree). Raises ModelError for a mechanism used as the wrong kind or too many axes."""

    def __init__(self, cell: Cell) -> None:
        from olp.robot.library import load_robot

        self.cell = cell
        self.mechanisms: dict[str, _Mounted] = {}
        for i, placement in enumerate(cell.mechanisms):
            robot = load_robot(placement.model)
            if not robot.controller.is_mechanism:
                raise ModelError(f"{placement.model!r} is a robot arm, not a mechanism",
                                 where=("mechanisms", i, "model"),
                                 hint="place arms with <robot>; mechanisms are the library entries olp robots "
                                      "lists under mechanisms")
            self.mechanisms[placement.name] = _Mounted(placement, robot)
        for i, robot in enumerate(cell.robots):
            if robot.on is not None and self.kind(robot.on) not in CARRIES_ROBOT:
                raise ModelError(f"robot {robot.name!r} stands on {robot.on!r}, a {self.kind(robot.on)}",
                                 where=("robots", i, "on"), hint="a robot stands on a track")
            count = sum(self.mechanisms[m].robot.dof for m in robot.external_mechanisms)
            if count > MAX_EXTERNAL_AXES:
                raise ModelError(f"robot {robot.name!r} has {count} external axes, more than {MAX_EXTERNAL_AXES}",
                                 where=("robots", i, "external"), hint="a controller drives E1..E6")
        for i, frame in enumerate(cell.frames):
            if frame.parent in self.mechanisms and self.kind(frame.parent) not in CARRIES_FRAMES:
                raise ModelError(f"frame {frame.name!r} is mounted on {frame.parent!r}, a {self.kind(frame.parent)}",
                                 where=("frames", i, "parent"),
                                 hint="frames (work objects) go on turntables and positioners; a robot on a track")

    def kind(self, mechanism: str) -> str:
        return self.mechanisms[mechanism].robot.controller.mechanism

    # -- external axes of a robot ----------------------------------------------------------------

    def external_axes(self, robot: str | None = None) -> tuple[ExternalAxis, ...]:
        placement = self.cell.robot(robot)
        axes = []
        for name in placement.external_mechanisms:
            mech = self.mechanisms[name].robot
            for k, joint in enumerate(mech.chain.joints):
                axes.append(ExternalAxis(f"E{len(axes) + 1}", name, k, joint.type == "prismatic",
                                         float(mech.lower[k]), float(mech.upper[k]),
                                         float(mech.velocity_limits[k]), float(mech.acceleration_limits[k]),
                                         float(mech.home[k])))
        return tuple(axes)

    def home_external(self, robot: str | None = None) -> np.ndarray:
        return np.array([a.home for a in self.external_axes(robot)])

    def axes_of(self, robot: str | None, ext) -> dict[str, np.ndarray]:
        """{mechanism: joint values} from a robot's external axis values E1.. (SI)."""
        axes = self.external_axes(robot)
        ext = np.asarray(ext, dtype=float).reshape(-1)
        if len(ext) != len(axes):
            raise ValueError(f"robot {self.cell.robot(robot).name!r} has {len(axes)} external axes, "
                             f"{len(ext)} values were given")
        out: dict[str, list[float]] = {}
        for axis, value in zip(axes, ext):
            out.setdefault(axis.mechanism, []).append(float(value))
        return {name: np.array(values) for name, values in out.items()}

    # -- poses -------------------------------------------------------------------------------------

    def mount_matrix(self, mechanism: str, q=None) -> np.ndarray:
        """The mount link of `mechanism` in world at joints `q` (default its home)."""
        return self.mechanisms[mechanism].mount(q)

    def mount_pose(self, mechanism: str, q=None) -> Pose:
        return Pose.from_matrix(self.mount_matrix(mechanism, q))

    def frame_matrix(self, name: str, axes: dict | None = None) -> np.ndarray:
        """Frame `name` (or world, or a mechanism's mount) in world; mechanisms at `axes`
        ({mechanism: joints}; the ones not given at their home)."""
        axes = axes or {}
        pose = np.eye(4)
        while name != WORLD:
            if name in self.mechanisms:
                return self.mount_matrix(name, axes.get(name)) @ pose
            frame = self.cell.frame(name)
            pose = frame.pose.matrix @ pose
            name = frame.parent
        return pose

    def robot_base(self, robot: str | None = None, axes: dict | None = None) -> np.ndarray:
        """The robot's base in world: its placement's base, on its track's mount if it stands on one."""
        placement = self.cell.robot(robot)
        base = placement.base.matrix
        if placement.on is None:
            return base
        return self.mount_matrix(placement.on, (axes or {}).get(placement.on)) @ base

    def moves(self, name: str) -> str | None:
        """The mechanism a frame hangs from (None: the frame is fixed in world)."""
        return self.cell.moving_frame(name)
