"""`VirtualController`: the robot controller a pendant talks to, headless, one control cycle at a time.

    ctl = VirtualController(cell, program)         # or document=Document(...) (olp.session: undo)
    ctl.set_enabling("middle")
    ctl.jog_press(0, +1); ctl.step(); ...; ctl.jog_release()
    ctl.record("PTP")                              # P1 at the robot's pose, after the pointer
    ctl.set_pointer(0); ctl.start(); ctl.run_until_idle()

`step(dt)` runs as many 12 ms cycles as `dt` holds; observers subscribe to `changed` (the set of
topics that changed, once per call) or to `cycled` (clock, joints after every cycle), and a
further motion source (hand-guiding, `olp.controller.leadthrough`) plugs in with
`attach_guide(guide)` (`olp.controller.cycle`). Nothing here knows about Qt.

Stops follow the stop categories (`olp.controller.stops`, the KR C4's table by default): the
enabling switch pressed through, the E-stop and drives-off brake on the path as hard as the axes
allow (STOP 1) and switch the drives off when the robot stands; the STOP key, a released start
key and a released enabling switch ramp down on the path (STOP 2; the released switch then
leaves the drives off); T1 speed monitoring stops at once (STOP 0). `last_stop` tells what
the last stop of a moving robot took (distance, axis travel, time).

This class is a facade over its parts, each a small class owning its state: `safety`
(`olp.controller.state`), `stops` and `monitor` (the stops and speed monitoring,
`olp.controller.stopping`), `jogging` (`olp.controller.jogging`, its engine `jogger`), `run`
(execution, `olp.controller.running`, its engine `executor`), `teaching`
(`olp.controller.teach`), `position` (readout, `olp.controller.readout`), `cycle` (the clock and
the cycles, `olp.controller.cycle`) and `mechanisms` (the external axes,
`olp.controller.mechanisms`). The parts share the robot's joints `q` and external axis values
`ext` (SI) through the facade. What it runs is a workspace (`olp.controller.workspace`): an
olp.session Document, or a plain program of its own.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from olp.cell.model import FLANGE
from olp.controller import conventions
from olp.controller.conventions import Readout
from olp.controller.cycle import TOPICS, ControlCycle
from olp.controller.executor import Executor
from olp.controller.guard import GuardOptions, MotionGuard
from olp.controller.jog import Jogger
from olp.controller.jog_values import CYCLE, JogSpeeds
from olp.controller.jogging import Jogging
from olp.controller.mechanisms import Mechanisms
from olp.controller.messages import MessageList
from olp.controller.readout import Position
from olp.controller.running import ProgramRun
from olp.controller.state import SafetyState
from olp.controller.stepping import ExecutedPath
from olp.controller.stopping import SpeedMonitor, Stops
from olp.controller.teach import Teaching
from olp.controller.workspace import workspace_of
from olp.program.program import Program

__all__ = ["TOPICS", "ControllerSettings", "Readout", "VirtualController"]


@dataclass(frozen=True)
class ControllerSettings:
    dt: float = CYCLE
    collisions: bool = True  # check collisions while jogging (builds a PyBullet world)
    guard: GuardOptions = field(default_factory=GuardOptions)
    jog: JogSpeeds = field(default_factory=JogSpeeds)
    jog_modes: tuple | None = None  # modes that allow jogging; None: the vendor's rule
    # trigger code -> stop category (0, 1, 2) over olp.controller.stops.DEFAULT_REACTIONS
    stop_reactions: Mapping[str, int] | None = None
    # STOP 1 brakes with the axes' acceleration and jerk limits times this (KUKA calls its STOP 1
    # ramp "steeper" than the normal one; the robot data's limits are estimates, so 1 by default)
    brake_factor: float = 1.0


def _command(method, part: str, announce: bool = True):
    """A public command: `method` of the part; with `announce`, `changed` is emitted once when
    it is done."""
    if not announce:
        @functools.wraps(method)
        def query(self, *args, **kwargs):
            return method(getattr(self, part), *args, **kwargs)

        return query

    @functools.wraps(method)
    def command(self, *args, **kwargs):
        try:
            return method(getattr(self, part), *args, **kwargs)
        finally:
            self.cycle.flush()

    return command


def _read(part: str, name: str, doc: str = ""):
    """A read-only attribute of a part."""
    return property(lambda self: getattr(getattr(self, part), name), doc=doc)


class VirtualController:
    def __init__(self, cell=None, program: Program | None = None, robot_id: str | None = None, *,
                 document=None, joints=None, ext=None, settings: ControllerSettings | None = None):
        document = workspace_of(cell, program, robot_id, document)
        self.document = document  # the workspace: cell, program, where teaching goes
        self.settings = settings or ControllerSettings()
        self.dt = self.settings.dt
        self.robot = document.robot
        self.placement = document.placement
        self.cycle = ControlCycle(self)
        self.messages = MessageList(lambda: self.touch("messages", "state"), conventions.alarm_style(self.vendor))
        self.stops = Stops(self, self.settings.stop_reactions)
        jog_modes = self.settings.jog_modes or conventions.jog_modes(self.vendor)
        self.safety = SafetyState(self.messages, self.stops.on_trigger, lambda: self.touch("state"),
                                  jog_modes=jog_modes, mode_name=lambda mode: conventions.mode_name(self.vendor, mode))
        self.safety.clock = lambda: self.cycle.clock
        self.guard = MotionGuard(self.robot, None, self.settings.guard)
        self.jogger = Jogger(self.robot, self.guard, self.dt, self.settings.jog)
        self.path = ExecutedPath(document, home=self.robot.home)  # what runs: a structured program unrolled
        self.executor = Executor(self._context, self.dt, lambda: self.path.origins, lambda: self.ext)
        self.q = np.array(self.robot.home if joints is None else joints, dtype=float)
        if self.q.shape != (self.robot.dof,):
            raise ValueError(f"joints need {self.robot.dof} values, got {self.q.shape}")
        self.q_before = self.q  # the joints one cycle ago: the speed at a stop trigger
        self.mechanisms = Mechanisms(self.cell, self.placement)  # external axes E1..En, () without any
        self.tree, self.external_axes = self.mechanisms.tree, self.mechanisms.axes
        self.ext = self.mechanisms.start(ext)  # their values, SI
        if self.external_axes:
            self.jogger.external = self.mechanisms.jog_axes(self.guard.assess_external,
                                                            self.settings.guard.joint_margin)
        tools = [t.name for t in self.cell.tools]
        self.jogging = Jogging(self, next((m.tool for _, m in self.program.moves()), tools[0] if tools else FLANGE))
        self.monitor = SpeedMonitor(self)
        self.run = ProgramRun(self)
        self.teaching = Teaching(self)
        self.position = Position(self)
        document.changed.connect(self._on_document_changed)

    # -- what it runs ---------------------------------------------------------------------------

    @property
    def cell(self):
        return self.document.cell

    @property
    def program(self) -> Program:
        return self.document.program

    @property
    def vendor(self) -> str:
        return self.robot.controller.vendor

    @property
    def executed(self) -> Program:
        """The flat program the executor runs: the program, or a structured one's executed path
        in the chosen input scenario (`path`, `olp.controller.stepping`); the pointer indexes it."""
        return self.path.program

    def _context(self):
        return self.robot, self.executed, self.cell, self.placement, self.document.version

    def _on_document_changed(self, change) -> None:
        self.run.program_changed(change)
        self.jogging.program_changed()
        self.touch("program", "pointer")

    # -- the control cycle, events, further motion sources (lead-through) -----------------------

    changed = _read("cycle", "changed", "frozenset of the topics changed (cycle.TOPICS), once per command or step.")
    cycled = _read("cycle", "cycled", "(clock s, joints) after every control cycle: sampling, recording.")
    clock = _read("cycle", "clock", "The controller clock (s).")
    step = _command(ControlCycle.step, "cycle", announce=False)
    moving = _read("cycle", "moving")
    touch = _command(ControlCycle.touch, "cycle", announce=False)
    note = _command(ControlCycle.note, "cycle", announce=False)
    post = _command(ControlCycle.post, "cycle", announce=False)
    guide = _read("cycle", "guide", "The attached hand-guiding device, if any.")
    attach_guide = _command(ControlCycle.attach_guide, "cycle", announce=False)
    detach_guide = _command(ControlCycle.detach_guide, "cycle", announce=False)
    command_joints = _command(SpeedMonitor.commit, "monitor", announce=False)

    def monitored_points(self, q) -> np.ndarray:
        """World positions (m) of the points T1 speed monitoring watches (TCP first, flange)."""
        return self.monitor.points.points(np.asarray(q, dtype=float))

    # -- safety and stops -----------------------------------------------------------------------

    set_mode = _command(SafetyState.set_mode, "safety")
    set_enabling = _command(SafetyState.set_enabling, "safety")
    press_estop = _command(SafetyState.press_estop, "safety")
    release_estop = _command(SafetyState.release_estop, "safety")
    switch_drives_on = _command(SafetyState.switch_drives_on, "safety")
    switch_drives_off = _command(SafetyState.switch_drives_off, "safety")
    set_program_override = _command(SafetyState.set_program_override, "safety")
    set_jog_override = _command(SafetyState.set_jog_override, "safety")
    acknowledge = _command(MessageList.acknowledge, "messages")
    acknowledge_all = _command(MessageList.acknowledge_all, "messages")
    stop = _command(Stops.stop_key, "stops")
    last_stop = _read("stops", "last", "The last stop of a moving robot (a StopRecord), or None.")
    stopping = _read("stops", "category", "The category of the stop in progress (the robot still brakes), or None.")
    drives_on = _read("stops", "drives_on", Stops.drives_on.__doc__)

    # -- jogging ----------------------------------------------------------------------------------

    coordinate_systems = _command(Jogging.coordinate_systems, "jogging", announce=False)
    jog_labels = _command(Jogging.jog_labels, "jogging", announce=False)
    set_coordinates = _command(Jogging.set_coordinates, "jogging")
    set_increment = _command(Jogging.set_increment, "jogging")
    set_tool = _command(Jogging.set_tool, "jogging")
    set_base = _command(Jogging.set_base, "jogging")
    jog_press = _command(Jogging.press, "jogging")
    jog_release = _command(Jogging.release, "jogging")
    set_shift = _command(Jogging.set_shift, "jogging")
    set_jog_group = _command(Jogging.set_group, "jogging")
    jog_group = _read("jogging", "group", "What the jog keys move in axis mode: 'robot' or 'external' (E1..En).")
    jog_groups = _command(Jogging.groups, "jogging", announce=False)
    coord_key = _command(Jogging.coord_key, "jogging")
    override_key = _command(Jogging.override_key, "jogging")
    shift = _read("jogging", "shift", "The pendant's SHIFT key is held (FANUC jogs with SHIFT + a jog key).")
    override_label = _read("jogging", "override_label", Jogging.override_label.__doc__)
    ensure_world = _command(Jogging.ensure_world, "jogging", announce=False)
    _ensure_world = ensure_world  # the name bench/jog.py uses
    active_jog = _read("jogging", "active_jog", "(row, direction) of the jog key driving the robot now, or None.")
    tool = _read("jogging", "tool", "The active tool.")
    base = _read("jogging", "base", "The active base.")
    coordinates = _read("jogging", "coordinates", "The jog coordinate system.")
    increment = _read("jogging", "increment", "The jog increment, None: continuous.")
    _world = _read("jogging", "world", "The PyBullet world of the collision checks, once built.")

    # -- execution ----------------------------------------------------------------------------------

    pointer = _read("executor", "pointer", "The program pointer: the line of `executed` that runs next, or None.")
    set_run_mode = _command(ProgramRun.set_run_mode, "run")
    set_step_mode = _command(ProgramRun.set_step_mode, "run")
    set_scenario = _command(ProgramRun.set_scenario, "run")
    step_mode = _read("run", "step_mode", "What a single step runs: 'into', 'instruction', 'over' or 'out'.")
    set_pointer = _command(ProgramRun.set_pointer, "run")
    start = _command(ProgramRun.start, "run")
    release_start = _command(ProgramRun.release_start, "run")
    run_until_idle = _command(ProgramRun.run_until_idle, "run", announce=False)
    program_state = _read("run", "program_state", ProgramRun.program_state.__doc__)
    run_mode = _read("run", "run_mode", "'step' or 'go'.")
    start_held = _read("run", "start_held", "The start key is held (T1, T2) or was pressed (AUT).")

    def call_stack(self):
        """The routines active at the pointer, main first (`olp.controller.stepping.Frame`)."""
        return self.path.call_stack(self.pointer)

    def pointer_statement(self):
        """(routine, statement path) of the pointer in the program as written, or None."""
        return self.path.where(self.pointer)

    # -- teaching -----------------------------------------------------------------------------------

    record = _command(Teaching.record, "teaching")
    teach_aux_point = _command(Teaching.teach_aux_point, "teaching")
    touch_up = _command(Teaching.touch_up, "teaching")
    aux_q = _read("teaching", "aux_q", "The CIRC auxiliary point's joints, once taught.")

    # -- where the robot is, and where the external axes put the robot base and the frames ---------

    joints = _read("position", "joints")
    axes_deg = _read("position", "axes_deg")
    flange_world = _read("position", "flange_world")
    tcp_world = _read("position", "tcp_world")
    config = _read("position", "config")
    axis_ranges_deg = _command(Position.axis_ranges_deg, "position", announce=False)
    tcp_in = _command(Position.tcp_in, "position", announce=False)
    readout = _command(Position.readout, "position", announce=False)

    def mechanism_axes(self) -> dict:
        """{mechanism: joint values} of the robot's external axes now ({} without any)."""
        return self.mechanisms.axes_of(self.ext)

    @property
    def base_matrix(self) -> np.ndarray:
        """The robot base in world (on its track's carriage where the track is now)."""
        return self.mechanisms.robot_base(self.ext)

    def frame_pose(self, name: str):
        """Frame `name` in world, on a positioner or turntable where its axes are now."""
        return self.mechanisms.frame_pose(self.cell, name, self.ext)

    def close(self) -> None:
        """Let go of the document and the PyBullet world; the controller is unusable after it."""
        self.document.changed.disconnect(self._on_document_changed)
        self.cycle.guide = None
        self.jogger.close()
        self.executor.close()
        self.jogging.close()
