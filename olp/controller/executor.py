"""Running the program: the program pointer, BCO, step forward and backward, run, stop, resume.

A planned window (olp.controller.window: the Plan, planned from where the robot stands) is played
along its time axis tau at a path rate (fraction of programmed speed): the rate follows the override
with a ramp, is cut so no sample of TCP or flange exceeds the T1 limit, and brakes to a standstill
where a step ends. Playing tau backwards retraces the path. Stops brake the path rate
(olp.controller.path_brake).

BCO (block coincidence): after the pointer is moved, or when the robot is not where the program
left it, the first start drives to the end point of the motion at the pointer at most at T1 speed;
"BCO reached" ends it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from olp.controller.path_brake import PathBrake
from olp.controller.state import T1_SPEED_LIMIT
from olp.controller.stepping import STEP_KINDS
from olp.controller.window import Plan, WindowPlanner
from olp.errors import OlpError

RATE_ACCELERATION = 3.0  # 1/s: how fast the path rate may change (STOP ramp: 1 -> 0 in 0.33 s)
CAP_MARGIN = 0.98  # program runs aim this far under the speed cap
EPS_TAU = 1e-9
MAX_HISTORY = 200


@dataclass
class StepOutcome:
    """What one control cycle of the executor did; the controller turns it into messages."""

    q: np.ndarray
    moved: bool = False
    finished: str | None = None  # "bco", "step", "window", "backward", "end", "stopped"
    ext: np.ndarray | None = None  # the external axes' new values (SI), for a robot with any
    outputs: list = field(default_factory=list)  # (signal, value) set during this cycle


class Executor:
    """`context()` returns (robot, program, cell, placement, document version) at call time;
    `origins()` (optional) where each line of that program came from (`olp.program.unroll`
    origins), for stepping over and out of calls (`step_kind`, `olp.controller.stepping`).
    `external()` (optional) gives the robot's external axes now (SI, empty without any): a
    robot with external axes is planned with them (`olp.motion.external`), the frames and its
    base where they stand, and they move with the plan."""

    def __init__(self, context, dt: float, origins=None, external=None) -> None:
        self._context = context
        self._windows = WindowPlanner(context, external or (lambda: np.zeros(0)), origins)
        self.dt = dt
        self.pointer: int | None = 0
        self.bco_pending = True
        self.step_mode = True  # single step or GO
        self.step_kind = "into"  # what a single step runs (olp.controller.stepping.STEP_KINDS)
        self.plan: Plan | None = None
        self.history: list[Plan] = []
        self.running = False
        self.direction = 1
        self.stop_tau = 0.0
        self.rate = 0.0
        self.rate_acceleration = 0.0  # d rate / dt of the last cycle (1/s)
        self.braking: int | None = None  # stop category of a stop in progress (1 or 2)
        self.brake_factor = 1.0
        self.outputs: dict[str, bool] = {}
        self._brake = PathBrake(dt)

    # -- pointer --------------------------------------------------------------------------------

    @property
    def active(self) -> bool:
        """Running, or still ramping down after a stop."""
        return self.running or self.rate > 0.0

    def set_step_kind(self, kind: str) -> None:
        if kind not in STEP_KINDS:
            raise ValueError(f"step mode is one of {', '.join(STEP_KINDS)}, not {kind!r}")
        self.step_kind = kind

    def set_pointer(self, line: int | None) -> None:
        """Block selection: the next start begins with a BCO run to this line's motion."""
        _, program, *_ = self._context()
        n = len(program.instructions)
        if line is not None and not 0 <= line < max(n, 1):
            raise ValueError(f"line {line + 1} does not exist (the program has {n} lines)")
        self.halt()
        self.pointer = line if n else None
        self.bco_pending = True
        self.plan, self.history = None, []

    def robot_left_path(self) -> None:
        """The robot was jogged: the executed path cannot be retraced any more."""
        self.history = []
        if self.plan is not None and not self.active:
            self.plan = None

    def program_edited(self, inserted_at: int | None = None, removed_at: int | None = None) -> None:
        """Keep the pointer on its line when lines are inserted or deleted before it."""
        if self.pointer is None:
            return
        if inserted_at is not None and inserted_at <= self.pointer:
            self.pointer += 1
        if removed_at is not None and removed_at < self.pointer:
            self.pointer -= 1

    # -- start / stop -----------------------------------------------------------------------------

    def start(self, q, *, backward: bool = False, go: bool = False) -> str | None:
        """Prepare and begin motion; returns why not (a message) or None."""
        q = np.asarray(q, dtype=float)
        self.step_mode = not go or backward
        robot, program, cell, placement, version = self._context()
        if not program.instructions:
            return "The program is empty"
        if self.pointer is None:
            self.pointer = 0
        plan = self.plan
        if plan is not None and (plan.version != version or not self._windows.on(plan, q)):
            plan, self.history = None, []
        if backward:
            return self._start_backward(plan, q)
        if plan is not None and plan.tau < plan.end - EPS_TAU:
            return self._go(plan, +1, self._forward_stop(plan))
        try:
            plan = self._windows.next_plan(q, self.pointer, bco=self.bco_pending, step_mode=self.step_mode,
                                           step_kind=self.step_kind)
        except OlpError as err:
            return f"Planning: {err.message}"
        except (KeyError, ValueError) as err:
            return f"Planning: {err.args[0] if err.args else err}"
        if isinstance(plan, str):
            return plan
        self.plan = plan
        self.history = (self.history + [plan])[-MAX_HISTORY:]
        return self._go(plan, +1, self._forward_stop(plan))

    def stop(self) -> None:
        """STOP 2 (STOP key, start key released): ramp down on the path; start resumes."""
        self.running = False
        if self.braking is None and self.rate > 0.0:
            self.braking = 2

    def brake(self, factor: float = 1.0) -> None:
        """STOP 1: brake on the path as hard as the axes allow (their acceleration and jerk limits
        times `factor`); still on the path afterwards, so start resumes once allowed again."""
        self.running = False
        if self.rate > 0.0:
            self.braking = 1
            self.brake_factor = float(factor)

    def halt(self) -> None:
        """Stand still at once (STOP 0, pointer moved): still on the path, so start resumes."""
        self.running = False
        self.rate = 0.0
        self.rate_acceleration = 0.0
        self.braking = None

    def close(self) -> None:
        """Drop the ruckig objects now (nanobind complains about any still alive at exit)."""
        self._brake.close()

    # -- the control cycle --------------------------------------------------------------------------

    def step(self, q, override: float, cap: float | None) -> StepOutcome:
        plan = self.plan
        q = np.asarray(q, dtype=float)
        if plan is None or not self.active:
            return StepOutcome(q)
        d, dt, tau = self.direction, self.dt, plan.tau
        remaining = max((self.stop_tau - tau) * d, 0.0)
        if plan.kind == "bco":
            cap = T1_SPEED_LIMIT if cap is None else min(cap, T1_SPEED_LIMIT)
        if self.running:
            self.braking = None
            target = override
            if plan.rest_at(tau):
                rate = target
            elif target > self.rate:
                rate = min(target, self.rate + RATE_ACCELERATION * dt)
            else:
                rate = max(target, self.rate - RATE_ACCELERATION * dt)
            if not plan.rest_at(self.stop_tau):  # stopping where the plan itself does not: brake
                rate = min(rate, math.sqrt(2.0 * RATE_ACCELERATION * remaining))
            advance = rate * dt
        else:
            rate, advance = self._brake_step(plan, tau)
        if cap is not None:
            capped = min(rate, plan.cap_rate(tau, tau + d * rate * dt, CAP_MARGIN * cap))
            if capped < rate:
                rate, advance = capped, min(advance, capped * dt)
        self.rate_acceleration = (rate - self.rate) / dt
        self.rate = rate if self.running or rate > 0 else 0.0
        new_tau = tau + d * advance
        reached = advance >= remaining - EPS_TAU
        if reached:
            new_tau = self.stop_tau
        outcome = StepOutcome(plan.q_at(new_tau), moved=new_tau != tau, ext=plan.ext_at(new_tau))
        if d > 0:
            for k, (time, line, kind, item) in enumerate(plan.events):
                if k not in plan.fired and time <= new_tau + EPS_TAU:
                    plan.fired.add(k)
                    if kind == "output":
                        self.outputs[item.signal] = item.value
                        outcome.outputs.append((item.signal, item.value))
        plan.tau = new_tau
        self._follow_pointer(plan, new_tau)
        if reached:
            self.running, self.rate, self.braking, self.rate_acceleration = False, 0.0, None, 0.0
            outcome.finished = self._finish(plan)
        elif not self.running and self.rate == 0.0:
            self.braking, self.rate_acceleration = None, 0.0
            outcome.finished = "stopped"
        return outcome

    def _brake_step(self, plan: Plan, tau: float) -> tuple[float, float]:
        """One cycle of braking the path rate: (new rate, tau advanced in this cycle)."""
        robot, program, *_ = self._context()
        if (self.braking or 2) == 1:
            deceleration, jerk = self._brake.limits(robot, plan, tau, self.rate, self.direction, self.brake_factor)
        else:
            deceleration, jerk = self._brake.limits(robot, plan, tau, self.rate, self.direction,
                                                    *self._brake.normal_ramp(program, plan, tau))
        return self._brake.step(self.rate, self.rate_acceleration, deceleration, jerk)

    # -- stepping bookkeeping ---------------------------------------------------------------------------

    def _go(self, plan: Plan, direction: int, stop_tau: float) -> None:
        self.direction, self.stop_tau = direction, stop_tau
        self.running, self.braking = True, None
        return None

    def _forward_stop(self, plan: Plan) -> float:
        if self.step_mode and (self.step_kind in ("into", "instruction") or plan.kind != "program"):
            for _, _, end in plan.segments:
                if end > plan.tau + EPS_TAU:
                    return end
        return plan.end

    def _start_backward(self, plan: Plan | None, q) -> str | None:
        if plan is None or plan.tau <= EPS_TAU:
            earlier = self.history[-2] if plan is not None and len(self.history) >= 2 else None
            if earlier is None or earlier.kind != "program" or not self._windows.on(replace(earlier, tau=earlier.end), q):
                return "Backward motion not possible: start of the executed path"
            self.history.pop()
            plan = self.plan = earlier
            plan.tau = plan.end
        if plan.kind != "program":
            return "Backward motion not possible over a BCO run"
        starts = [start for _, start, _ in plan.segments if start < plan.tau - EPS_TAU]
        return self._go(plan, -1, max(starts) if starts else 0.0)

    def _follow_pointer(self, plan: Plan, tau: float) -> None:
        if plan.kind == "bco":
            return
        if self.direction > 0:
            self.pointer = plan.line_at(tau) if tau < plan.end - EPS_TAU else plan.last
        else:
            done = [line for line, _, end in plan.segments if end <= tau + EPS_TAU]
            self.pointer = done[-1] if done else (plan.origin if plan.origin is not None else self.pointer)

    def _finish(self, plan: Plan) -> str:
        if plan.kind == "bco":
            self.pointer, self.bco_pending = plan.last, False
            return "bco"
        if self.direction < 0:
            return "backward"
        if plan.tau < plan.end - EPS_TAU:
            return "step"  # a motion step inside a window
        _, program, *_ = self._context()
        return "end" if plan.last >= len(program.instructions) - 1 else "window"


