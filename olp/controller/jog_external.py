"""Jogging the robot's external axes E1..En (a track, a positioner: `olp.controller.mechanisms`)
with the jog keys, for `olp.controller.jog.Jogger`.

As an axis jog of the arm: ruckig moves the jogged axis one step per control cycle (velocity
control while the key is held, position control for an increment: a track's in mm), at the jog
share of the axis's speed and acceleration, a track that carries the robot at most at the T1
cap. Before each step the point where braking would end is checked against the axes' software
limits and, with the mechanisms there, the guard's collision checks (`ExternalAxes.assess`);
"never deeper" as everywhere (`olp.controller.guard`).
"""

from __future__ import annotations

import numpy as np
from ruckig import ControlInterface, InputParameter, OutputParameter, Result, Ruckig, Trajectory

from olp.controller.guard import EPS_JOINT, Verdict
from olp.controller.jog_values import CAP_MARGIN, REST, ExternalAxes, JogMotion, JogResult


class ExternalRuckig:
    """Ruckig objects sized to the external axes (the jog's and the stopping point's)."""

    def __init__(self, n: int, dt: float) -> None:
        self.otg, self.out = Ruckig(n, dt), OutputParameter(n)
        self.brake, self.traj, self.brake_inp = Ruckig(n), Trajectory(n), InputParameter(n)
        self.brake_inp.control_interface = ControlInterface.Velocity
        self.brake_inp.target_velocity = [0.0] * n
        self.brake_inp.target_acceleration = [0.0] * n


class ExternalJog:
    """The ruckig objects of the external axes `axes` and the jog's steps with them."""

    def __init__(self, axes: ExternalAxes, dt: float) -> None:
        self.axes = axes
        self.ruckig = ExternalRuckig(len(axes), dt)

    def motion(self, q, ext, key: int, direction: int, increment, speeds, override: float, cap: float) -> JogMotion:
        """The jog of axis `key` (E1 = 0) in `direction` from the values `ext`, the arm standing
        at q; `override` is clipped to 1 % .. 100 %, `cap` (m/s) limits a track carrying the robot."""
        ext_axes, s, o = self.axes, speeds, max(min(override, 1.0), 0.01)
        vmax = s.axis_velocity * ext_axes.velocity
        vmax = np.where(ext_axes.carries_robot, np.minimum(vmax, CAP_MARGIN * cap), vmax) * o
        amax = s.axis_acceleration * ext_axes.acceleration
        jmax = s.axis_jerk * ext_axes.jerk
        ext = np.asarray(ext, dtype=float)
        m = JogMotion(key, direction, increment, None, ext, vmax, amax, jmax)
        if increment is not None and ext_axes.axes[key].prismatic:  # a track: the increment's mm
            m.goal[key] = float(ext[key]) + direction * increment.linear
        m.external = True
        m.looked = ext_axes.assess(np.asarray(q, dtype=float), ext)
        m.ext_slack = ext_axes.slack(ext)
        return m

    def brake(self, m: JogMotion, factor: float) -> None:
        """STOP 1: brake as hard as the axes allow (their acceleration times `factor`), never
        softer than the jog's own ramp."""
        m.inp.max_acceleration = [max(float(x), float(y)) for x, y in
                                  zip(factor * self.axes.acceleration, m.inp.max_acceleration)]

    def step(self, m: JogMotion, q: np.ndarray, ext: np.ndarray, guard) -> tuple[JogResult, bool]:
        """One cycle of the jog `m`: (what it did, whether the jog is over). The stopping point
        is checked before each step (`check`); a refused one brakes from where the axes are."""
        r = self.ruckig
        braking = m.blocked is not None or (m.goal is None and not m.held)
        m.command(braking)
        result = r.otg.update(m.inp, r.out)
        if result not in (Result.Working, Result.Finished):
            return JogResult(q, Verdict("jog", f"Jogging stopped: trajectory error {result}"), frozen=True, ext=ext), True
        verdict = None if braking else self.check(m, q, guard)
        if verdict is not None:
            m.blocked = verdict
            m.command(True)
            r.otg.update(m.inp, r.out)
        e_next = np.array(r.out.new_position, dtype=float)
        r.out.pass_to_input(m.inp)
        return JogResult(q, verdict, ext=e_next), bool(m.finished and (not m.held or m.goal is not None))

    def check(self, m: JogMotion, q: np.ndarray, guard) -> Verdict | None:
        """Is stopping after this step still allowed: the axes' software limits, then the guard
        with the mechanisms at the stopping point."""
        r, ext_axes = self.ruckig, self.axes
        out = r.out
        stop_at = list(out.new_position)
        if any(abs(v) > REST for v in out.new_velocity) or any(abs(a) > REST for a in out.new_acceleration):
            brake = r.brake_inp
            brake.current_position, brake.current_velocity = out.new_position, out.new_velocity
            brake.current_acceleration = out.new_acceleration
            brake.max_velocity, brake.max_acceleration = m.inp.max_velocity, m.inp.max_acceleration
            brake.max_jerk = m.inp.max_jerk
            r.brake.calculate(brake, r.traj)
            stop_at = list(r.traj.at_time(r.traj.duration)[0])
        e_stop = np.array(stop_at, dtype=float)
        slack = ext_axes.slack(e_stop)
        deeper = (slack < 0.0) & (slack < m.ext_slack - EPS_JOINT)
        if np.any(deeper):
            i = int(np.argmax(deeper))
            upper = e_stop[i] - ext_axes.lower[i] > ext_axes.upper[i] - e_stop[i]
            return Verdict("limit", f"Software limit switch {ext_axes.names[i]} {'+' if upper else '-'}")
        looked = ext_axes.assess(q, e_stop)
        verdict = guard.verdict(m.looked, looked)
        if verdict is None:
            m.looked, m.ext_slack = looked, slack
        return verdict
