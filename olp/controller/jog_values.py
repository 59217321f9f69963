"""Jog settings and values: the increments, the speeds at 100 % jog override, a cycle's result,
the external axes as jogging sees them, and one jog from key press to standstill (`JogMotion`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from ruckig import ControlInterface, InputParameter

from olp.controller.guard import Verdict
from olp.controller.jog_maps import AxisMap, AxisTurn, CartesianMap
from olp.controller.state import T1_SPEED_LIMIT

CYCLE = 0.012  # s: the KUKA interpolation cycle
COORDINATES = ("axis", "world", "robot", "base", "tool")
CAP_MARGIN = 0.98  # jog speeds aim this far under the T1 cap
REST = 1e-9  # speed (m/s, rad/s) below which a dof stands still
UNREACHABLE = Verdict("reach", "Workspace limit: the position cannot be reached")


@dataclass(frozen=True)
class Increment:
    """One key press moves this far: `linear` m in Cartesian modes, `angular` rad for rotations
    and axes. The pendant's 10 / 1 / 0.1 mean mm and degrees at once."""

    linear: float
    angular: float

    @classmethod
    def mm_deg(cls, value: float) -> Increment:
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"an increment must be positive, not {value!r}")
        return cls(value / 1000.0, math.radians(value))

    @property
    def label(self) -> str:
        return f"{self.linear * 1000:g} mm / {math.degrees(self.angular):g}°"


INCREMENTS = (None, Increment.mm_deg(10), Increment.mm_deg(1), Increment.mm_deg(0.1))


@dataclass(frozen=True)
class JogSpeeds:
    """Jog speeds at 100 % jog override. Axes: fractions of the robot's limits."""

    axis_velocity: float = 0.2
    axis_acceleration: float = 0.5
    axis_jerk: float = 0.5
    linear_velocity: float = T1_SPEED_LIMIT  # m/s
    linear_acceleration: float = 1.0  # m/s^2
    linear_jerk: float = 10.0  # m/s^3
    angular_velocity: float = math.radians(45.0)  # rad/s
    angular_acceleration: float = math.radians(180.0)
    angular_jerk: float = math.radians(1800.0)


@dataclass
class JogResult:
    q: np.ndarray
    verdict: Verdict | None = None  # why the jog stopped early (posted once)
    frozen: bool = False  # stopped on the spot (no braking possible)
    flange: np.ndarray | None = None  # flange pose of q in the robot base, where a Cartesian jog knows it
    ext: np.ndarray | None = None  # the external axes' new values (SI) when they were jogged


class ExternalAxes:
    """The robot's external axes E1..En (`olp.cell.kinematics.ExternalAxis`, SI) as jogging
    needs them: limits, speeds, which of them carry the robot (a track: its TCP moves with them),
    and the guard's check at a set of their values (`assess(q, ext)`)."""

    def __init__(self, axes, jerk, carries_robot, assess, margin: float = math.radians(0.1),
                 slide_margin: float = 1e-4) -> None:
        self.axes = tuple(axes)
        self.jerk = np.asarray(jerk, dtype=float)  # m/s^3 or rad/s^3, the mechanisms' robot.toml
        self.names = [a.name for a in self.axes]
        self.lower = np.array([a.lower for a in self.axes])
        self.upper = np.array([a.upper for a in self.axes])
        self.velocity = np.array([a.velocity for a in self.axes])
        self.acceleration = np.array([a.acceleration for a in self.axes])
        self.carries_robot = np.array([bool(c) for c in carries_robot])
        self.margin = np.array([slide_margin if a.prismatic else margin for a in self.axes])
        self.assess = assess  # (q, ext) -> olp.controller.guard.Assessment with the mechanisms at ext

    def __len__(self) -> int:
        return len(self.axes)

    def slack(self, ext) -> np.ndarray:
        ext = np.asarray(ext, dtype=float)
        return np.minimum(ext - (self.lower + self.margin), (self.upper - self.margin) - ext)


class JogMotion:
    """One jog from key press to standstill."""

    def __init__(self, key: int, direction: int, increment: Increment | None, cartesian: CartesianMap | None,
                 start: np.ndarray, vmax: np.ndarray, amax: np.ndarray, jmax: np.ndarray) -> None:
        self.key, self.direction, self.increment = key, direction, increment
        self.cartesian = cartesian
        self.held = True
        self.blocked: Verdict | None = None
        self.emergency = False  # a STOP 1 brakes this jog: it may not be taken up again
        n = len(start)
        self.inp = InputParameter(n)
        self.inp.current_position = [float(v) for v in start]
        self.inp.current_velocity = [0.0] * n
        self.inp.current_acceleration = [0.0] * n
        self.inp.max_velocity = [float(v) for v in vmax]
        self.inp.max_acceleration = [float(v) for v in amax]
        self.inp.max_jerk = [float(v) for v in jmax]
        self.inp.target_acceleration = [0.0] * n
        self.inp.target_velocity = [0.0] * n
        self.inp.target_position = list(self.inp.current_position)
        self.goal = None
        if increment is not None:
            step = increment.linear if cartesian is not None and key < 3 else increment.angular
            goal = list(self.inp.current_position)
            goal[key] += direction * step
            self.goal = goal
        self.looked = None  # guard assessment of the last accepted stopping point
        self.turn: AxisTurn | None = None  # an axis jog's flange poses
        self.axes: AxisMap | None = None  # a coupled axis jog runs on the controller's axis values
        self.external = False  # an external axis jog: the positions are E1..En (SI)
        self.ext_slack: np.ndarray | None = None  # its axes' slack to their limits at the last stop checked

    @property
    def velocity(self) -> np.ndarray:
        return np.asarray(self.inp.current_velocity)

    @property
    def moving(self) -> bool:
        inp = self.inp
        return any(abs(v) > REST for v in inp.current_velocity) or any(abs(a) > REST for a in inp.current_acceleration)

    def command(self, braking: bool) -> None:
        inp = self.inp
        if braking or self.blocked is not None or (self.goal is None and not self.held):
            inp.control_interface = ControlInterface.Velocity
            inp.target_velocity = [0.0] * len(inp.target_velocity)
        elif self.goal is not None:
            inp.control_interface = ControlInterface.Position
            inp.target_position = self.goal
            inp.target_velocity = [0.0] * len(inp.target_velocity)
        else:
            inp.control_interface = ControlInterface.Velocity
            target = [0.0] * len(inp.target_velocity)
            target[self.key] = self.direction * inp.max_velocity[self.key]
            inp.target_velocity = target

    @property
    def finished(self) -> bool:
        """Standing still with nothing more to do."""
        if self.moving:
            return False
        if self.blocked is not None or self.goal is not None:
            return True
        return not self.held
