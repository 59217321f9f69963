"""Jogging as the pendant offers it: the coordinate system, the increment, the active tool and
base, the jog keys, and the PyBullet world the collision checks ahead of a jog need.

A part of `VirtualController` (it gets it as `ctl`); the ruckig motion itself is
`olp.controller.jog.Jogger`.
"""

from __future__ import annotations

import numpy as np

from olp.cell.model import FLANGE, WORLD
from olp.controller import conventions
from olp.controller.jog_values import Increment


class Jogging:
    def __init__(self, ctl, tool: str) -> None:
        self.ctl = ctl
        self.tool = tool
        self.base = WORLD
        self.coordinates = "axis"
        self.increment: Increment | None = None
        self._key: tuple[int, int] | None = None
        self._queued: tuple[int, int] | None = None  # (row, direction) pressed while a jog braked
        self.shift = False  # the pendant's SHIFT key (FANUC: held with the jog key)
        self.group = "robot"  # what the axis keys move: the arm's axes or the external axes E1..En
        self._fine: str | None = None  # FANUC's VFINE / FINE override step, while it is the one set
        self.world = None
        self._world_tool = None

    def coordinate_systems(self) -> list[tuple[str, str]]:
        """(key, label) of the coordinate systems this vendor's pendant offers."""
        return conventions.coordinate_systems(self.ctl.vendor)

    def jog_labels(self) -> list[str]:
        """The labels next to the six jog key pairs for the current coordinate system (external
        axes: one per axis, KUKA's E1.., ABB's additional axes by mechanical unit)."""
        if self.group == "external" and self.coordinates == "axis":
            return conventions.external_labels(self.ctl.vendor, self.ctl.external_axes)
        return conventions.jog_labels(self.ctl.vendor, self.ctl.robot.axis_names, self.coordinates)

    def groups(self) -> list[tuple[str, str]]:
        """(key, label) of what the axis keys can move: the robot's axes, and its external axes
        if it has any."""
        groups = conventions.jog_groups(self.ctl.vendor)
        return groups if self.ctl.external_axes else groups[:1]

    def _may_select(self, name: str, choices, unknown: str, busy: str) -> bool:
        """`name` must be one of `choices` ((key, label) pairs; ValueError otherwise); False, with
        the note `busy`, while a jog still moves; else the jog is over and the choice may change."""
        if name not in dict(choices):
            raise ValueError(f"{unknown} {name!r} (use {', '.join(dict(choices))})")
        if self.ctl.jogger.moving:
            self.ctl.note("busy", busy)
            return False
        self.ctl.jogger.halt()
        return True

    def set_group(self, name: str) -> None:
        """Select what the jog keys move: 'robot', or 'external' (then in axis mode)."""
        ctl = self.ctl
        if not self._may_select(name, self.groups(), "no jog group", "Release the jog key before selecting other axes"):
            return
        self.group = name
        if name == "external" and self.coordinates != "axis":
            self.coordinates = "axis"  # external axes jog axis by axis
        ctl.touch("jog")

    def _key_of(self, row: int) -> int:
        return conventions.cartesian_key(self.ctl.vendor, row) if self.coordinates != "axis" else row

    def set_coordinates(self, name: str) -> None:
        if not self._may_select(name, self.coordinate_systems(), "unknown coordinate system",
                                "Release the jog key before changing the coordinate system"):
            return
        self.coordinates = name
        self.ctl.touch("jog")

    def coord_key(self) -> str:
        """The COORD key: the next coordinate system in the vendor's order (FANUC: JOINT, JGFRM,
        WORLD, TOOL, USER, then JOINT again). Returns the one selected."""
        self.set_coordinates(conventions.next_coordinates(self.ctl.vendor, self.coordinates))
        return self.coordinates

    def set_increment(self, increment: Increment | None) -> None:
        self.increment = increment
        self.ctl.touch("jog")

    @property
    def override_label(self) -> str:
        """The jog override as the pendant shows it: FANUC's 'VFINE', 'FINE', '1%' ... '100%',
        '50 %' for the others."""
        vendor = self.ctl.vendor
        if self._fine is not None and self.increment == conventions.FANUC_FINE_STEPS[self._fine]:
            return self._fine
        percent = round(self.ctl.safety.jog_override * 100)
        return f"{percent}%" if conventions.override_steps(vendor) else f"{percent} %"

    def override_key(self, up: bool) -> str | None:
        """The +% (up) or -% key: the next override step (FANUC: VFINE, FINE, 1 % steps to 5 %, then 5 %
        steps to 100 %; VFINE and FINE jog one small increment per key press). Returns the step's
        label; None (nothing changes) for vendors that set the override freely."""
        ctl = self.ctl
        current = self.override_label
        step = conventions.step_override(ctl.vendor, current, up)
        if step is None:
            return None
        if step.percent is None:
            self._fine = step.label
            self.increment = conventions.FANUC_FINE_STEPS[step.label]
            ctl.safety.set_jog_override(conventions.FINE_SPEED)
        else:
            if self._fine is not None and self.increment == conventions.FANUC_FINE_STEPS[self._fine]:
                self.increment = None  # from FINE to 1 %: continuous jogging again
            self._fine = None
            ctl.safety.set_jog_override(step.percent / 100.0)
        ctl.touch("jog", "state")
        return step.label

    def set_shift(self, held: bool) -> None:
        """Hold (True) or let go of the SHIFT key. On FANUC robots a jog key, and in T1 / T2 the
        start key (FWD), moves the robot only with SHIFT held: letting go of it stops the jog or
        the program as letting go of the key does."""
        held = bool(held)
        if held == self.shift:
            return
        self.shift = held
        if not held and conventions.jogs_with_shift(self.ctl.vendor):
            self._let_go(None, "SHIFT released")
            if self.ctl.run.start_held:  # SHIFT + FWD: a program in T1 / T2 stops as at the start key
                self.ctl.run.release_start("SHIFT released")
        self.ctl.touch("jog")

    def set_tool(self, name: str) -> None:
        ctl = self.ctl
        if not ctl.cell.has_tool(name):
            raise ValueError(f"cell {ctl.cell.name!r} has no tool {name!r}")
        if ctl.jogger.moving or ctl.executor.active:
            ctl.note("busy", "Stop the robot before selecting another tool")
            return
        ctl.jogger.halt()
        self.use_tool(name)
        ctl.touch("state", "pose")

    def use_tool(self, name: str) -> None:
        """Make `name` the active tool (speed monitoring follows)."""
        self.tool = name
        self.ctl.monitor.renew()

    def set_base(self, name: str) -> None:
        ctl = self.ctl
        if not ctl.cell.has_frame(name):
            raise ValueError(f"cell {ctl.cell.name!r} has no base {name!r}")
        if ctl.jogger.moving:
            ctl.note("busy", "Release the jog key before selecting another base")
            return
        self.base = name
        ctl.touch("state", "pose")

    def press(self, row: int, direction: int) -> bool:
        """Press the + (direction 1) or - (-1) key of jog row `row` (0..5)."""
        ctl = self.ctl
        why = ctl.safety.jog_refusal() or ctl.stops.refusal()
        if why is None and ctl.executor.active:
            why = "Program running: stop it before jogging"
        if why is None and conventions.jogs_with_shift(ctl.vendor) and not self.shift:
            why = "Hold SHIFT with the jog key"
        if why is not None:
            ctl.note("refused", why, "warning")
            return False
        external = self.group == "external" and self.coordinates == "axis"
        if external and row >= len(ctl.external_axes):
            ctl.note("refused", f"The robot has {len(ctl.external_axes)} external axes: key row {row + 1} "
                     "moves none", "warning")
            return False
        self.ensure_world()
        ctl.guard.place_external(ctl.ext)
        cartesian = self.coordinates != "axis"
        self._key = (row, direction)
        if external:
            ok = ctl.jogger.press_external(ctl.q, ctl.ext, row, direction, increment=self.increment,
                                           override=ctl.safety.jog_override)
        else:
            ok = ctl.jogger.press(
                ctl.q, self._key_of(row), direction, coordinates=self.coordinates, increment=self.increment,
                override=ctl.safety.jog_override, base=ctl.base_matrix,
                tool=ctl.cell.tool(self.tool).tcp.matrix,
                frame_rotation=self._frame_rotation() if cartesian else None, points=ctl.monitor.points)
        if ok:
            self._queued = None
            ctl.stops.cancel_soft()
        elif ctl.jogger.moving:  # the previous jog still brakes: this key starts when it has stopped
            self._queued = (row, direction)
            ctl.note("queued", f"{self.key_name(row, direction)} waits until the previous jog has stopped "
                     "(keep the key pressed)")
        ctl.touch("jog")
        return ok

    def key_name(self, row: int, direction: int) -> str:
        """'A2+' (axis jogging, the controller's axis names) or 'Z-' / 'B+' / FANUC's 'W+'."""
        names = self.jog_labels() if self.coordinates != "axis" or self.group == "external" else (
            self.ctl.robot.axis_names or self.ctl.robot.joint_names)
        name = names[row] if row < len(names) else f"key {row + 1}"
        return f"{name}{'+' if direction > 0 else '-'}"

    def start_queued(self) -> None:
        """A key pressed while the previous jog braked starts once the robot stands (each cycle)."""
        if self._queued is not None and not self.ctl.jogger.moving:
            row, direction = self._queued
            self._queued = None
            self.press(row, direction)

    def release(self, row: int | None = None) -> None:
        self._let_go(row, "Jog key released")

    def _let_go(self, row: int | None, why: str) -> None:
        """The jog key of `row` (None: any) no longer drives the robot: it brakes."""
        ctl = self.ctl
        m = ctl.jogger.motion
        key = None if row is None else self._key_of(row)
        if (m is not None and m.held and m.goal is None and not ctl.stops.braking and ctl.jogger.moving
                and (key is None or m.key == key)):
            ctl.stops.measure("jog", why)
        if self._queued is not None and (row is None or self._queued[0] == row):
            self._queued = None  # let go before it could start: nothing to do
        ctl.jogger.release(None if row is None or ctl.jogger.motion is None else self._key_of(row))
        ctl.touch("jog")

    @property
    def active_jog(self) -> tuple[int, int] | None:
        """(row, direction) of the jog key driving the robot now, or None."""
        return self._key if self.ctl.jogger.active else None

    def _frame_rotation(self) -> np.ndarray:
        ctl = self.ctl
        if self.coordinates == "world":
            return np.eye(3)
        if self.coordinates == "robot":
            return ctl.base_matrix[:3, :3]
        if self.coordinates == "base":
            return ctl.frame_pose(self.base).rotation
        return ctl.tcp_world.rotation

    def ensure_world(self) -> None:
        """Build the PyBullet world collision checks need (with the active tool) if it is not
        there yet; rebuilt when the tool changes. Motion sources call it before moving."""
        ctl = self.ctl
        if not ctl.settings.collisions or self._world_tool == self.tool:
            return
        from olp.sim.partners import process_partners
        from olp.sim.world import World

        if self.world is not None:
            self.world.close()
        tools = [] if self.tool == FLANGE else [self.tool]
        self.world = World(ctl.cell, robot=ctl.placement.name, tools=tools)
        self._world_tool = self.tool
        ctl.guard.world = self.world
        ctl.guard.check_collisions = True
        ctl.guard.tool = self.tool
        ctl.guard.partners = process_partners(ctl.cell, ctl.program)
        ctl.guard.prepare()
        ctl.guard.place_external(ctl.ext)  # the mechanisms where the external axes stand

    def program_changed(self) -> None:
        """A point taught in another frame brings its bodies into the collision checks."""
        if self.world is not None:
            from olp.sim.partners import process_partners

            self.ctl.guard.partners = process_partners(self.ctl.cell, self.ctl.program)

    def close(self) -> None:
        if self.world is not None:
            self.world.close()
            self.world = None
