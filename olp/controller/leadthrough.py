"""Lead-through (hand-guiding): the operator pushes the TCP and the robot yields (issue 9).

An admittance law per Cartesian direction (`olp.controller.admittance`) turns the user's wrench
at the TCP (force N, torque N m, world axes) into a twist (m/s, rad/s, world axes, at the TCP):

    M dv/dt + D v + K x = P w        (M, D, K diagonal 6-vectors, x the offset from the anchor)

integrated every control cycle; P keeps the directions the mode allows (free, translation,
rotation, one axis, a plane, floating), the others are held at the pose the guiding started
from. The twist goes to joint velocities by damped least squares, slowed down near a
singularity, and each step is scaled so no joint passes its software limit and neither the TCP
nor the flange exceeds the T1 speed (`olp.controller.guided_step`); the controller's
`MotionGuard` refuses any step deeper into a singularity or a collision margin: the robot stops
there (the user can pull it back out). With no wrench the velocity decays through the damping
and is then exactly zero: the arm is gravity-compensated and passive, it stays where it was
released.

    lt = LeadThrough(ctl, mode="axis", axis=(1, 0, 0), frame="world")
    lt.apply_wrench((20, 0, 0), (0, 0, 0), 1.0)     # push 20 N along x for 1 s, then let go
    lt.step(0.5)                                    # let it settle

A LeadThrough attaches itself to its controller as the guide (`VirtualController.attach_guide`):
the controller's own cycle runs the admittance whenever neither jogging nor a program moves the
robot, so a GUI that steps the controller in real time only has to `push` and `release`;
`step` / `cycle` here just step the controller. Guiding is allowed only in T1 with the enabling
switch held in the middle; otherwise nothing moves and the reason goes to the controller's
message list (code "refused").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olp.controller import admittance, guided_step
from olp.controller.admittance import DEFAULT_DAMPING, DEFAULT_FLOATING_STIFFNESS, DEFAULT_MASS, MODES, REST_TWIST
from olp.controller.jog_values import CYCLE
from olp.controller.state import Mode

__all__ = ["BRAKING", "DEFAULT_DAMPING", "DEFAULT_FLOATING_STIFFNESS", "DEFAULT_MASS", "FRAMES", "LeadThrough",
           "MODES", "StepResult"]

FRAMES = ("world", "robot", "base", "tool")
# deceleration of a guided TCP when a stop brakes it (m/s^2, rad/s^2): STOP 2 the path
# acceleration programs have by default, STOP 1 harder (the brake factor scales both)
BRAKING = {1: (5.0, 20.0), 2: (2.0, 8.0)}


@dataclass(frozen=True)
class StepResult:
    moved: bool
    verdict: object = None  # olp.controller.guard.Verdict that stopped the motion, if any
    scale: float = 1.0  # how much of the commanded step was taken


class LeadThrough:
    """Hand-guiding for one `VirtualController`.

    mode: 'free', 'translation', 'rotation', 'axis' (along `axis`), 'plane' (normal `normal`),
    'floating' (all directions, springs of `stiffness` back to the anchor; make some small or
    zero to float in them). `frame` ('world', 'robot', 'base' = the controller's active base,
    'tool') is the frame `axis` / `normal` and the floating stiffness directions are given in.
    mass, damping, stiffness: 6-vectors (x y z rx ry rz) or scalars."""

    def __init__(self, controller, mode: str = "free", *, mass=DEFAULT_MASS, damping=DEFAULT_DAMPING,
                 stiffness=None, axis=(1.0, 0.0, 0.0), normal=(0.0, 0.0, 1.0), frame: str = "world") -> None:
        self.ctl = controller
        self.mass, self.damping, self.stiffness = admittance.gains(mass, damping, stiffness, mode)
        self.force = np.zeros(3)
        self.torque = np.zeros(3)
        self.twist = np.zeros(6)
        self.anchor: np.ndarray | None = None  # TCP pose (world 4x4) the guiding started from
        self.stopped_by = None  # the last Verdict that stopped the motion
        self._checks = guided_step.StepCheck()  # the guard's verdicts, where the arm stands kept
        self._refused: str | None = None  # the refusal last posted
        self._last_q: np.ndarray | None = None  # the joints the last cycle left the robot at
        self._last = None  # (tool, base) of the last cycle
        self._settled = False  # at rest with nothing left to correct: cycles can be skipped
        self._braking: tuple[float, float] | None = None  # decelerations while a stop brakes
        self.last = StepResult(False)  # what the last control cycle did
        self.set_mode(mode, axis=axis, normal=normal, frame=frame)
        controller.attach_guide(self)

    def close(self) -> None:
        """Stop being the controller's guide."""
        self.release()
        self.ctl.detach_guide(self)

    # -- set-up -----------------------------------------------------------------------------

    def set_mode(self, mode: str, *, axis=None, normal=None, frame: str | None = None) -> None:
        if mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, not {mode!r}")
        frame = frame or getattr(self, "frame", "world")
        if frame not in FRAMES:
            raise ValueError(f"frame must be one of {FRAMES}, not {frame!r}")
        self.mode, self.frame = mode, frame
        if axis is not None:
            self.axis = admittance.unit(axis, "axis")
        if normal is not None:
            self.normal = admittance.unit(normal, "normal")
        self.twist = np.zeros(6)
        self.anchor = None
        self._settled = False

    def set_stiffness(self, stiffness) -> None:
        """The floating springs (N/m, N m/rad per direction of `frame`); zero floats freely."""
        self.stiffness = admittance.vec6(stiffness, "stiffness")
        self._settled = False

    def frame_rotation(self) -> np.ndarray:
        """The rotation (to world) of the frame axis, normal, springs and keys are given in."""
        ctl = self.ctl
        if self.frame == "world":
            return np.eye(3)
        if self.frame == "robot":
            return ctl.base_matrix[:3, :3]
        if self.frame == "base":
            return ctl.frame_pose(ctl.base).rotation
        return ctl.tcp_world.rotation

    def projection(self) -> np.ndarray:
        """6x6 projection onto the twist directions the mode lets move (world axes)."""
        return admittance.projection(self.mode, self.frame_rotation, self.axis, self.normal)

    # -- the user ------------------------------------------------------------------------------

    def refusal(self) -> str | None:
        """Why guiding is not possible now, or None."""
        safety = self.ctl.safety
        if safety.mode is not Mode.T1:
            return f"Lead-through only in T1 (mode {safety.mode.value})"
        why = safety.motion_refusal()
        if why is not None:
            return why
        if self.ctl.jogger.active or self.ctl.executor.active:
            return "Robot moving: stop jogging or the program before guiding"
        return None

    def _refuse(self, why: str) -> None:
        self.twist = np.zeros(6)
        self.anchor = None
        if self._refused != why:
            self.ctl.post("refused", why, "warning")
        self._refused = why

    def push(self, force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0)) -> bool:
        """Hold this wrench at the TCP (world axes) until `release()`. False if refused."""
        self.force = np.asarray(force, dtype=float).reshape(3).copy()
        self.torque = np.asarray(torque, dtype=float).reshape(3).copy()
        self._settled = False
        why = self.refusal()
        if why is not None:
            self._refuse(why)
            return False
        return True

    def release(self) -> None:
        """Let go: the wrench is zero, the arm coasts out through the damping and stays."""
        self.force = np.zeros(3)
        self.torque = np.zeros(3)

    def apply_wrench(self, force, torque=(0.0, 0.0, 0.0), duration: float | None = None) -> bool:
        """Push with `force` (N) and `torque` (N m) for `duration` s, stepping the controller,
        then let go; with duration None the wrench is held (call `step` and `release`)."""
        ok = self.push(force, torque)
        if duration is not None:
            self.step(duration)
            self.release()
        return ok

    @property
    def at_rest(self) -> bool:
        return not np.any(np.abs(self.twist) > REST_TWIST)

    @property
    def moving(self) -> bool:
        """Still gliding (the controller's stops wait for this to end)."""
        return not self.at_rest

    def brake(self, category: int, factor: float = 1.0) -> None:
        """A stop brakes the guided arm: the wrench is gone and the twist ramps down (STOP 1 or
        2, on the direction it moves in) while the stop's trigger holds guiding refused; STOP 0
        stands at once."""
        self.release()
        if category == 0 or self.at_rest:
            self.twist = np.zeros(6)
            self._braking = None
            return
        linear, angular = BRAKING[int(category)]
        self._braking = (linear * factor, angular * factor)

    # -- the control cycle ---------------------------------------------------------------------

    def step(self, dt: float = CYCLE) -> int:
        """Run the control cycles `dt` holds (the controller's clock and `cycled` advance)."""
        n = round(dt / self.ctl.dt)
        for _ in range(max(n, 0)):
            self.cycle()
        return n

    def cycle(self) -> StepResult:
        """One controller cycle with this guide attached; what the guiding did in it."""
        self.ctl.attach_guide(self)
        self.last = StepResult(False)
        self.ctl.step(self.ctl.dt)
        return self.last

    def control_cycle(self) -> None:
        """Called by the controller once per cycle: admittance, Jacobian, limits, guard, commit."""
        if self._braking is not None:
            self._brake_cycle()
            return
        pushing = bool(np.any(self.force) or np.any(self.torque))
        if not pushing and self.at_rest and (self.anchor is None or self._settled):
            self.last = StepResult(False)  # nothing to do: spare the cycle the kinematics
            return
        why = self.refusal()
        if why is not None:
            if pushing or not self.at_rest:
                self._refuse(why)
            self.twist = np.zeros(6)
            self.anchor = None
            self.last = StepResult(False)
        else:
            self._refused = None
            self.last = self._move()

    def _brake_cycle(self) -> None:
        """One cycle of a stop: the twist's speed and turn rate each come down by their
        deceleration, and the arm moves on as it glides (limits, speed cap and guard still apply)."""
        admittance.decelerate(self.twist, *self._braking, self.ctl.dt)
        if self.at_rest:
            self.twist = np.zeros(6)
            self._braking = None
            self.anchor = None
            self.last = StepResult(False)
            return
        self.last = self._move()

    def _tcp(self, q) -> np.ndarray:
        ctl = self.ctl
        return ctl.base_matrix @ ctl.robot.fk_matrix(q) @ ctl.cell.tool(ctl.tool).tcp.matrix

    def _move(self) -> StepResult:
        ctl = self.ctl
        dt = ctl.dt
        q = ctl.q.copy()
        tcp = self._tcp(q)
        if self._last != (ctl.tool, ctl.base) or self._last_q is None or not np.array_equal(self._last_q, q):
            self.anchor = None  # moved by something else (jogging, a program) or another tool
        if self.anchor is None:
            self.anchor = tcp.copy()
            ctl.ensure_world()
            self._checks.looked = None
        proj = self.projection()
        offset = admittance.offset(tcp, self.anchor)
        wrench = proj @ np.concatenate([self.force, self.torque])
        pull = (admittance.spring(self.stiffness, self.frame_rotation(), offset) if self.mode == "floating"
                else np.zeros(6))
        self.twist = admittance.velocity(self.twist, wrench, pull, proj, self.mass, self.damping, dt)
        command = self.twist + admittance.hold(proj, offset)
        self._last_q, self._last = q, (ctl.tool, ctl.base)
        if not np.any(command):
            self._settled = not np.any(wrench)
            return StepResult(False)
        taken = guided_step.joint_step(ctl.robot, ctl.base_matrix, q, tcp, command, dt, ctl.guard.options.joint_margin,
                                       ctl.monitored_points, ctl.safety.speed_limit)
        if taken.saturation < 1.0:
            self.twist = self.twist * taken.saturation  # the virtual velocity saturates at the cap
        q_next, scale = taken.q_next, taken.scale
        verdict = self._checks.verdict(ctl.guard, q, q_next)
        if verdict is None and taken.blocking is not None:
            i, upper = taken.blocking
            verdict = ctl.guard.limit_verdict(i, upper=upper)
            moved = self._commit(q_next) if np.any(taken.step) else False
            self._stop(verdict)
            return StepResult(moved, verdict, scale)
        if verdict is not None:
            self._stop(verdict)
            return StepResult(False, verdict, 0.0)
        moved = self._commit(q_next)
        if moved:
            self.stopped_by = None
        return StepResult(moved, None, scale)

    def _commit(self, q_next) -> bool:
        moved = self.ctl.command_joints(q_next)
        self._last_q = self.ctl.q.copy()
        self._last = (self.ctl.tool, self.ctl.base)
        if not moved and not np.array_equal(q_next, self.ctl.q):  # speed monitoring objected
            self.twist = np.zeros(6)
        return moved

    def _stop(self, verdict) -> None:
        """Stop on the spot (the admittance has no stored energy to bleed off)."""
        self.twist = np.zeros(6)
        if self.stopped_by is None or self.stopped_by.text != verdict.text:
            self.ctl.post(verdict.code, verdict.text, "warning")
        self.stopped_by = verdict
