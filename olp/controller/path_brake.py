"""Braking on the path: the path rate (not the joints) brought to a standstill.

A one-dimensional ruckig profile brakes the rate with the deceleration and jerk that keep every
axis within its limits at the current point of the path (`limits`). STOP 2 (STOP key, start
released) brakes with the motion's normal ramp (`normal_ramp`): the axes' limits times the move's
acceleration (PTP) and the move's TCP path acceleration (LIN, CIRC, spline: the planner's default
unless programmed); STOP 1 brakes as hard as the axes allow: their limits times a brake factor, no
TCP limit.
"""

from __future__ import annotations

import math

import numpy as np
from ruckig import ControlInterface, InputParameter, OutputParameter, Result, Ruckig

from olp.motion import MotionOptions
from olp.program.instructions import MOVES, Ptp

RATE_REST = 1e-9  # path rate below which a braking plan stands


class PathBrake:
    """Brakes a plan's path rate, one control cycle of `dt` at a time."""

    def __init__(self, dt: float) -> None:
        self.dt = dt
        self._otg = Ruckig(1, dt)
        self._in = InputParameter(1)
        self._out = OutputParameter(1)

    def close(self) -> None:
        """Drop the ruckig objects now (nanobind complains about any still alive at exit)."""
        self._otg = self._in = self._out = None

    @staticmethod
    def limits(robot, plan, tau: float, rate: float, direction: int, factor: float,
               tcp_acceleration: float = math.inf) -> tuple[float, float]:
        """The path rate's deceleration (1/s) and jerk (1/s^2) that keep every axis within its
        acceleration and jerk limits (times `factor`) at tau, at this rate, and TCP and flange
        within `tcp_acceleration` (m/s^2). The axis acceleration is q'' r^2 + q' dr/dt (q' =
        dq/dtau signed by the direction), so dr/dt may go down to -(A + sign(q') q'' r^2) / |q'|."""
        qd, qdd = plan.derivatives_at(tau)
        g = direction * qd
        lever = np.abs(g)
        moving = lever > 1e-9
        if not moving.any():
            return math.inf, math.inf
        acc = factor * robot.acceleration_limits[moving]
        jerk = factor * robot.jerk_limits[moving]
        room = acc + np.sign(g[moving]) * qdd[moving] * rate * rate
        deceleration = float(np.min(np.maximum(room, 0.05 * acc) / lever[moving]))
        if math.isfinite(tcp_acceleration) and len(plan.speed):
            i = min(max(int(np.searchsorted(plan.t, tau, side="right")) - 1, 0), len(plan.speed) - 1)
            if plan.speed[i] > 1e-9:
                deceleration = min(deceleration, tcp_acceleration / float(plan.speed[i]))
        return deceleration, float(np.min(jerk / lever[moving]))

    @staticmethod
    def normal_ramp(program, plan, tau: float) -> tuple[float, float]:
        """(axis acceleration fraction, TCP path acceleration m/s^2) of the move at tau: what
        the planner accelerates and brakes that move with."""
        line = plan.line_at(tau)
        ins = program.instructions[line] if 0 <= line < len(program.instructions) else None
        acceleration = getattr(ins, "acceleration", None)
        if isinstance(ins, Ptp):
            return (1.0 if acceleration is None else float(acceleration)), math.inf
        if isinstance(ins, MOVES):
            return 1.0, MotionOptions().path_acceleration if acceleration is None else float(acceleration)
        return 1.0, math.inf

    def step(self, rate: float, rate_acceleration: float, deceleration: float,
             jerk: float) -> tuple[float, float]:
        """One cycle of braking the path rate within `deceleration` and `jerk` (from `limits`):
        (new rate, tau advanced in this cycle)."""
        if rate <= RATE_REST or not math.isfinite(deceleration):
            return 0.0, 0.0  # the plan stands here: nothing to brake
        inp, out = self._in, self._out
        inp.control_interface = ControlInterface.Velocity
        inp.current_position = [0.0]
        inp.current_velocity = [rate]
        inp.current_acceleration = [min(max(rate_acceleration, -deceleration), deceleration)]
        inp.target_velocity = [0.0]
        inp.target_acceleration = [0.0]
        inp.max_velocity = [2.0 * rate + 1.0]
        inp.max_acceleration = [deceleration]
        inp.max_jerk = [jerk if math.isfinite(jerk) else 1e3 * deceleration / self.dt]
        result = self._otg.update(inp, out)
        if result not in (Result.Working, Result.Finished):
            return 0.0, 0.0  # no profile: stand (never seen; a safe fallback)
        new_rate = max(float(out.new_velocity[0]), 0.0)
        advance = max(float(out.new_position[0]), 0.0)
        if result == Result.Finished or new_rate <= RATE_REST:
            new_rate = 0.0
        return new_rate, advance
