"""The controller's safety reactions: T1 speed monitoring of every commanded pose, and the stop
categories (`olp.controller.stops`) carried out on jogging, the program and a guide.

Both are parts of `VirtualController` (they get it as `ctl` for the robot, the motion sources
and the message list) and own their state: the monitored points, the stop in progress and the
record of the last one.
"""

from __future__ import annotations

import numpy as np

from olp.controller.speed import MonitoredPoints
from olp.controller.stops import StopCategory, StopMeter, StopRecord, reactions

MONITOR_TOLERANCE = 1.002  # speed monitoring trips this far above the cap (rounding only)


class SpeedMonitor:
    """The points T1 speed monitoring watches (TCP first, flange) for the active tool, and the
    check of every new pose against the speed cap."""

    def __init__(self, ctl) -> None:
        self.ctl = ctl
        self.renew()

    def renew(self) -> None:
        """Follow the active tool."""
        ctl = self.ctl
        self._last = None
        self.points = MonitoredPoints(ctl.robot, ctl.base_matrix, ctl.cell.tool(ctl.tool).tcp.matrix)

    def commit_external(self, ext) -> bool:
        """Take the external axes' new values unless speed monitoring objects (a track carries
        the TCP and the flange with it); True if they moved."""
        ctl = self.ctl
        ext = np.asarray(ext, dtype=float)
        if np.array_equal(ext, ctl.ext):
            return False
        before = self.points_at(ctl.q)
        old, ctl.ext = ctl.ext, ext
        self.renew()  # the base where the track has it now
        if ctl.placement.on is not None:
            limit = ctl.safety.speed_limit
            cap = min(limit or np.inf, ctl.jogger.cap) if ctl.jogger.active else (limit or np.inf)
            speed = np.linalg.norm(self.points.points(ctl.q) - before, axis=1).max() / ctl.dt
            if speed > cap * MONITOR_TOLERANCE:
                ctl.ext = old
                self.renew()
                text = f"Speed monitoring: {speed * 1000:.0f} mm/s exceeds {cap * 1000:.0f} mm/s"
                ctl.stops.begin("speed", text)
                ctl.note("speed", text, "error")
                return False
        ctl.touch("pose")
        return True

    def points_at(self, q) -> np.ndarray:
        """Monitored points of q, reusing the last cycle's (they are the dearest part of monitoring)."""
        last = self._last
        if last is not None and np.array_equal(last[0], q):
            return last[1]
        return self.points.points(q)

    def tcp_at(self, q) -> np.ndarray:
        return self.points_at(q)[0]

    def commit(self, q, flange: np.ndarray | None = None) -> bool:
        """Take the new joints unless speed monitoring objects; True if the robot moved.
        `flange`: q's flange pose in the robot base if the caller knows it (saves the FK)."""
        ctl = self.ctl
        q = np.asarray(q, dtype=float)
        if np.array_equal(q, ctl.q):
            return False
        limit = ctl.safety.speed_limit
        cap = limit if not ctl.jogger.active else min(limit or np.inf, ctl.jogger.cap)
        if cap is not None and np.isfinite(cap):
            points = self.points.points(q) if flange is None else self.points.points_of_flange(flange)
            moved = np.linalg.norm(points - self.points_at(ctl.q), axis=1).max()
            self._last = (q, points)
            speed = moved / ctl.dt
            if speed > cap * MONITOR_TOLERANCE:
                text = f"Speed monitoring: {speed * 1000:.0f} mm/s exceeds {cap * 1000:.0f} mm/s"
                ctl.stops.begin("speed", text)
                ctl.note("speed", text, "error")
                return False
        ctl.q = q
        ctl.touch("pose")
        return True


class Stops:
    """Which trigger brakes how (the reaction table), the stop in progress and `last_stop`."""

    def __init__(self, ctl, table=None) -> None:
        self.ctl = ctl
        self.reactions = reactions(table)
        self.last: StopRecord | None = None  # the last stop of a moving robot
        self._meter: StopMeter | None = None  # the stop in progress

    @property
    def category(self) -> StopCategory | None:
        """The category of the stop in progress (the robot still brakes), or None."""
        return self._meter.category if self._meter is not None else None

    @property
    def braking(self) -> bool:
        return self._meter is not None

    @property
    def drives_on(self) -> bool:
        """The drives as the robot has them: on while a stop still brakes (a STOP 1 switches
        them off at standstill), otherwise as the safety state commands (`safety.drives_on`)."""
        return self.ctl.safety.drives_on or self.braking

    def refusal(self) -> str | None:
        if self.category is StopCategory.STOP1:
            return "Robot braking (STOP 1): wait until it stands"
        return None

    def on_trigger(self, code: str, text: str) -> None:
        """The safety state's stop: the enabling switch, the E-stop, drives off."""
        moving = self.ctl.moving
        self.begin(code, text)
        if moving and code in ("enabling", "panic", "drives"):
            self.ctl.note(code, text, "warning")

    def _start_meter(self, category, code: str, text: str) -> StopMeter:
        ctl, monitor = self.ctl, self.ctl.monitor
        tcp = monitor.tcp_at(ctl.q)
        speed = float(np.linalg.norm(tcp - monitor.tcp_at(ctl.q_before))) / ctl.dt
        return StopMeter(category, code, text, ctl.clock, ctl.q, tcp, speed)

    def begin(self, code: str, text: str) -> None:
        """React to a stop trigger with the category the reaction table gives it."""
        ctl = self.ctl
        category = self.reactions.get(code, StopCategory.STOP1)
        moving = ctl.moving
        ctl.run.start_held = False
        current = self._meter
        if current is not None and category >= current.category:
            if category is StopCategory.STOP2:  # a second soft stop: the first one's record stands
                ctl.jogger.stop()
                ctl.executor.stop()
            return  # already braking at least this hard
        if moving:
            self._meter = self._start_meter(category, code, text)
        if category is StopCategory.STOP0 or not moving:
            self.halt()
            if moving:
                self.end()
            return
        factor = ctl.settings.brake_factor
        if category is StopCategory.STOP1:
            ctl.jogger.brake(ctl.q, factor)
            ctl.executor.brake(factor)
        else:
            ctl.jogger.stop()
            ctl.executor.stop()
        if ctl.guide is not None and hasattr(ctl.guide, "brake"):
            ctl.guide.brake(int(category), factor)
        ctl.touch("jog", "pointer", "state")

    def measure(self, code: str, text: str) -> None:
        """Start measuring a STOP 2 that the caller carries out itself."""
        if self.ctl.moving and self._meter is None:
            self._meter = self._start_meter(self.reactions.get(code, StopCategory.STOP2), code, text)

    def sample(self) -> None:
        """Once per cycle: follow the braking robot; the stop ends when it stands."""
        if self._meter is not None:
            self._meter.add(self.ctl.q, self.ctl.monitor.tcp_at(self.ctl.q))
            if not self.ctl.moving:
                self.end()

    def end(self) -> None:
        meter, self._meter = self._meter, None
        self.last = meter.record(self.ctl.clock)
        if meter.category is StopCategory.STOP1:
            self.halt()  # standstill: the drives go off, nothing carries on
        self.ctl.touch("state")

    def cancel_soft(self) -> None:
        """Start or a jog key again while a STOP 2 still ramps down: that stop never ended."""
        if self._meter is not None and self._meter.category is StopCategory.STOP2:
            self._meter = None

    def halt(self) -> None:
        """Everything stands at once (STOP 0, or a STOP 1 at standstill)."""
        ctl = self.ctl
        ctl.jogger.halt()
        ctl.executor.halt()
        if ctl.guide is not None and hasattr(ctl.guide, "brake"):
            ctl.guide.brake(0)
        ctl.run.start_held = False
        ctl.touch("jog", "pointer", "state")

    def stop_key(self) -> None:
        """The STOP key: STOP 2, ramp down on the path (start resumes); a jog brakes too."""
        ctl = self.ctl
        ctl.run.start_held = False
        if ctl.moving and self._meter is None:
            self.begin("stop", "STOP key")
        else:
            ctl.executor.stop()
            ctl.jogger.stop()
        ctl.touch("state")
