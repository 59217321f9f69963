"""`VirtualController`: the robot controller a pendant talks to, headless, one control cycle at a time.

    ctl = VirtualController(cell, program)         # or document=Document(...) (olp.session: undo)
    ctl.set_enabling("middle")
    ctl.jog_press(0, +1); ctl.step(); ...; ctl.jog_release()
    ctl.record("PTP")                              # P1 at the robot's pose, after the pointer
    ctl.set_pointer(0); ctl.start(); ctl.run_until_idle()

`step(dt)` runs as many 12 ms cycles as `dt` holds; observers subscribe to `changed`, which is
emitted once per call with the set of topics that changed ("pose", "state", "messages",
"program", "pointer", "jog"), or to `cycled` (clock, joints) after every cycle, for sampling
(e.g. recording a guided path). Nothing here knows about Qt.

A further motion source (hand-guiding, `olp.controller.leadthrough`) plugs in with
`attach_guide(guide)`: the controller calls `guide.control_cycle()` in every cycle in which
neither jogging nor a program moves the robot, and the guide moves the robot through the public
`command_joints(q)` (speed monitoring applies), `post`, `ensure_world` and `monitored_points`.

Stops follow the stop categories (`olp.controller.stops`, the KR C4's table by default): the
enabling switch pressed through, the E-stop and drives-off brake on the path as hard as the axes
allow (STOP 1) and switch the drives off when the robot stands; the STOP key, a released start
key and a released enabling switch ramp down on the path (STOP 2; the released switch then
leaves the drives off); T1 speed monitoring stops at once (STOP 0). `last_stop` tells what
the last stop of a moving robot took (distance, axis travel, time).

This class is a facade over its parts, each a small class owning its state: `stops` and
`monitor` (safety and stops, `olp.controller.stopping`), `jogging` (`olp.controller.jogging`),
`run` (execution, `olp.controller.running`), `teaching` (`olp.controller.teach`) and
`position` (readout, `olp.controller.readout`). What it runs is a workspace
(`olp.controller.workspace`): an olp.session Document, or a plain program of its own.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from olp.cell.model import FLANGE
from olp.controller import conventions
from olp.controller.conventions import Readout
from olp.controller.executor import Executor
from olp.controller.guard import GuardOptions, MotionGuard
from olp.controller.jog import Jogger
from olp.controller.jog_values import CYCLE, ExternalAxes, JogSpeeds
from olp.controller.jogging import Jogging
from olp.controller.messages import MessageList
from olp.controller.readout import Position
from olp.controller.running import ProgramRun
from olp.controller.state import MANUAL_MODES, SafetyState
from olp.controller.stepping import ExecutedPath
from olp.controller.stopping import SpeedMonitor, Stops
from olp.controller.teach import Teaching
from olp.controller.workspace import LocalProgram
from olp.events import Event
from olp.program.program import Program

TOPICS = ("pose", "state", "messages", "program", "pointer", "jog")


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

    @functools.wraps(method)
    def command(self, *args, **kwargs):
        try:
            return method(getattr(self, part), *args, **kwargs)
        finally:
            if announce:
                self._flush()

    return command


def _read(part: str, name: str, doc: str = ""):
    """A read-only attribute of a part."""
    return property(lambda self: getattr(getattr(self, part), name), doc=doc)


class VirtualController:
    def __init__(self, cell=None, program: Program | None = None, robot_id: str | None = None, *,
                 document=None, joints=None, ext=None, settings: ControllerSettings | None = None):
        if document is None:
            if cell is None:
                raise ValueError("VirtualController needs a cell or a document")
            if program is None:
                program = Program("new_program", robot=robot_id)
            elif robot_id is not None and program.robot not in (None, robot_id):
                raise ValueError(f"program {program.name!r} runs on {program.robot!r}, not {robot_id!r}")
            if program.robot is None and robot_id is not None:
                program.robot = robot_id
            document = LocalProgram(cell, program)
        self.document = document  # the workspace: cell, program, where teaching goes
        self.settings = settings or ControllerSettings()
        self.dt = self.settings.dt
        self.robot = document.robot
        self.placement = document.placement
        self.changed = Event()  # frozenset of TOPICS, once per call
        self.cycled = Event()  # (clock s, joints) after every control cycle: sampling, recording
        self._pending: set[str] = set()
        self._in_cycle = False
        self.clock = 0.0
        self._accumulated = 0.0
        self.messages = MessageList(lambda: self.touch("messages", "state"), conventions.alarm_style(self.vendor))
        self.stops = Stops(self, self.settings.stop_reactions)
        jog_modes = self.settings.jog_modes or conventions.jog_modes(self.vendor)
        self.safety = SafetyState(self.messages, self.stops.on_trigger, lambda: self.touch("state"),
                                  jog_modes=jog_modes, mode_name=lambda mode: conventions.mode_name(self.vendor, mode))
        self.safety.clock = lambda: self.clock
        self.guard = MotionGuard(self.robot, None, self.settings.guard)
        self.jogger = Jogger(self.robot, self.guard, self.dt, self.settings.jog)
        self.path = ExecutedPath(document, home=self.robot.home)  # what runs: a structured program unrolled
        self.executor = Executor(self._context, self.dt, lambda: self.path.origins, lambda: self.ext)
        self.q = np.array(self.robot.home if joints is None else joints, dtype=float)
        if self.q.shape != (self.robot.dof,):
            raise ValueError(f"joints need {self.robot.dof} values, got {self.q.shape}")
        self.q_before = self.q  # the joints one cycle ago: the speed at a stop trigger
        # external axes E1..En (a track, a positioner: olp.cell.kinematics), SI; () without any
        self.tree = self.cell.kinematics() if self.placement.external_mechanisms else None
        self.external_axes = self.tree.external_axes(self.placement.name) if self.tree is not None else ()
        self.ext = np.array([a.home for a in self.external_axes] if ext is None else ext, dtype=float).reshape(-1)
        if len(self.ext) != len(self.external_axes):
            raise ValueError(f"external axis values need {len(self.external_axes)} values, got {len(self.ext)}")
        if self.external_axes:
            carries = [a.mechanism == self.placement.on for a in self.external_axes]
            jerk = [self.tree.mechanisms[a.mechanism].robot.jerk_limits[a.index] for a in self.external_axes]
            self.jogger.external = ExternalAxes(self.external_axes, jerk, carries, self.guard.assess_external,
                                                self.settings.guard.joint_margin)
        tools = [t.name for t in self.cell.tools]
        self.jogging = Jogging(self, next((m.tool for _, m in self.program.moves()), tools[0] if tools else FLANGE))
        self.monitor = SpeedMonitor(self)
        self.run = ProgramRun(self)
        self.teaching = Teaching(self)
        self.position = Position(self)
        self.guide = None  # the attached hand-guiding device, if any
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

    # -- where the external axes put the robot base and the frames -----------------------------

    def mechanism_axes(self) -> dict:
        """{mechanism: joint values} of the robot's external axes now ({} without any)."""
        return self.tree.axes_of(self.placement.name, self.ext) if self.tree is not None else {}

    @property
    def base_matrix(self) -> np.ndarray:
        """The robot base in world (on its track's carriage where the track is now)."""
        if self.tree is None or self.placement.on is None:
            return self.placement.base.matrix
        return self.tree.robot_base(self.placement.name, self.mechanism_axes())

    def frame_pose(self, name: str):
        """Frame `name` in world, on a positioner or turntable where its axes are now."""
        return self.cell.frame_pose(name, self.mechanism_axes() or None)

    def _commit_ext(self, ext) -> bool:
        """Take the external axes' new values (speed monitoring applies: a track moves the TCP)."""
        return self.monitor.commit_external(ext)

    def _context(self):
        return self.robot, self.executed, self.cell, self.placement, self.document.version

    def _on_document_changed(self, change) -> None:
        self.run.program_changed(change)
        self.jogging.program_changed()
        self.touch("program", "pointer")

    # -- events ---------------------------------------------------------------------------------

    def touch(self, *topics: str) -> None:
        """Mark topics changed; announced on `changed` when the command or step is done."""
        self._pending.update(topics)

    def _flush(self) -> None:
        if self._pending:
            topics, self._pending = frozenset(self._pending), set()
            self.changed.emit(topics)

    def note(self, code: str, text: str, severity: str = "info") -> None:
        """A message, announced with the command or cycle it belongs to."""
        self.messages.post(code, text, severity, time=self.clock)

    def post(self, code: str, text: str, severity: str = "info") -> None:
        """Put a message into the message window (for motion sources such as lead-through); it
        is announced with the cycle it was posted in, or at once outside one."""
        self.note(code, text, severity)
        if not self._in_cycle:
            self._flush()

    # -- the control cycle ------------------------------------------------------------------------

    def step(self, dt: float = CYCLE) -> int:
        """Advance the controller clock by `dt` (s): runs the 12 ms cycles that fit, carrying the
        rest over. Returns the number of cycles run."""
        self._accumulated += dt
        cycles = int((self._accumulated + 1e-9) // self.dt)
        self._accumulated -= cycles * self.dt
        self._in_cycle = True
        try:
            for _ in range(cycles):
                self._cycle()
        finally:
            self._in_cycle = False
        self._flush()
        return cycles

    def _cycle(self) -> None:
        self.clock += self.dt
        self.q_before = self.q
        if self.jogger.active:
            result = self.jogger.step(self.q, self.ext)
            if result.verdict is not None:
                self.note(result.verdict.code, result.verdict.text, "warning")
            if not self.jogger.active:
                self.touch("jog")
            if result.ext is not None:
                if self._commit_ext(result.ext):
                    self.executor.robot_left_path()
            elif self.monitor.commit(result.q, result.flange):
                self.executor.robot_left_path()
        elif self.executor.active:
            self.run.cycle()
        elif self.guide is not None:
            self.guide.control_cycle()
        self.jogging.start_queued()
        self.stops.sample()
        self.cycled.emit(self.clock, self.q)

    @property
    def moving(self) -> bool:
        return self.jogger.moving or self.executor.active or bool(getattr(self.guide, "moving", False))

    # -- further motion sources (lead-through) --------------------------------------------------

    def attach_guide(self, guide) -> None:
        """Let `guide` (an object with `control_cycle()`) move the robot in the cycles jogging
        and programs leave free; one guide at a time, a new one replaces the old."""
        self.guide = guide

    def detach_guide(self, guide) -> None:
        if self.guide is guide:
            self.guide = None

    def command_joints(self, q) -> bool:
        """Take `q` as the robot's joints for this cycle unless speed monitoring objects (then
        the robot halts and the reason is posted); True if the robot moved. For a guide's
        `control_cycle()`."""
        return self.monitor.commit(q)

    def monitored_points(self, q) -> np.ndarray:
        """World positions (m) of the points T1 speed monitoring watches (TCP first, flange)."""
        return self.monitor.points.points(np.asarray(q, dtype=float))

    # -- safety and stops -----------------------------------------------------------------------

    set_mode = _command(SafetyState.set_mode, "safety")
    set_enabling = _command(SafetyState.set_enabling, "safety")
    press_estop = _command(SafetyState.press_estop, "safety")
    release_estop = _command(SafetyState.release_estop, "safety")
    switch_drives_off = _command(SafetyState.switch_drives_off, "safety")
    set_program_override = _command(SafetyState.set_program_override, "safety")
    set_jog_override = _command(SafetyState.set_jog_override, "safety")
    acknowledge = _command(MessageList.acknowledge, "messages")
    acknowledge_all = _command(MessageList.acknowledge_all, "messages")
    stop = _command(Stops.stop_key, "stops")
    last_stop = _read("stops", "last", "The last stop of a moving robot (a StopRecord), or None.")
    stopping = _read("stops", "category", "The category of the stop in progress (the robot still brakes), or None.")

    def switch_drives_on(self) -> bool:
        ok = self.safety.switch_drives_on()
        if not ok and self.safety.mode in MANUAL_MODES:
            self.note("drives", "In T1 and T2 the enabling switch switches the drives on")
        self._flush()
        return ok

    @property
    def drives_on(self) -> bool:
        """The drives as the robot has them: on while a stop still brakes (a STOP 1 switches
        them off at standstill), otherwise as the safety state commands (`safety.drives_on`)."""
        return self.safety.drives_on or self.stops.braking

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

    @property
    def pointer(self) -> int | None:
        return self.executor.pointer

    set_run_mode = _command(ProgramRun.set_run_mode, "run")
    set_step_mode = _command(ProgramRun.set_step_mode, "run")
    set_scenario = _command(ProgramRun.set_scenario, "run")
    step_mode = _read("run", "step_mode", "What a single step runs: 'into', 'instruction', 'over' or 'out'.")

    def call_stack(self):
        """The routines active at the pointer, main first (`olp.controller.stepping.Frame`)."""
        return self.path.call_stack(self.pointer)

    def pointer_statement(self):
        """(routine, statement path) of the pointer in the program as written, or None."""
        return self.path.where(self.pointer)
    set_pointer = _command(ProgramRun.set_pointer, "run")
    start = _command(ProgramRun.start, "run")
    release_start = _command(ProgramRun.release_start, "run")
    run_until_idle = _command(ProgramRun.run_until_idle, "run", announce=False)
    program_state = _read("run", "program_state", ProgramRun.program_state.__doc__)
    run_mode = _read("run", "run_mode", "'step' or 'go'.")
    start_held = _read("run", "start_held", "The start key is held (T1, T2) or was pressed (AUT).")

    # -- teaching -----------------------------------------------------------------------------------

    record = _command(Teaching.record, "teaching")
    teach_aux_point = _command(Teaching.teach_aux_point, "teaching")
    touch_up = _command(Teaching.touch_up, "teaching")
    aux_q = _read("teaching", "aux_q", "The CIRC auxiliary point's joints, once taught.")

    # -- where the robot is -------------------------------------------------------------------------

    joints = _read("position", "joints")
    axes_deg = _read("position", "axes_deg")
    flange_world = _read("position", "flange_world")
    tcp_world = _read("position", "tcp_world")
    config = _read("position", "config")

    def axis_ranges_deg(self):
        """(lower, upper) of each axis in the controller's degrees at the robot's pose, the
        others kept (FANUC: the J3 range moves with J2)."""
        return self.position.axis_ranges_deg()

    def tcp_in(self, frame: str):
        """The TCP in a cell frame ('world', a base, or 'robot' for the robot base)."""
        return self.position.tcp_in(frame)

    def readout(self) -> Readout:
        return self.position.readout()

    def close(self) -> None:
        """Let go of the document and the PyBullet world; the controller is unusable after it."""
        self.document.changed.disconnect(self._on_document_changed)
        self.guide = None
        self.jogger.close()
        self.executor.close()
        self.jogging.close()
