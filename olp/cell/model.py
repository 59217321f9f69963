"""The work cell as data: robots placed in the world, tools, frames, parts, fixtures, signals.

Frozen values, SI units (m, kg), no file access: `olp.cell.io` reads and writes them. A Cell
checks its own consistency when built (unique names, known frames, no frame cycles) and raises
`ModelError`, whose `where` tells a loader which element to point at.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from olp.cell.shapes import Mesh, Shape
from olp.geometry import Pose

WORLD = "world"  # the root frame; every cell has it
FLANGE = "tool0"  # the robot's flange used as a tool: TCP = flange, no geometry
RESERVED_NAMES = (WORLD, FLANGE)
NAME_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}")
MAX_OFFSET = 50.0  # m from the world origin; larger means a unit slip (mm typed as m)
MAX_TOOL_OFFSET = 5.0  # m from the flange
MAX_TOOL_MASS = 1000.0  # kg
MAX_NUMBER = 999  # controller tool/base numbers and signal numbers are small integers
COLOUR_PATTERN = re.compile(r"#[0-9a-f]{6}([0-9a-f]{2})?")


class ModelError(ValueError):
    """An inconsistent cell or program. `where` = (collection, index or name, attribute or None)."""

    def __init__(self, message: str, *, where: tuple = (), hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.where = where
        self.hint = hint


def check_name(name: str, what: str) -> str:
    if not isinstance(name, str) or not NAME_PATTERN.fullmatch(name):
        raise ValueError(
            f"{what} name {name!r} is not a valid name: use letters, digits and _, "
            "starting with a letter or _, at most 64 characters"
        )
    return name


def check_text(text: str, what: str) -> str:
    """Text that an XML file can hold unchanged (no control characters, no carriage returns)."""
    if not isinstance(text, str):
        raise TypeError(f"{what} must be a string, not {type(text).__name__}")
    for ch in text:
        code = ord(ch)
        if (code < 0x20 and ch not in "\t\n") or 0xD800 <= code <= 0xDFFF or code in (0xFFFE, 0xFFFF):
            raise ValueError(f"{what} contains the control character {ch!r}")
    return text


def check_offset(pose: Pose, limit: float, what: str) -> Pose:
    if not isinstance(pose, Pose):
        raise TypeError(f"{what} must be a Pose, not {type(pose).__name__}")
    distance = math.dist(pose.position, (0.0, 0.0, 0.0))
    if distance > limit:
        raise ValueError(
            f"{what} is {distance:g} m away, more than {limit:g} m: is the unit right (mm)?"
        )
    return pose


def _check_number(number: int | None, what: str) -> None:
    if number is not None and not (isinstance(number, int) and 0 <= number <= MAX_NUMBER):
        raise ValueError(f"{what} number must be an integer 0..{MAX_NUMBER}, not {number!r}")


def _check_colour(colour: str) -> str:
    colour = colour.lower()
    if not COLOUR_PATTERN.fullmatch(colour):
        raise ValueError(f"colour {colour!r} is not #rrggbb or #rrggbbaa")
    return colour


def colour_rgba(colour: str) -> tuple[float, float, float, float]:
    """'#rrggbb[aa]' -> (r, g, b, a) in 0..1."""
    digits = colour[1:] + ("ff" if len(colour) == 7 else "")
    return tuple(int(digits[i : i + 2], 16) / 255.0 for i in range(0, 8, 2))


MAX_EXTERNAL_AXES = 6  # E1..E6 (KUKA $EX_AX_NUM, the six extjoint values of an ABB robtarget)


@dataclass(frozen=True)
class RobotPlacement:
    """A robot from the library (`model` = folder name in robots/) with its base pose in world,
    or on the mount (carriage) of the track `on`. `external`: the mechanisms whose axes are the
    robot's external axes E1.., in that order (default: the track it stands on)."""

    name: str
    model: str
    base: Pose = Pose()
    on: str | None = None
    external: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        check_name(self.name, "robot")
        if not self.model:
            raise ValueError("robot model is empty")
        check_offset(self.base, MAX_OFFSET, f"robot {self.name!r} base")
        if self.on is not None:
            check_name(self.on, "mechanism")
        external = tuple(self.external)
        for name in external:
            check_name(name, "mechanism")
        if len(set(external)) != len(external):
            raise ValueError(f"robot {self.name!r} names a mechanism twice in its external axes")
        object.__setattr__(self, "external", external)

    @property
    def external_mechanisms(self) -> tuple[str, ...]:
        """The mechanisms driving E1.., in order: `external`, else the track the robot is on."""
        return self.external or ((self.on,) if self.on else ())


@dataclass(frozen=True)
class Mechanism:
    """A mechanism from the library (a track, turntable or positioner: robots/ with [mechanism])
    with its base pose in world. A robot stands on a track's mount (RobotPlacement.on); frames
    are mounted on a turntable's or positioner's (Frame.parent = the mechanism's name)."""

    name: str
    model: str
    base: Pose = Pose()

    def __post_init__(self) -> None:
        check_name(self.name, "mechanism")
        if not self.model:
            raise ValueError("mechanism model is empty")
        check_offset(self.base, MAX_OFFSET, f"mechanism {self.name!r} base")


@dataclass(frozen=True)
class Tool:
    """A tool on the flange: TCP and centre of gravity relative to the flange frame tool0."""

    name: str
    tcp: Pose = Pose()
    mass: float = 0.0  # kg
    cog: tuple[float, float, float] = (0.0, 0.0, 0.0)  # m, flange frame
    shape: Shape | None = None  # in the flange frame
    colour: str = "#b0b0b0"
    number: int | None = None  # controller tool number (KUKA TOOL_DATA[n], ABB tooldata)

    def __post_init__(self) -> None:
        check_name(self.name, "tool")
        check_offset(self.tcp, MAX_TOOL_OFFSET, f"tool {self.name!r} TCP")
        if not (math.isfinite(self.mass) and 0.0 <= self.mass <= MAX_TOOL_MASS):
            raise ValueError(f"tool {self.name!r} mass must be 0..{MAX_TOOL_MASS:g} kg")
        cog = tuple(float(v) for v in self.cog)
        if len(cog) != 3 or not all(math.isfinite(v) for v in cog):
            raise ValueError(f"tool {self.name!r} centre of gravity needs 3 finite values")
        if math.dist(cog, (0.0, 0.0, 0.0)) > MAX_TOOL_OFFSET:
            raise ValueError(f"tool {self.name!r} centre of gravity is more than 5 m away")
        object.__setattr__(self, "cog", cog)
        object.__setattr__(self, "colour", _check_colour(self.colour))
        _check_number(self.number, "tool")


@dataclass(frozen=True)
class Frame:
    """A named frame (base / work object), its pose relative to `parent` (another frame, or a
    mechanism's mount: the frame then moves with the mechanism's axes)."""

    name: str
    pose: Pose = Pose()
    parent: str = WORLD
    number: int | None = None  # controller base number (KUKA BASE_DATA[n], ABB wobj)

    def __post_init__(self) -> None:
        check_name(self.name, "frame")
        check_offset(self.pose, MAX_OFFSET, f"frame {self.name!r}")
        _check_number(self.number, "frame")


@dataclass(frozen=True)
class Part:
    """A body in the cell: a movable `part` (can be gripped) or a static `fixture`."""

    name: str
    shape: Shape
    pose: Pose = Pose()  # in `frame`
    frame: str = WORLD
    colour: str = "#a0a0a0"
    kind: Literal["part", "fixture"] = "part"

    def __post_init__(self) -> None:
        check_name(self.name, self.kind)
        if self.kind not in ("part", "fixture"):
            raise ValueError(f"kind must be 'part' or 'fixture', not {self.kind!r}")
        check_offset(self.pose, MAX_OFFSET, f"{self.kind} {self.name!r}")
        object.__setattr__(self, "colour", _check_colour(self.colour))


@dataclass(frozen=True)
class Signal:
    """A digital I/O signal; `number` is the controller's ($OUT[n] / $IN[n], DO/DI index).
    `robot`: the robot whose controller has it (None: every robot's, as in a one-robot cell)."""

    name: str
    direction: Literal["in", "out"]
    number: int
    robot: str | None = None

    def __post_init__(self) -> None:
        check_name(self.name, "signal")
        if self.direction not in ("in", "out"):
            raise ValueError(f"signal direction must be 'in' or 'out', not {self.direction!r}")
        _check_number(self.number, "signal")
        if self.robot is not None:
            check_name(self.robot, "robot")

    def belongs_to(self, robot: str) -> bool:
        return self.robot is None or self.robot == robot


@dataclass(frozen=True)
class Wire:
    """One robot's output wired to another robot's input (signal names): when the robot owning
    `output` sets it, the robot owning `input` reads the same value (`olp.sim.multi_robot`)."""

    output: str
    input: str

    def __post_init__(self) -> None:
        check_name(self.output, "signal")
        check_name(self.input, "signal")


@dataclass(frozen=True)
class AllowedCollision:
    """Two bodies (robot, tool, part or fixture names) allowed to touch, e.g. torch and seam."""

    a: str
    b: str


FLANGE_TOOL = Tool(FLANGE)


@dataclass(frozen=True)
class Cell:
    name: str
    robots: tuple[RobotPlacement, ...] = ()
    tools: tuple[Tool, ...] = ()
    frames: tuple[Frame, ...] = ()
    parts: tuple[Part, ...] = ()  # parts and fixtures, in file order
    signals: tuple[Signal, ...] = ()
    allowed_collisions: tuple[AllowedCollision, ...] = ()
    mechanisms: tuple[Mechanism, ...] = ()
    description: str = ""
    allow_external_meshes: bool = False
    folder: Path | None = field(default=None, compare=False)  # mesh paths start here
    wires: tuple[Wire, ...] = ()  # outputs of one robot wired to inputs of another (last: positional calls)

    def __post_init__(self) -> None:
        check_name(self.name, "cell")
        check_text(self.description, "description")
        for attr in ("robots", "tools", "frames", "parts", "signals", "allowed_collisions", "mechanisms",
                     "wires"):
            object.__setattr__(self, attr, tuple(getattr(self, attr)))
        _check_cell(self)

    # -- lookups ------------------------------------------------------------------------------

    def robot(self, name: str | None = None) -> RobotPlacement:
        """The robot called `name`; without a name the cell's only robot."""
        if name is None:
            if len(self.robots) != 1:
                raise KeyError(f"cell {self.name!r} has {len(self.robots)} robots: name one")
            return self.robots[0]
        return _find(self.robots, name, "robot", self.name)

    def tool(self, name: str) -> Tool:
        """The tool called `name`; 'tool0' is the bare flange."""
        return FLANGE_TOOL if name == FLANGE else _find(self.tools, name, "tool", self.name)

    def frame(self, name: str) -> Frame:
        return _find(self.frames, name, "frame", self.name)

    def part(self, name: str) -> Part:
        return _find(self.parts, name, "part", self.name)

    def signal(self, name: str) -> Signal:
        return _find(self.signals, name, "signal", self.name)

    def signals_of(self, robot: str | None) -> tuple[Signal, ...]:
        """The signals robot `robot`'s controller has (None: the cell's only robot)."""
        name = self.robot(robot).name if self.robots else robot
        return tuple(s for s in self.signals if name is None or s.belongs_to(name))

    def alone(self, robot: str | None, others=None) -> Cell:
        """The cell without the robots `others` (default: every robot but `robot`; None: the only
        one), their signals, the wires and the allowed pairs that name them; the cell itself if
        nothing is left out. (One robot's own checks, reading one robot's program back.)"""
        from dataclasses import replace

        if len(self.robots) <= 1:
            return self
        keep = self.robot(robot).name
        others = {r.name for r in self.robots if r.name != keep} if others is None else set(others) - {keep}
        if not others:
            return self
        gone = {s.name for s in self.signals if s.robot in others}
        return replace(self, robots=tuple(r for r in self.robots if r.name not in others),
                       signals=tuple(s for s in self.signals if s.name not in gone),
                       wires=tuple(w for w in self.wires if not {w.output, w.input} & gone),
                       allowed_collisions=tuple(a for a in self.allowed_collisions if not {a.a, a.b} & others))

    def wire_to(self, signal: str) -> Wire | None:
        """The wire driving input `signal`, if any."""
        return next((w for w in self.wires if w.input == signal), None)

    def mechanism(self, name: str) -> Mechanism:
        return _find(self.mechanisms, name, "mechanism", self.name)

    def has_mechanism(self, name: str) -> bool:
        return any(m.name == name for m in self.mechanisms)

    def moving_frame(self, name: str) -> str | None:
        """The mechanism frame `name` is mounted on (through its parents), or None if it is fixed."""
        while name != WORLD:
            if self.has_mechanism(name):
                return name
            name = self.frame(name).parent
        return None

    def kinematics(self):
        """The cell's kinematic tree (`olp.cell.kinematics.CellTree`): world poses of frames and
        robot bases for given external axis values."""
        from olp.cell.kinematics import CellTree

        return CellTree(self)

    def has_frame(self, name: str) -> bool:
        return name == WORLD or any(f.name == name for f in self.frames)

    def has_tool(self, name: str) -> bool:
        return name == FLANGE or any(t.name == name for t in self.tools)

    def frame_pose(self, name: str, axes=None, *, tree=None) -> Pose:
        """Pose of frame `name` in world (composed through its parents). A frame on a mechanism
        is at the mechanism's axes `axes` ({mechanism: joint values}; default its home), through
        `tree` (the `kinematics()` tree; default: built here)."""
        pose = Pose()
        while name != WORLD:
            if self.has_mechanism(name):
                return (tree or self.kinematics()).mount_pose(name, (axes or {}).get(name)) @ pose
            frame = self.frame(name)
            pose = frame.pose @ pose
            name = frame.parent
        return pose

    def express(self, pose: Pose, frame: str, given_in: str | None = None, axes=None, *, tree=None) -> Pose:
        """`pose`, given in world or in frame `given_in`, expressed in frame `frame`:
        frame^-1 @ given_in @ pose (the one place a pose changes frame). Frames on a mechanism
        (positioner, turntable) are where its axes `axes` put them ({mechanism: joint values}, SI;
        the ones not given at their home; `CellTree.axes_of(robot, ext)` turns a robot's external
        axis values E1.. into this). A robot's name, as `frame` or `given_in`, is that robot's
        base, on its track where `axes` put the track: `given_in=robot` takes a TCP of the robot's
        forward kinematics into a cell frame, `frame=robot` a pose in a cell frame into the robot
        base (what its inverse kinematics solves). `tree`: the `kinematics()` tree to use (a
        caller expressing many poses builds it once; default: built when a frame hangs from a
        mechanism or a robot stands on a track)."""
        inverse = self._placed(frame, axes, tree).inv()
        return inverse @ pose if given_in is None else inverse @ self._placed(given_in, axes, tree) @ pose

    def _placed(self, name: str, axes, tree) -> Pose:
        """Frame, mechanism mount or robot base `name` in world, the mechanisms at `axes`."""
        robot = next((r for r in self.robots if r.name == name), None)
        if robot is None:
            return self.frame_pose(name, axes, tree=tree)
        if robot.on is None:
            return robot.base
        return Pose.from_matrix((tree or self.kinematics()).robot_base(name, axes))

    def part_pose(self, name: str) -> Pose:
        """Pose of a part or fixture in world."""
        part = self.part(name)
        return self.frame_pose(part.frame) @ part.pose

    def mesh_path(self, mesh: Mesh) -> Path:
        """Where a mesh file is, resolved against the cell folder."""
        path = Path(mesh.file)
        return path if path.is_absolute() or self.folder is None else self.folder / path

    def collision_allowed(self, a: str, b: str) -> bool:
        return any({c.a, c.b} == {a, b} for c in self.allowed_collisions)

    def reach(self, target, robot: str | None = None, *, tool: str = "tool0", frame: str = "world", near=None):
        """Can the robot reach `target`, in which configurations, how far from its limits and
        singularities? `target`: a TCP Pose in `frame` (default world) for `tool` (default the
        flange), a CartesianTarget (its own frame and configuration) or a JointTarget; `robot`: a
        placement name (default the cell's only robot); `near`: joints (rad) the solutions are
        sorted by (default home). Returns an `olp.cell.reach.Reach`: `.reachable`,
        `.configurations` (joints, axes in degrees, branch, KUKA S/T, ABB cf, `limit_margin` rad
        and its axis, `wrist`/`elbow` rad, `shoulder` m, `singular`, `score` 0..1), `.best`."""
        from olp.cell.reach import reach

        return reach(self, target, robot, tool=tool, frame=frame, near=near)

    @property
    def body_names(self) -> list[str]:
        """Names a collision pair may use: robots, tools, parts and fixtures."""
        return [x.name for group in (self.robots, self.tools, self.parts, self.mechanisms) for x in group]


def _find(items, name: str, what: str, cell: str):
    for item in items:
        if item.name == name:
            return item
    known = ", ".join(i.name for i in items) or "none"
    raise KeyError(f"cell {cell!r} has no {what} {name!r} (known: {known})")


def _check_cell(cell: Cell) -> None:
    """Cross-object rules; each failure names the offending entry for the loader."""
    seen: dict[str, str] = {}
    for group, items in (
        ("robots", cell.robots),
        ("tools", cell.tools),
        ("frames", cell.frames),
        ("parts", cell.parts),
        ("mechanisms", cell.mechanisms),
    ):
        for i, item in enumerate(items):
            where = (group, i, "name")
            if item.name in RESERVED_NAMES:
                raise ModelError(
                    f"the name {item.name!r} is reserved", where=where, hint="choose another name"
                )
            if item.name in seen:
                raise ModelError(
                    f"duplicate name {item.name!r} (already used by a {seen[item.name]})",
                    where=where,
                    hint="give every robot, tool, frame, part, fixture and mechanism its own name",
                )
            seen[item.name] = group[:-1]
    frames = {f.name: f for f in cell.frames}
    mechanisms = {m.name for m in cell.mechanisms}
    for i, frame in enumerate(cell.frames):
        if frame.parent not in mechanisms:
            _check_frame_ref(frame.parent, frames, ("frames", i, "parent"))
        chain, name = [frame.name], frame.parent
        while name != WORLD and name in frames:
            if name in chain:
                raise ModelError(
                    f"frame {frame.name!r} is its own ancestor ({' -> '.join(chain + [name])})",
                    where=("frames", i, "parent"),
                    hint="make the parent chain end at world",
                )
            chain.append(name)
            name = frames[name].parent
    for i, part in enumerate(cell.parts):
        _check_frame_ref(part.frame, frames, ("parts", i, "frame"))
    _check_robots_on_mechanisms(cell, mechanisms)
    _check_unique_numbers(cell.tools, "tools", "tool")
    _check_unique_numbers(cell.frames, "frames", "frame")
    bodies = set(cell.body_names)
    pairs = set()
    for i, pair in enumerate(cell.allowed_collisions):
        for attr in ("a", "b"):
            if getattr(pair, attr) not in bodies:
                raise ModelError(
                    f"allowed collision names unknown body {getattr(pair, attr)!r}",
                    where=("allowed_collisions", i, attr),
                    hint=f"use one of: {', '.join(sorted(bodies)) or 'none defined'}",
                )
        key = frozenset((pair.a, pair.b))
        if key in pairs:
            raise ModelError(
                f"collision pair {pair.a!r}-{pair.b!r} is listed twice",
                where=("allowed_collisions", i, None),
                hint="delete one of them",
            )
        pairs.add(key)
    _check_signals(cell)
    _check_wires(cell)


def _check_signals(cell: Cell) -> None:
    """Unique names; a controller number once per direction on each robot's controller."""
    robots = [r.name for r in cell.robots]
    names, numbers = set(), {}
    for i, signal in enumerate(cell.signals):
        if signal.name in names:
            raise ModelError(
                f"duplicate signal name {signal.name!r}",
                where=("signals", i, "name"),
                hint="give every signal its own name",
            )
        if signal.robot is not None and signal.robot not in robots:
            raise ModelError(f"signal {signal.name!r} names an unknown robot {signal.robot!r}",
                             where=("signals", i, "robot"), hint=f"use one of: {', '.join(robots) or 'none defined'}")
        key = (signal.direction, signal.number)
        clash = next((other for other in numbers.get(key, ())
                      if other is None or signal.robot is None or other == signal.robot), False)
        if clash is not False:
            on = "" if signal.robot is None and clash is None else f" on robot {signal.robot or clash!r}"
            raise ModelError(
                f"{signal.direction}put number {signal.number} is used by two signals{on}",
                where=("signals", i, "number"),
                hint="give every signal its own controller number",
            )
        names.add(signal.name)
        numbers.setdefault(key, []).append(signal.robot)


def _check_wires(cell: Cell) -> None:
    """A wire joins an output of one robot to an input of another; an input has one wire."""
    signals = {s.name: s for s in cell.signals}
    driven = set()
    for i, wire in enumerate(cell.wires):
        for attr, direction in (("output", "out"), ("input", "in")):
            name = getattr(wire, attr)
            known = ", ".join(s.name for s in cell.signals if s.direction == direction) or "none defined"
            if name not in signals or signals[name].direction != direction:
                raise ModelError(f"wire {'from' if direction == 'out' else 'to'} {name!r}: not an "
                                 f"{direction}put signal of the cell", where=("wires", i, attr),
                                 hint=f"use one of: {known}")
            if len(cell.robots) > 1 and signals[name].robot is None:
                raise ModelError(f"wire {'from' if direction == 'out' else 'to'} {name!r}: the signal "
                                 "names no robot", where=("wires", i, attr),
                                 hint=f'add robot="..." to <signal name="{name}">: whose controller has it')
        source, target = signals[wire.output], signals[wire.input]
        if source.robot is not None and source.robot == target.robot:
            raise ModelError(f"wire from {wire.output!r} to {wire.input!r}: both are robot {source.robot!r}'s",
                             where=("wires", i, None), hint="a wire joins two robots' controllers")
        if wire.input in driven:
            raise ModelError(f"input {wire.input!r} is wired twice", where=("wires", i, "input"),
                             hint="an input is driven by one output: delete one of the wires")
        driven.add(wire.input)


def _check_robots_on_mechanisms(cell: Cell, mechanisms: set) -> None:
    """A robot stands on a known mechanism; a mechanism gives its axes to one robot only.
    (What kind a mechanism is and how many axes it has is the library's: olp.cell.kinematics.)"""
    owner: dict[str, str] = {}
    known = ", ".join(sorted(mechanisms)) or "none defined"
    for i, robot in enumerate(cell.robots):
        if robot.on is not None and robot.on not in mechanisms:
            raise ModelError(f"robot {robot.name!r} stands on an unknown mechanism {robot.on!r}",
                             where=("robots", i, "on"), hint=f"use one of: {known}")
        for name in robot.external_mechanisms:
            if name not in mechanisms:
                raise ModelError(f"robot {robot.name!r} names an unknown mechanism {name!r} as external axes",
                                 where=("robots", i, "external"), hint=f"use one of: {known}")
            if name in owner:
                raise ModelError(f"mechanism {name!r} drives external axes of robot {owner[name]!r} already",
                                 where=("robots", i, "external"),
                                 hint="a mechanism's axes belong to one robot's controller")
            owner[name] = robot.name
        if robot.on is not None and robot.external and robot.on not in robot.external:
            raise ModelError(f"robot {robot.name!r} stands on {robot.on!r} but its external axes leave it out",
                             where=("robots", i, "external"), hint=f"add {robot.on} to external")


def _check_frame_ref(name: str, frames: dict, where: tuple) -> None:
    if name != WORLD and name not in frames:
        raise ModelError(
            f"unknown frame {name!r}",
            where=where,
            hint=f"use world or one of: {', '.join(frames) or 'no frames defined'}",
        )


def _check_unique_numbers(items, group: str, what: str) -> None:
    used: dict[int, str] = {}
    for i, item in enumerate(items):
        if item.number is None:
            continue
        if item.number in used:
            raise ModelError(
                f"{what} number {item.number} is used by {used[item.number]!r} too",
                where=(group, i, "number"),
                hint=f"give every {what} its own controller number",
            )
        used[item.number] = item.name
