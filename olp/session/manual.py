"""Moving the robot in the main window without the pendant (issue 19): joint values set one by
one, the TCP dragged along or about an axis of the world, the robot's base or the tool, and
"move to target" (a PTP or LIN from where the robot stands to a program line's target, planned
by olp.motion for a preview). The pose it sets is the one Teach PTP/LIN and Touch up record.

    pose = ManualPose(doc)
    pose.set_joint(1, math.radians(-80))          # None, or why not ("Software limit switch A2 -")
    pose.jog([0.05, 0, 0, 0, 0, 0], frame="tool")  # 50 mm along tool X, solved on the same branch
    grip = pose.grab(ray_origin, ray_direction, towards_viewer, axis=2, frame="world")
    pose.drag(grip, ray_origin2, ray_direction2)   # the TCP follows the mouse along world Z
    preview = pose.move_to(line, kind="LIN")       # a Trajectory to show; then pose.finish(preview)

A robot with external axes (a track, a positioner) has their values here too (`ext`, SI): the
dock's E1.. sliders set them (`set_external`), the mechanism moves and, on a track, the robot
with it (the arm keeps its joints); the Cartesian moves and the TCP are taken from the base where
the track has it, and teaching records them on the point (`ext=`).

Every Cartesian step is solved by IK nearest the current joints and refused, with the
controller's words (olp.controller.guard), when it would leave the joint limits, go into a
singularity or change the configuration (S/T), or is out of reach; the pose stays where it was.
No Qt: the GUI turns pixels into rays and calls these.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.controller.drag import plane_point
from olp.controller.guard import MotionGuard
from olp.controller.jog_maps import CartesianMap
from olp.controller.jog_values import UNREACHABLE
from olp.events import Event
from olp.program.instructions import MOVES, Lin, Ptp, targets_of
from olp.session.external import mechanisms_of
from olp.session.scene import active_tool

FRAMES = ("world", "base", "tool")
STEP_M, STEP_RAD = 0.005, math.radians(1.0)  # a Cartesian move is solved in steps at most this long
JUMP = math.radians(10.0)  # rad: an axis turning further in one such step passes a singularity


@dataclass(frozen=True)
class JointSlider:
    """What a slider of one axis shows: name, unit ('deg' or 'mm'), limits and value in that unit."""

    axis: int
    name: str
    unit: str
    lower: float
    upper: float
    value: float


@dataclass
class Grip:
    """A drag in progress: the pose at the press, the axis (world unit vector) and how the mouse
    moves the TCP along it (translate) or about it (rotate)."""

    q0: np.ndarray
    tcp0: np.ndarray  # 4x4 world
    rotate: bool
    axis: np.ndarray | None  # world; None = free in the plane facing the camera
    frame: np.ndarray  # 3x3: the jog frame's axes in world
    normal: np.ndarray  # the plane the mouse is read on
    start: np.ndarray  # where the press ray met it (world)
    s: np.ndarray = None  # the offset reached so far (x y z m, rx ry rz rad in `frame`)


class ManualPose:
    """The robot's joints as the main window sets them. `active`: set by the user (dock, drag,
    move to target) rather than following the simulation; `changed` fires with q after each move,
    `refused` with the message when a move is not made."""

    def __init__(self, doc) -> None:
        self.doc = doc
        self.robot = doc.robot
        self.placement = doc.placement
        self.guard = MotionGuard(self.robot)
        self.q = start_pose(doc)
        self.mechanisms = mechanisms_of(doc)
        self.ext = self.mechanisms.home if self.mechanisms is not None else np.zeros(0)  # E1.. SI
        self.active = False
        # the tool a new point is taught with (olp.controller.teach.record's rule): the program's, else the cell's first
        self.tool: str | None = active_tool(doc.program, None) or (doc.cell.tools[0].name if doc.cell.tools else None)
        self.message = ""
        # who else moves this robot (the teach pendant): the dock, the drag handle and "Move to" are refused
        # while it holds it, and the pose follows it (`follow`); one pose shown, never two
        self.held_by: str | None = None
        self.changed = Event()  # q
        self.refused = Event()  # message

    # -- what the dock shows ----------------------------------------------------------------------

    def sliders(self) -> list[JointSlider]:
        """One per axis, in the controller's terms: degrees, or mm for a linear axis."""
        names = self.robot.axis_names or self.robot.joint_names
        out = []
        for i, joint in enumerate(self.robot.chain.joints):
            prismatic = joint.type == "prismatic"
            scale = 1000.0 if prismatic else 180.0 / math.pi
            out.append(JointSlider(i, names[i], "mm" if prismatic else "deg", float(self.robot.lower[i] * scale),
                                   float(self.robot.upper[i] * scale), float(self.q[i]) * scale))
        return out

    def external_sliders(self) -> list[JointSlider]:
        """One per external axis E1.. (the additional axes, in ABB's words), in mm or degrees;
        `axis` counts on after the arm's (dof + k)."""
        if self.mechanisms is None:
            return []
        return [JointSlider(self.robot.dof + k, a.name, a.unit, a.to_display(a.lower), a.to_display(a.upper),
                            a.to_display(float(self.ext[k]))) for k, a in enumerate(self.mechanisms.axes)]

    def axes(self):
        """Where the mechanisms stand (olp.session.external.AxesPose); None without mechanisms."""
        return None if self.mechanisms is None else self.mechanisms.at(self.ext)

    def base_matrix(self) -> np.ndarray:
        """The robot's base in world now (on a track: where its carriage is)."""
        axes = self.axes()
        return self.placement.base.matrix if axes is None else axes.robot_base

    def scale(self, axis: int) -> float:
        """Display units per SI unit of an axis (1000 mm per m, or deg per rad); axes from dof on
        are the external ones."""
        if axis >= self.robot.dof:
            return 1000.0 if self.mechanisms.axes[axis - self.robot.dof].prismatic else 180.0 / math.pi
        return 1000.0 if self.robot.chain.joints[axis].type == "prismatic" else 180.0 / math.pi

    def set_axis(self, axis: int, value: float) -> str | None:
        """Arm axis `axis`, or external axis E(axis - dof + 1), to `value` (rad or m)."""
        if axis >= self.robot.dof:
            return self.set_external(axis - self.robot.dof, value)
        return self.set_joint(axis, value)

    @property
    def configuration(self) -> str:
        """The configuration of the pose in the controller's words and the branch: 'S 2 T 10 ·
        front/up/noflip' on a KUKA, 'cf [0,-1,0,0] · ...' on an ABB, the branch alone elsewhere."""
        branch = self.robot.branch(self.q)
        words = f"{branch.shoulder}/{branch.elbow}/{branch.wrist}"
        vendor = self.robot.controller.vendor.lower()
        if vendor not in ("kuka", "abb") or self.robot.dof < 6:
            return words
        flags = self.robot.config_flags(self.q)
        code = f"S {flags.kuka.s} T {flags.kuka.t}" if vendor == "kuka" else f"cf {flags.abb}"
        return f"{code} · {words}"

    def tool_matrix(self) -> np.ndarray:
        cell = self.doc.cell
        return cell.tool(self.tool).tcp.matrix if self.tool and cell.has_tool(self.tool) else np.eye(4)

    def tcp_world(self, q=None) -> np.ndarray:
        q = self.q if q is None else q
        return self.base_matrix() @ self.robot.fk_matrix(q) @ self.tool_matrix()

    def frame_rotation(self, frame: str) -> np.ndarray:
        """The axes (3x3, columns in world) of the jog frame: world, the robot's base, the tool."""
        if frame == "world":
            return np.eye(3)
        if frame == "base":
            return self.base_matrix()[:3, :3].copy()
        if frame == "tool":
            return self.tcp_world()[:3, :3].copy()
        raise ValueError(f"unknown frame {frame!r}: use one of {', '.join(FRAMES)}")

    # -- moving -----------------------------------------------------------------------------------

    def follow(self, q, tool: str | None = None, ext=None) -> None:
        """The simulation shows q (and external axes `ext`): the pose follows it (not a user's
        move; `active` goes off)."""
        self.q = np.array(q, dtype=float)
        if tool is not None:
            self.tool = tool
        if ext is not None and self.mechanisms is not None and len(ext) == len(self.ext):
            self.ext = np.array(ext, dtype=float)
        self.active = False

    def set_q(self, q) -> str | None:
        """Stand at joints q (within the limits); None, or why not."""
        q = np.asarray(q, dtype=float)
        if len(q) != self.robot.dof:
            raise ValueError(f"{len(q)} joint values for a robot with {self.robot.dof} axes")
        for i in range(self.robot.dof):
            if not self.robot.lower[i] - 1e-9 <= q[i] <= self.robot.upper[i] + 1e-9:
                return self._refuse(self.guard.limit_verdict(i, upper=q[i] > self.robot.upper[i]).text)
        return self._accept(q)

    def set_joint(self, axis: int, value: float) -> str | None:
        """Axis `axis` to `value` (rad, or m for a linear axis), the others where they are."""
        q = self.q.copy()
        q[axis] = value
        return self.set_q(q)

    def set_external(self, k: int, value: float) -> str | None:
        """External axis E(k+1) to `value` (m or rad), within its limits; None, or why not."""
        if self.mechanisms is None or not 0 <= k < len(self.ext):
            raise ValueError(f"the robot has {len(self.ext)} external axes, not E{k + 1}")
        axis = self.mechanisms.axes[k]
        if not axis.lower - 1e-9 <= value <= axis.upper + 1e-9:
            return self._refuse(f"Software limit switch {axis.name} {'+' if value > axis.upper else '-'}")
        ext = self.ext.copy()
        ext[k] = value
        return self._accept(self.q, ext)

    def _accept(self, q, ext=None) -> str | None:
        if self.held_by is not None:
            return self._refuse(f"{self.held_by} has the robot: jog it there, or close the pendant to move it here")
        if ext is not None:
            self.ext = np.array(ext, dtype=float)
        self.q = np.array(q, dtype=float)
        self.active = True
        self.message = ""
        self.changed.emit(self.q)
        return None

    def _refuse(self, text: str) -> str:
        self.message = text
        self.refused.emit(text)
        return text

    def solve(self, s, frame: str, q0=None) -> tuple[np.ndarray | None, str | None]:
        """The joints that put the TCP at `s` (x y z m, rx ry rz rad in `frame`'s axes, from the
        pose of q0, default the current one), reached in small steps on q0's branch; (None, why)
        where the way there leaves the limits, meets a singularity or is out of reach."""
        q0 = self.q if q0 is None else np.asarray(q0, dtype=float)
        rotation = self.frame_rotation(frame) if frame != "tool" else self.tcp_world(q0)[:3, :3]
        mapping = CartesianMap(self.robot, self.base_matrix(), self.tool_matrix(), q0, rotation)
        q, _s, why = self._walk(mapping, np.zeros(6), np.asarray(s, dtype=float), q0)
        return (None, why) if why else (q, None)

    def _walk(self, mapping: CartesianMap, s_from, s_to, q_from) -> tuple[np.ndarray, np.ndarray, str | None]:
        """From s_from (at joints q_from) towards s_to in steps of at most STEP_M / STEP_RAD, each
        solved nearest the one before: (joints, s) of the last allowed step and why it stopped there."""
        delta = s_to - s_from
        n = max(1, math.ceil(max(np.linalg.norm(delta[:3]) / STEP_M, np.linalg.norm(delta[3:]) / STEP_RAD)))
        q, s, branch = np.asarray(q_from, dtype=float), s_from, self.robot.branch(q_from)
        before = self.guard.assess(q, singular=True)
        for k in range(1, n + 1):
            s_k = s_from + delta * (k / n)
            q_k = mapping.joints(s_k, near=q)
            if q_k is None:
                return q, s, UNREACHABLE.text
            if np.max(np.abs(q_k - q)) > JUMP:  # an axis turns over: the wrist or shoulder singularity
                return q, s, self.guard.singularity_text(q_k)
            if self.robot.closed_form and self.robot.branch(q_k) != branch:
                return q, s, "Configuration change (S/T): the pose is on another branch; move the axes there"
            after = self.guard.assess(q_k, singular=True)
            verdict = self.guard.verdict(before, after)
            if verdict is not None:
                return q, s, verdict.text
            q, s, before = q_k, s_k, after
        return q, s, None

    def jog(self, s, frame: str = "world") -> str | None:
        """Move the TCP by `s` (x y z m, rx ry rz rad about the frame's axes at the TCP); refused
        as a whole (the robot stays) if the way there is not allowed."""
        q, why = self.solve(s, frame)
        return self._refuse(why) if q is None else self._accept(q)

    # -- the drag handle ---------------------------------------------------------------------------

    def grab(self, origin, direction, towards_viewer, *, axis: int | None = None, rotate: bool = False,
             frame: str = "world") -> Grip | None:
        """Take the TCP with the mouse ray of a press: along (or, `rotate`, about) axis 0/1/2 of
        `frame`, or freely in the plane facing the camera (axis None, translation only)."""
        rotation = self.frame_rotation(frame)
        tcp = self.tcp_world()
        direction = _unit(direction)
        world_axis = None if axis is None else rotation[:, axis].copy()
        if rotate:
            if world_axis is None:
                raise ValueError("a rotation needs an axis")
            normal = world_axis
            if abs(float(normal @ direction)) < 0.2:  # the ring seen edge-on: read the camera plane
                normal = _unit(towards_viewer)
        else:
            normal = _unit(towards_viewer)
            if world_axis is not None:  # the plane through the axis that faces the camera most
                side = np.cross(world_axis, normal)
                if np.linalg.norm(side) > 1e-6:
                    normal = _unit(np.cross(side, world_axis))
        start = plane_point(origin, direction, tcp[:3, 3], normal)
        if start is None:
            return None
        return Grip(self.q.copy(), tcp, rotate, world_axis, rotation, normal, start, np.zeros(6))

    def drag(self, grip: Grip, origin, direction) -> str | None:
        """The mouse moved: the TCP follows to where the ray now points (from the pose at the press)."""
        hit = plane_point(origin, _unit(direction), grip.tcp0[:3, 3], grip.normal)
        if hit is None:
            return None
        s = np.zeros(6)
        if grip.rotate:
            centre = grip.tcp0[:3, 3]
            a, b = grip.start - centre, hit - centre
            a, b = a - (a @ grip.axis) * grip.axis, b - (b @ grip.axis) * grip.axis
            if np.linalg.norm(a) < 1e-6 or np.linalg.norm(b) < 1e-6:
                return None
            angle = math.atan2(float(np.cross(a, b) @ grip.axis), float(a @ b))
            s[3:] = grip.frame.T @ (grip.axis * angle)
        else:
            move = hit - grip.start
            if grip.axis is not None:
                move = (move @ grip.axis) * grip.axis
            s[:3] = grip.frame.T @ move
        mapping = CartesianMap(self.robot, self.base_matrix(), self.tool_matrix(), grip.q0, grip.frame)
        q, grip.s, why = self._walk(mapping, grip.s, s, self.q)
        if not np.array_equal(q, self.q):
            self._accept(q)  # as far as it may go, then the reason it stops
        return self._refuse(why) if why else None

    # -- move to target ------------------------------------------------------------------------------

    def move_to(self, line: int, slot: int = -1, kind: str | None = None, speed: float | None = None):
        """A planned PTP (or LIN) from the current joints to a target of program line `line`
        (olp.motion's Trajectory), for a preview; ValueError with the planner's reason if it
        cannot be planned. `kind` defaults to the line's own motion type (PTP for a CIRC)."""
        from olp.errors import OlpError
        from olp.motion import MotionError, plan
        from olp.program.program import Program

        if self.held_by is not None:
            raise ValueError(f"{self.held_by} has the robot: move it there with the pendant, or close the pendant")
        program = self.doc.program
        ins = program.instructions[line]
        if not isinstance(ins, MOVES):
            raise ValueError(f"line {line + 1} is not a motion: it has no target to move to")
        target = self._with_axes(line, targets_of(ins)[slot])
        kind = (kind or ("LIN" if isinstance(ins, Lin) else "PTP")).upper()
        if kind == "LIN":
            move = Lin(target, speed=speed or 0.25, tool=ins.tool)
        elif kind == "PTP":
            move = Ptp(target, speed=speed or 0.5, tool=ins.tool)
        else:
            raise ValueError(f"move to a target by PTP or LIN, not {kind}")
        preview = Program("move_to", [move], dict(program.points), robot=program.robot,
                          external_rules=list(program.external_rules))  # the rules hold in the preview too
        try:
            if self.mechanisms is not None and self.placement.external_mechanisms:  # from where the axes stand
                from olp.motion.external import plan_external

                return plan_external(preview, self.doc.cell, self.robot, self.placement, start=self.q,
                                     ext_start=self.ext)
            return plan(preview, self.doc.cell, self.robot, start=self.q)
        except (MotionError, OlpError, KeyError) as err:
            raise ValueError(f"Move to line {line + 1} ({kind}): {err}") from None

    def _with_axes(self, line: int, ref):
        """A target to move to with its external axes where the program has them at line `line`
        (its own, the program's rule, or the moves before): the preview runs alone."""
        if self.mechanisms is None or not self.mechanisms.axes:
            return ref
        from dataclasses import replace

        from olp.motion.external import move_external_values
        from olp.program.targets import ExternalValues

        try:
            target = self.doc.program.resolve(ref)
        except (KeyError, TypeError, AttributeError):
            return ref
        if getattr(target, "ext", 1) is not None:
            return ref
        values = move_external_values(self.doc.program, self.doc.cell, self.placement).get(line)
        if values is None:
            return ref
        units = tuple(a.unit for a in self.mechanisms.axes)
        return replace(target, ext=ExternalValues(tuple(float(v) for v in self.mechanisms.clamp(values)), units))

    def finish(self, trajectory, tool: str | None = None) -> None:
        """The preview has run: the robot stands at its end."""
        if tool is not None:
            self.tool = tool
        ext = getattr(trajectory, "ext", None)
        self._accept(trajectory.q[-1], None if ext is None or self.mechanisms is None else ext[-1])


def start_pose(doc) -> np.ndarray:
    """Where the robot stands before anything moved it: where the program's cycle starts (normally
    the cell's home), the robot library's home only when the program has no start."""
    from olp.errors import OlpError
    from olp.motion.cycle import start_joints

    try:
        q = start_joints(doc.program, doc.cell, doc.robot)
    except (OlpError, ValueError, KeyError, LookupError):
        q = None
    return np.array(doc.robot.home if q is None else q, dtype=float)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)
