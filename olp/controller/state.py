"""Operating mode, enabling switch, E-stop, drives and overrides: when the robot may move.

The rules are the ones safety standards give manual and automatic modes (ISO 10218-1):
- T1 (manual reduced speed): TCP and flange at most 250 mm/s; T2 (manual high speed): programmed
  speed; both move only while the three-position enabling switch is held in its middle position.
  Releasing it or pressing it through (panic) stops the robot; after a panic the switch must be
  released completely before the middle position enables again.
- AUT: no enabling switch, but the drives must be switched on and no E-stop may be active.
- An E-stop stops the robot, switches the drives off and must be released and acknowledged.
- Changing the mode stops the robot and switches the drives off; a switch held through the
  change must be released and pressed again.
How the robot stops (STOP 0 / 1 / 2, braking on the path) is the controller's business
(`olp.controller.stops`): `on_stop(code, text)` names the trigger; `drives_on` here is the command.
Jogging is a T1 activity: KUKA allows no jogging in T2 or AUT (`jog_modes` makes it configurable).
"""

from __future__ import annotations

from enum import Enum
from typing import Callable

from olp.controller.messages import MessageList

T1_SPEED_LIMIT = 0.25  # m/s: TCP and flange in T1 (ISO 10218-1)
MIN_OVERRIDE = 0.01


class Mode(str, Enum):
    T1 = "T1"
    T2 = "T2"
    AUT = "AUT"


class Enabling(str, Enum):
    RELEASED = "released"
    MIDDLE = "middle"
    PANIC = "panic"


MANUAL_MODES = (Mode.T1, Mode.T2)


def _override(value: float) -> float:
    value = float(value)
    if not value == value:  # NaN
        raise ValueError("override must be a number")
    return min(max(value, MIN_OVERRIDE), 1.0)


class SafetyState:
    """`on_stop(code, text)` is called whenever a transition must stop all motion."""

    def __init__(self, messages: MessageList, on_stop: Callable[[str, str], None],
                 on_change: Callable[[], None] | None = None, *, jog_modes=(Mode.T1,),
                 mode_name: Callable[[Mode], str] | None = None) -> None:
        self.messages = messages
        self._on_stop = on_stop
        self._on_change = on_change or (lambda: None)
        self.jog_modes = tuple(Mode(m) for m in jog_modes)
        self.mode_name = mode_name or (lambda mode: mode.value)  # the vendor's name (FANUC: AUTO)
        self.mode = Mode.T1
        self.enabling = Enabling.RELEASED
        self._armed = True  # the switch has been released since the last panic or mode change
        self.estop_pressed = False
        self._aut_drives = False
        self.program_override = 1.0
        self.jog_override = 0.5
        self.clock: Callable[[], float] = lambda: 0.0

    # -- derived state --------------------------------------------------------------------------

    @property
    def enabled(self) -> bool:
        """The enabling switch counts: held in the middle, released since the last panic."""
        return self.enabling is Enabling.MIDDLE and self._armed

    @property
    def estop_active(self) -> bool:
        """Pressed, or released but not acknowledged yet."""
        return self.estop_pressed or self.messages.find("estop") is not None

    @property
    def drives_on(self) -> bool:
        if self.estop_active or self.messages.blocking:
            return False
        if self.mode in MANUAL_MODES:
            return self.enabled  # in manual modes the enabling switch switches the drives
        return self._aut_drives

    def motion_refusal(self) -> str | None:
        """Why the robot may not move now, or None."""
        if self.estop_pressed:
            return "E-stop pressed"
        if self.estop_active:
            return "Acknowledge the E-stop first"
        if self.messages.blocking:
            return f"Acknowledge first: {self.messages.blocking[0].text}"
        if self.mode in MANUAL_MODES and not self.enabled:
            if self.enabling is Enabling.MIDDLE:
                return "Release the enabling switch fully and press it again"
            return "Enabling switch not pressed"
        if self.mode is Mode.AUT and not self._aut_drives:
            return "Drives off: switch the drives on"
        return None

    def jog_refusal(self) -> str | None:
        if self.mode not in self.jog_modes:
            return f"Jogging not possible in {self.mode_name(self.mode)}"
        return self.motion_refusal()

    @property
    def speed_limit(self) -> float | None:
        """The Cartesian speed cap (m/s) of the mode, None for none."""
        return T1_SPEED_LIMIT if self.mode is Mode.T1 else None

    # -- operator actions -----------------------------------------------------------------------

    def set_mode(self, mode) -> None:
        mode = Mode(mode)
        if mode is self.mode:
            return
        self.mode = mode
        self._aut_drives = False
        if self.enabling is not Enabling.RELEASED:
            self._armed = False
        self._on_stop("mode", f"Operating mode {self.mode_name(mode)}: motion stopped")
        self.messages.post("mode", f"Operating mode {self.mode_name(mode)}", "info", time=self.clock())
        self._on_change()

    def set_enabling(self, position) -> None:
        position = Enabling(position)
        if position is self.enabling:
            return
        was_enabled = self.enabled
        self.enabling = position
        if position is Enabling.RELEASED:
            self._armed = True
        elif position is Enabling.PANIC:
            self._armed = False
        if was_enabled and not self.enabled:
            if position is Enabling.PANIC:
                self._on_stop("panic", "Enabling switch pressed through")
            else:
                self._on_stop("enabling", "Enabling switch released")
        self._on_change()

    def press_estop(self) -> None:
        self.estop_pressed = True
        self._aut_drives = False
        self._on_stop("estop", "E-stop pressed")
        self.messages.post("estop", "E-stop pressed", "error", blocking=True, time=self.clock(),
                           held_while=lambda: self.estop_pressed)
        self._on_change()

    def release_estop(self) -> None:
        """Unlatch the button; the message must still be acknowledged."""
        if self.estop_pressed:
            self.estop_pressed = False
            self._on_change()

    def switch_drives_on(self) -> bool:
        """The drives-on key (AUT); in T1/T2 the enabling switch does it (a note says so)."""
        if self.mode in MANUAL_MODES:
            self.messages.post("drives", "In T1 and T2 the enabling switch switches the drives on", "info",
                               time=self.clock())
            return False
        if self.estop_active or self.messages.blocking:
            return False
        self._aut_drives = True
        self._on_change()
        return True

    def switch_drives_off(self) -> None:
        self._aut_drives = False
        self._on_stop("drives", "Drives off")
        self._on_change()

    def set_program_override(self, fraction: float) -> None:
        self.program_override = _override(fraction)
        self._on_change()

    def set_jog_override(self, fraction: float) -> None:
        self.jog_override = _override(fraction)
        self._on_change()
