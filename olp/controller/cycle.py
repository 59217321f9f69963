"""The control cycle: the controller's clock, the 12 ms cycles a `step(dt)` runs, which motion
source moves the robot in each one, and how changes are announced.

In a cycle a held or braking jog moves the robot first, else a running program, else the guide
attached with `attach_guide` (hand-guiding, `olp.controller.leadthrough`: it moves the robot
through the controller's `command_joints`). Then a jog key pressed while a jog braked is taken
up, a stop in progress follows the robot, and `cycled` carries (clock s, joints) for sampling.

The parts mark what they changed with `touch` ("pose", "state", "messages", "program",
"pointer", "jog"); `changed` carries the set of those topics once per command or `step`, and a
message posted outside a cycle (`post`) is announced at once. A part of `VirtualController`
(it gets it as `ctl`).
"""

from __future__ import annotations

from olp.controller.jog_values import CYCLE
from olp.events import Event

TOPICS = ("pose", "state", "messages", "program", "pointer", "jog")


class ControlCycle:
    def __init__(self, ctl) -> None:
        self.ctl = ctl
        self.changed = Event()  # frozenset of TOPICS, once per call
        self.cycled = Event()  # (clock s, joints) after every control cycle: sampling, recording
        self.clock = 0.0  # s
        self.guide = None  # the attached hand-guiding device, if any
        self._pending: set[str] = set()
        self._in_cycle = False
        self._accumulated = 0.0

    # -- announcements ----------------------------------------------------------------------------

    def touch(self, *topics: str) -> None:
        """Mark topics changed; announced on `changed` when the command or step is done."""
        self._pending.update(topics)

    def flush(self) -> None:
        """Announce the topics changed since the last announcement, if any."""
        if self._pending:
            topics, self._pending = frozenset(self._pending), set()
            self.changed.emit(topics)

    def note(self, code: str, text: str, severity: str = "info") -> None:
        """A message, announced with the command or cycle it belongs to."""
        self.ctl.messages.post(code, text, severity, time=self.clock)

    def post(self, code: str, text: str, severity: str = "info") -> None:
        """Put a message into the message window (for motion sources such as lead-through); it
        is announced with the cycle it was posted in, or at once outside one."""
        self.note(code, text, severity)
        if not self._in_cycle:
            self.flush()

    # -- the cycles -------------------------------------------------------------------------------

    def step(self, dt: float = CYCLE) -> int:
        """Advance the controller clock by `dt` (s): runs the 12 ms cycles that fit, carrying the
        rest over. Returns the number of cycles run."""
        period = self.ctl.dt
        self._accumulated += dt
        cycles = int((self._accumulated + 1e-9) // period)
        self._accumulated -= cycles * period
        self._in_cycle = True
        try:
            for _ in range(cycles):
                self.run_one()
        finally:
            self._in_cycle = False
        self.flush()
        return cycles

    def run_one(self) -> None:
        """One control cycle: the motion source in charge moves the robot."""
        ctl = self.ctl
        self.clock += ctl.dt
        ctl.q_before = ctl.q
        jogger = ctl.jogger
        if jogger.active:
            result = jogger.step(ctl.q, ctl.ext)
            if result.verdict is not None:
                self.note(result.verdict.code, result.verdict.text, "warning")
            if not jogger.active:
                self.touch("jog")
            if result.ext is not None:
                if ctl.monitor.commit_external(result.ext):
                    ctl.executor.robot_left_path()
            elif ctl.monitor.commit(result.q, result.flange):
                ctl.executor.robot_left_path()
        elif ctl.executor.active:
            ctl.run.cycle()
        elif self.guide is not None:
            self.guide.control_cycle()
        ctl.jogging.start_queued()
        ctl.stops.sample()
        self.cycled.emit(self.clock, ctl.q)

    @property
    def moving(self) -> bool:
        ctl = self.ctl
        return ctl.jogger.moving or ctl.executor.active or bool(getattr(self.guide, "moving", False))

    # -- further motion sources (lead-through) ----------------------------------------------------

    def attach_guide(self, guide) -> None:
        """Let `guide` (an object with `control_cycle()`) move the robot in the cycles jogging
        and programs leave free; one guide at a time, a new one replaces the old."""
        self.guide = guide

    def detach_guide(self, guide) -> None:
        if self.guide is guide:
            self.guide = None
