"""Jogging: one key moves one axis, or the TCP along / about one axis of a coordinate system.

Every control cycle ruckig moves the jogged quantity one step (velocity control while a key is
held, position control for an increment, velocity zero to stop), so the motion is smooth and
jerk-limited. Before a step is taken the guard is asked about the state the robot would stop at
if it began braking after that step; if that state is not allowed, the robot brakes from where it
is now instead, and that stopping point was the one found allowed a cycle earlier. So jogging
stops before a software limit, a singularity or a collision and never passes through one.

Cartesian jogging works on a 6-vector s: (x, y, z) metres along and (rx, ry, rz) radians about
the axes of the chosen frame, counted from the pose at the key press; each step's pose is solved
by IK near the current joints. Speeds at 100 % jog override keep the TCP and the flange within
the T1 limit of 250 mm/s.

A released key brakes with the jog's own ramp (ruckig, the jog's acceleration and jerk); a STOP 1
(`brake`) brakes the same dof, so the robot keeps to the jog direction, with the axes' own limits
(for Cartesian jogs: the acceleration along the jog direction that keeps every axis within its
limits at the current pose).

The external axes E1..En jog the same way (`olp.controller.jog_external`).
"""

from __future__ import annotations

import math

import numpy as np
from ruckig import ControlInterface, InputParameter, OutputParameter, Result, Ruckig, Trajectory

from olp.controller.guard import MotionGuard, Verdict
from olp.controller.jog_external import ExternalJog
from olp.controller.jog_maps import AxisMap, AxisTurn, CartesianMap
from olp.controller.jog_values import (CAP_MARGIN, COORDINATES, CYCLE, REST, UNREACHABLE, ExternalAxes, Increment,
                                       JogMotion, JogResult, JogSpeeds)
from olp.controller.speed import MonitoredPoints
from olp.controller.state import T1_SPEED_LIMIT

class Jogger:
    """Runs one jog at a time; `step(q)` once per control cycle."""

    def __init__(self, robot, guard: MotionGuard, dt: float = CYCLE, speeds: JogSpeeds | None = None,
                 cap: float = T1_SPEED_LIMIT) -> None:
        self.robot, self.guard, self.dt = robot, guard, dt
        self.speeds = speeds or JogSpeeds()
        self.cap = cap
        n = robot.dof
        self._otg = Ruckig(n, dt)
        self._out = OutputParameter(n)
        self._brake = Ruckig(n)
        self._brake_traj = Trajectory(n)
        self._brake_inp = InputParameter(n)  # reused every cycle: only the state changes
        self._brake_inp.control_interface = ControlInterface.Velocity
        self._brake_inp.target_velocity = [0.0] * n
        self._brake_inp.target_acceleration = [0.0] * n
        self.motion: JogMotion | None = None
        self.axes = AxisMap(robot)
        self.external: ExternalAxes | None = None  # set by the controller for a robot with E1..En
        self._ext: ExternalJog | None = None  # made at the first external axis jog

    # -- keys ---------------------------------------------------------------------------------

    @property
    def active(self) -> bool:
        return self.motion is not None

    @property
    def moving(self) -> bool:
        return self.motion is not None and self.motion.moving

    def press(self, q, key: int, direction: int, *, coordinates: str, increment: Increment | None,
              override: float, base: np.ndarray, tool: np.ndarray, frame_rotation: np.ndarray | None = None,
              points: MonitoredPoints | None = None) -> bool:
        """Start jogging `key` (axis index, or 0..5 = x y z rx ry rz) in `direction` (+1/-1).
        Returns False while another jog is still moving (one jog at a time)."""
        if coordinates not in COORDINATES:
            raise ValueError(f"coordinates must be one of {COORDINATES}, not {coordinates!r}")
        if direction not in (1, -1):
            raise ValueError("direction must be +1 or -1")
        m = self.motion
        if m is not None:
            if (m.key == key and m.direction == direction and m.goal is None and m.blocked is None
                    and not m.emergency):
                m.held = True  # pressed again while still coasting: carry on
                return True
            if m.moving:
                return False
        q = np.asarray(q, dtype=float)
        s, o = self.speeds, max(min(override, 1.0), 0.01)
        n = self.robot.dof
        if coordinates == "axis":
            if not 0 <= key < n:
                raise ValueError(f"axis index {key} is out of range (0..{n - 1})")
            points = points or MonitoredPoints(self.robot, base, tool)
            axes = self.axes
            if axes.coupled(key):  # FANUC's J2: the controller's axis values move, one at a time
                lever = points.levers_along(q, axes.matrix)
                vmax = np.minimum(s.axis_velocity * axes.limits(self.robot.velocity_limits),
                                  CAP_MARGIN * self.cap / np.maximum(lever, 1e-6)) * o
                amax = s.axis_acceleration * axes.limits(self.robot.acceleration_limits)
                jmax = s.axis_jerk * axes.limits(self.robot.jerk_limits)
                self.motion = JogMotion(key, direction, increment, None, axes.values(q), vmax, amax, jmax)
                self.motion.axes = axes
                self.motion.turn = AxisTurn(self.robot, q, key, np.flatnonzero(np.abs(axes.matrix[:, key]) > 1e-12))
            else:
                lever = points.levers(q)
                vmax = np.minimum(s.axis_velocity * self.robot.velocity_limits,
                                  CAP_MARGIN * self.cap / np.maximum(lever, 1e-6)) * o
                amax = s.axis_acceleration * self.robot.acceleration_limits
                jmax = s.axis_jerk * self.robot.jerk_limits
                sign = float(self.robot.controller.axis_sign[key])
                self.motion = JogMotion(key, direction * (1 if sign > 0 else -1), increment, None, q, vmax, amax,
                                      jmax)
                self.motion.turn = AxisTurn(self.robot, q, key)
        else:
            if not 0 <= key < 6:
                raise ValueError(f"Cartesian key {key} is out of range (0..5)")
            if frame_rotation is None:
                raise ValueError("Cartesian jogging needs the frame's rotation")
            reach = float(np.linalg.norm(np.asarray(tool)[:3, 3]))  # TCP to flange: the flange's lever
            angular = min(s.angular_velocity, CAP_MARGIN * self.cap / max(reach, 1e-6))
            vmax = np.array([s.linear_velocity * CAP_MARGIN] * 3 + [angular] * 3) * o
            amax = np.array([s.linear_acceleration] * 3 + [s.angular_acceleration] * 3)
            jmax = np.array([s.linear_jerk] * 3 + [s.angular_jerk] * 3)
            mapping = CartesianMap(self.robot, base, tool, q, frame_rotation)
            self.motion = JogMotion(key, direction, increment, mapping, np.zeros(6), vmax, amax, jmax)
        self.motion.looked = self.guard.assess(q, singular=self.motion.cartesian is not None)
        return True

    def press_external(self, q, ext, key: int, direction: int, *, increment: Increment | None,
                       override: float) -> bool:
        """Start jogging external axis `key` (E1 = 0) in `direction`, the arm standing at q: at
        the jog share of the axis's speed and acceleration, a track that carries the robot at most
        the T1 cap. False while another jog is still moving."""
        ext_axes = self.external
        if ext_axes is None or not 0 <= key < len(ext_axes):
            raise ValueError(f"external axis {key + 1} does not exist (the robot has "
                             f"{0 if ext_axes is None else len(ext_axes)})")
        if direction not in (1, -1):
            raise ValueError("direction must be +1 or -1")
        m = self.motion
        if m is not None:
            if (m.external and m.key == key and m.direction == direction and m.goal is None and m.blocked is None
                    and not m.emergency):
                m.held = True
                return True
            if m.moving:
                return False
        if self._ext is None or self._ext.axes is not ext_axes:
            self._ext = ExternalJog(ext_axes, self.dt)
        self.motion = self._ext.motion(q, ext, key, direction, increment, self.speeds, override, self.cap)
        return True

    def release(self, key: int | None = None) -> None:
        """Let go of a key (None: any). A continuous jog brakes; an increment completes."""
        m = self.motion
        if m is not None and (key is None or m.key == key):
            m.held = False

    def stop(self) -> None:
        """STOP 2: brake with the jog's ramp, an increment too (it does not complete)."""
        m = self.motion
        if m is not None:
            m.held = False
            m.goal = None

    def brake(self, q, factor: float = 1.0) -> None:
        """STOP 1: brake the jogged dof as hard as the axes allow (their acceleration and jerk
        limits times `factor`), never softer than the jog's own ramp."""
        m = self.motion
        if m is None:
            return
        self.stop()
        m.emergency = True
        if m.external:
            self._ext.brake(m, factor)
            return
        acc = factor * self.robot.acceleration_limits
        jerk = factor * self.robot.jerk_limits
        if m.cartesian is None:
            a, j = (acc, jerk) if m.axes is None else (m.axes.limits(acc), m.axes.limits(jerk))
        else:
            a, j = np.asarray(m.inp.max_acceleration), np.asarray(m.inp.max_jerk)
            q = np.asarray(q, dtype=float)
            for k, v in enumerate(m.inp.current_velocity):
                if abs(v) <= REST:
                    continue
                h = 1e-5 if k < 3 else 1e-4  # m, rad: small against a cycle's step
                s = list(m.inp.current_position)
                s[k] += math.copysign(h, v)
                q_ahead = m.cartesian.joints(s, q)
                if q_ahead is None:
                    continue
                lever = np.abs(q_ahead - q) / h  # rad per m (rad) along the jog direction
                lever = np.maximum(lever, 1e-9)
                a[k] = max(a[k], float(np.min(acc / lever)))
                j[k] = max(j[k], float(np.min(jerk / lever)))
        m.inp.max_acceleration = [max(float(x), float(y)) for x, y in zip(a, m.inp.max_acceleration)]
        m.inp.max_jerk = [max(float(x), float(y)) for x, y in zip(j, m.inp.max_jerk)]

    def halt(self) -> None:
        """Stand still at once (STOP 0): the jog is over."""
        self.motion = None

    def close(self) -> None:
        """Drop the ruckig objects now (nanobind complains about any still alive at exit)."""
        self.motion = None
        self._otg = self._out = self._brake = self._brake_traj = self._brake_inp = None
        self._ext = None

    # -- the control cycle ----------------------------------------------------------------------

    def step(self, q, ext=None) -> JogResult:
        m = self.motion
        q = np.asarray(q, dtype=float)
        if m is None:
            return JogResult(q)
        if m.external:
            result, over = self._ext.step(m, q, np.asarray(ext, dtype=float), self.guard)
            if over:
                self.motion = None
            return result
        braking = m.blocked is not None or (m.goal is None and not m.held)
        m.command(braking)
        result = self._otg.update(m.inp, self._out)
        if result not in (Result.Working, Result.Finished):
            self.motion = None
            return JogResult(q, Verdict("jog", f"Jogging stopped: trajectory error {result}"), frozen=True)
        q_next = self._joints(m, self._out.new_position, q)
        flange = self._flange_of(m, q_next)
        verdict = None
        if q_next is None:
            verdict = UNREACHABLE
        elif not braking:
            verdict = self._check(m, q, q_next)
        if verdict is not None:
            m.blocked = verdict
            m.command(True)  # brake from the current state: its stopping point was checked
            self._otg.update(m.inp, self._out)
            q_next = self._joints(m, self._out.new_position, q)
            flange = self._flange_of(m, q_next)
            if q_next is None or not self._continuous(q, q_next, self.dt):
                self.motion = None  # cannot even brake smoothly: stand still
                return JogResult(q, verdict, frozen=True)
        elif q_next is not None and braking and not self._continuous(q, q_next, self.dt):
            self.motion = None
            return JogResult(q, Verdict("singularity", self.guard.singularity_text(q)), frozen=True)
        self._out.pass_to_input(m.inp)
        if m.finished:
            if not m.held or m.goal is not None:
                self.motion = None
        return JogResult(q_next, verdict, flange=flange)

    @staticmethod
    def _flange_of(m: JogMotion, q_next) -> np.ndarray | None:
        """q_next's flange pose in the robot base as the jog knows it (speed monitoring needs no
        FK then): the pose IK just solved it for, or the turn of the jogged axis."""
        if q_next is None:
            return None
        if m.cartesian is not None:
            return m.cartesian.last_flange
        return m.turn.flange(q_next) if m.turn is not None else None

    def _joints(self, m: JogMotion, position, near) -> np.ndarray | None:
        if m.cartesian is None:
            return np.asarray(position, dtype=float) if m.axes is None else m.axes.joints(position)
        return m.cartesian.joints(position, near)

    def _check(self, m: JogMotion, q, q_next) -> Verdict | None:
        """Is the step to q_next allowed, and is stopping after it still allowed?"""
        if m.cartesian is not None and not self._continuous(q, q_next, self.dt):
            return Verdict("singularity", self.guard.singularity_text(q))
        stop_at, brake_time = self._stopping_point(m)
        q_stop = self._joints(m, stop_at, q_next)
        if q_stop is None:
            return UNREACHABLE
        if m.cartesian is not None and not self._continuous(q_next, q_stop, max(brake_time, self.dt), 1.5):
            return Verdict("singularity", self.guard.singularity_text(q_next))
        looked = self.guard.assess(q_stop, singular=m.cartesian is not None)
        verdict = self.guard.verdict(m.looked, looked)
        if verdict is None:
            m.looked = looked
        return verdict

    def _stopping_point(self, m: JogMotion) -> tuple[list, float]:
        """Where braking right after this step would end, and how long it would take."""
        out = self._out
        velocity, acceleration = out.new_velocity, out.new_acceleration
        if all(abs(v) <= REST for v in velocity) and all(abs(a) <= REST for a in acceleration):
            return list(out.new_position), 0.0
        brake = self._brake_inp
        brake.current_position = out.new_position
        brake.current_velocity = velocity
        brake.current_acceleration = acceleration
        brake.max_velocity = m.inp.max_velocity
        brake.max_acceleration = m.inp.max_acceleration
        brake.max_jerk = m.inp.max_jerk
        self._brake.calculate(brake, self._brake_traj)
        duration = self._brake_traj.duration
        return list(self._brake_traj.at_time(duration)[0]), duration

    def _continuous(self, q0, q1, seconds: float, slack: float = 1.0) -> bool:
        """Joints move no faster than their limits allow: no IK jump (which means a singularity)."""
        step = np.abs(np.asarray(q1) - np.asarray(q0))
        return bool(np.all(step <= self.robot.velocity_limits * seconds * slack + 1e-9))
