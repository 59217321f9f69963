"""What differs between the vendors' pendants: names of the coordinate systems and jog keys, the
modes that allow jogging, the position readout (KUKA: A B C and S/T; ABB: quaternion and cf; FANUC:
W P R and the CONFIG string), FANUC's speed override steps and its alarm style.

FANUC (R-30iB pendant): the COORD key cycles JOINT -> JGFRM -> WORLD -> TOOL -> USER (olp's robot
base frame stands for the jog frame JGFRM, whose default is the world frame; USER is the active
user frame); the rotation keys are W, P, R about x, y, z; jogging is allowed in T1 and T2 (here
always at reduced speed); SHIFT + a jog key with the deadman held is the enabling practice. The
+%/-% keys step the override VFINE, FINE (incremental jogging: one step per key press), then 1 %
steps from 1 % to 5 % and 5 % steps from 5 % to 100 % (see FANUC_OVERRIDE for the sources).
Alarms read 'FACILITY-NNN text' (SRVO-001 Operator panel E-stop).
Lead-through on FANUC's collaborative robots is hand guidance: free, translation only, rotation only.
"""

from __future__ import annotations

from dataclasses import dataclass

from olp.controller.jog_values import COORDINATES, Increment
from olp.controller.state import Mode

COORDINATE_LABELS = {
    "KUKA": {"axis": "Axes", "world": "World", "base": "Base", "tool": "Tool"},
    "ABB": {"axis": "Axes", "world": "World", "robot": "Base", "base": "Wobj", "tool": "Tool"},
    "FANUC": {"axis": "JOINT", "robot": "JGFRM", "world": "WORLD", "tool": "TOOL", "base": "USER"},
}
# the order the pendant's COORD key cycles through (default: olp's COORDINATES order)
COORDINATE_ORDER = {"FANUC": ("axis", "robot", "world", "tool", "base")}
DEFAULT_LABELS = {"axis": "Axes", "world": "World", "robot": "Robot", "base": "Base", "tool": "Tool"}
# KUKA jogs in T1 only; ABB also in manual full speed (at reduced speed, as every jog here)
JOG_MODES = {"KUKA": (Mode.T1,), "ABB": (Mode.T1, Mode.T2), "FANUC": (Mode.T1, Mode.T2)}
# the operating modes in the vendor's words (olp's Mode values T1 / T2 / AUT otherwise)
MODE_NAMES = {"FANUC": {"T1": "T1", "T2": "T2", "AUT": "AUTO"}}  # the R-30iB's mode switch
# FANUC jogs with SHIFT held together with the jog key (and the deadman held): a jog key alone
# does not move the robot, letting go of SHIFT stops it as letting go of the jog key does
SHIFT_JOG = ("FANUC",)
# KUKA's A, B, C turn about Z, Y and X; ABB's Rx, Ry, Rz about X, Y and Z
ROTATION_KEYS = {"KUKA": ("A", "B", "C", (5, 4, 3)), "FANUC": ("W", "P", "R", (3, 4, 5))}
DEFAULT_ROTATION_KEYS = ("Rx", "Ry", "Rz", (3, 4, 5))


def mode_name(vendor: str, mode) -> str:
    """The mode in the controller's messages: 'AUTO' for FANUC's automatic mode, olp's T1 / T2 /
    AUT for the others (the ABB pendant's buttons read Manual / Manual 100% / Auto, its messages
    keep olp's names)."""
    value = getattr(mode, "value", mode)
    return MODE_NAMES.get(vendor, {}).get(value, value)


def jogs_with_shift(vendor: str) -> bool:
    return vendor in SHIFT_JOG


def coordinate_systems(vendor: str) -> list[tuple[str, str]]:
    labels = COORDINATE_LABELS.get(vendor, DEFAULT_LABELS)
    return [(key, labels[key]) for key in COORDINATE_ORDER.get(vendor, COORDINATES) if key in labels]


def next_coordinates(vendor: str, current: str) -> str:
    """The coordinate system the COORD key selects after `current` (it wraps around)."""
    keys = [key for key, _ in coordinate_systems(vendor)]
    return keys[(keys.index(current) + 1) % len(keys)] if current in keys else keys[0]


@dataclass(frozen=True)
class OverrideStep:
    """One step of the pendant's speed override: a percentage, or incremental jogging (FANUC's
    VFINE/FINE: one small step per key press, `percent` None)."""

    label: str
    percent: float | None


# FANUC's incremental jog steps (one step per key press). FANUC's manuals call them small
# distances without a figure we could check: these are olp's estimates, (uncertain).
FANUC_FINE_STEPS = {"VFINE": Increment.mm_deg(0.001), "FINE": Increment.mm_deg(0.01)}
# the jog speed of an incremental step (fraction of the jog speeds)
FINE_SPEED = 0.01

# The +%/-% steps of an R-30iB pendant: VFINE, FINE, 1 % steps from 1 % to 5 %, 5 % steps from 5 %
# to 100 % (issue 22; olp went from 1 % straight to 5 % before). This is the table of FANUC's operator
# manual (R-30iB, B-83284EN, "Feedrate override") as we remember it; no public copy of that manual
# could be read for the check, so it is not a checked fact. Two independent public teach-pendant
# simulators on GitHub hold the same steps (one marks the steps below 5 % unverified).
# Not modelled: SHIFT + +%/-% (with $SHFTOV_ENB = 1: VFINE, FINE, 5 %, 50 %, 100 %).
FANUC_OVERRIDE = ((OverrideStep("VFINE", None), OverrideStep("FINE", None))
                  + tuple(OverrideStep(f"{p}%", float(p)) for p in range(1, 5))
                  + tuple(OverrideStep(f"{p}%", float(p)) for p in range(5, 101, 5)))


def override_steps(vendor: str) -> tuple[OverrideStep, ...]:
    """The override steps of the +%/-% keys (FANUC); other vendors set the override freely (empty)."""
    return FANUC_OVERRIDE if vendor == "FANUC" else ()


def step_override(vendor: str, current: str, up: bool) -> OverrideStep | None:
    """The step after (up) or before the one labelled `current`; None for vendors without steps."""
    steps = override_steps(vendor)
    if not steps:
        return None
    labels = [s.label for s in steps]
    k = labels.index(current) if current in labels else 0
    return steps[min(len(steps) - 1, k + 1) if up else max(0, k - 1)]


# FANUC alarm codes for what olp's controller reports (R-30iB alarm codes as the operator manuals list them)
FANUC_ALARMS = {
    "estop": "SRVO-001 Operator panel E-stop",
    "pendant_estop": "SRVO-002 Teach pendant E-stop",
    "enabling": "SRVO-003 Deadman switch released",
    "limit": "MOTN-017 Limit error",
    "reach": "MOTN-018 Position not reachable",
    "singularity": "MOTN-023 In singularity",
    "collision": "SRVO-050 Collision Detect alarm",
    "tp_disabled": "TPIF-104 Teach Pendant is disabled",
}
# olp's refusals (code "refused") that FANUC reports with one of its alarms: the refusal's first
# words -> the alarm kind. The others (SHIFT not held, a program running ...) have no FANUC alarm
# we know of and keep olp's words.
FANUC_REFUSALS = (("E-stop pressed", "estop"), ("Acknowledge the E-stop", "estop"),
                  ("Enabling switch", "enabling"), ("Release the enabling switch", "enabling"),
                  ("Jogging not possible in AUTO", "tp_disabled"), ("Workspace limit", "reach"),
                  ("Software limit switch", "limit"), ("Singularity", "singularity"),
                  ("Collision ahead", "collision"))


def alarm_text(vendor: str, kind: str, message: str, axis: int | None = None) -> str:
    """A controller message in the vendor's style: FANUC prefixes its alarm code ('MOTN-017 Limit
    error (G:1^A:3^)'), the others keep olp's message."""
    if vendor != "FANUC" or kind not in FANUC_ALARMS:
        return message
    code = FANUC_ALARMS[kind]
    where = f" (G:1^A:{axis}^)" if axis is not None and kind == "limit" else ""
    return f"{code}{where}: {message}"


def alarm_style(vendor: str):
    """The message window's style for `vendor` (olp.controller.messages.MessageList): FANUC's
    alarm codes, the axis of a limit alarm read from olp's text ('... J3 +'); None for the others."""
    if vendor != "FANUC":
        return None
    import re

    def style(code: str, text: str) -> str:
        if code == "refused":
            code = next((kind for start, kind in FANUC_REFUSALS if text.startswith(start)), code)
        axis = re.search(r"(\d+)\s*[+-]\s*$", text) if code == "limit" else None
        return alarm_text(vendor, code, text, int(axis[1]) if axis else None)

    return style


# lead-through modes as the pendant names them (olp.controller.leadthrough.MODES); FANUC's
# collaborative robots (CR-35iA) offer hand guidance free, translation only and rotation only
LEADTHROUGH_LABELS = {"free": "Free (6 DOF)", "translation": "Translation only", "rotation": "Rotation only",
                      "axis": "Single axis", "plane": "Plane", "floating": "Floating (springs)"}
VENDOR_LEADTHROUGH_LABELS = {"FANUC": {"free": "Hand guidance: free",
                                       "translation": "Hand guidance: translation only",
                                       "rotation": "Hand guidance: rotation only"}}


def leadthrough_modes(vendor: str) -> list[tuple[str, str]]:
    """(mode, label) of the lead-through modes in the pendant's order, in the vendor's words."""
    from olp.controller.leadthrough import MODES

    labels = {**LEADTHROUGH_LABELS, **VENDOR_LEADTHROUGH_LABELS.get(vendor, {})}
    return [(mode, labels[mode]) for mode in MODES]


# the jog keys' axis sets: the arm's axes, and the external axes as the vendor names them
JOG_GROUPS = {"KUKA": {"robot": "Robot axes", "external": "External axes E1–E6"},
              "ABB": {"robot": "Robot", "external": "Additional axes"}}
DEFAULT_JOG_GROUPS = {"robot": "Robot", "external": "External axes"}


def jog_groups(vendor: str) -> list[tuple[str, str]]:
    labels = JOG_GROUPS.get(vendor, DEFAULT_JOG_GROUPS)
    return [("robot", labels["robot"]), ("external", labels["external"])]


def external_labels(vendor: str, axes) -> list[str]:
    """The jog keys' labels for external axes (olp.cell.kinematics.ExternalAxis): KUKA's E1, E2 ...;
    ABB's additional axes by mechanical unit and axis ('positioner1 1')."""
    if vendor == "ABB":
        return [f"{a.mechanism} {a.index + 1}" for a in axes]
    return [a.name for a in axes]


def jog_modes(vendor: str) -> tuple:
    return JOG_MODES.get(vendor, (Mode.T1,))


def jog_labels(vendor: str, axis_names, coordinates: str) -> list[str]:
    if coordinates == "axis":
        return list(axis_names)
    return ["X", "Y", "Z", *ROTATION_KEYS.get(vendor, DEFAULT_ROTATION_KEYS)[:3]]


def cartesian_key(vendor: str, row: int) -> int:
    """Row of the jog keys -> Cartesian dof (x y z rx ry rz)."""
    return row if row < 3 else ROTATION_KEYS.get(vendor, DEFAULT_ROTATION_KEYS)[3][row - 3]


@dataclass(frozen=True)
class Readout:
    """What the pendant's position window shows, in the controller's units (mm, deg)."""

    axes_deg: tuple[float, ...]
    xyz_mm: tuple[float, float, float]  # TCP in the active base
    abc_deg: tuple[float, float, float]  # KUKA A, B, C (Rz Ry Rx)
    quaternion: tuple[float, float, float, float]  # ABB q1..q4
    base: str
    tool: str
    status: int  # KUKA S
    turn: int  # KUKA T
    cf: tuple[int, int, int, int]  # ABB cf1, cf4, cf6, cfx
    config: str = ""  # FANUC CONFIG ('N U T, 0, 0, 0')
    ext: tuple[float, ...] = ()  # external axes E1..En in mm (sliding) or deg (turning)
    ext_names: tuple[str, ...] = ()
    ext_units: tuple[str, ...] = ()

    @property
    def wpr_deg(self) -> tuple[float, float, float]:
        """FANUC's W, P, R (about x, y, z): KUKA's C, B, A."""
        a, b, c = self.abc_deg
        return (c, b, a)

    @classmethod
    def of(cls, pose, axes_deg, flags, base: str, tool: str) -> Readout:
        """`pose`: the TCP in the base; `flags`: olp.robot ConfigFlags of the joints."""
        x, y, z, a, b, c = pose.to_kuka_abc()
        abb = flags.abb
        fanuc = getattr(flags, "fanuc", None)
        return cls(tuple(float(v) for v in axes_deg), (x, y, z), (a, b, c), pose.quaternion, base, tool,
                   flags.kuka.s, flags.kuka.t, (abb.cf1, abb.cf4, abb.cf6, abb.cfx), "" if fanuc is None else str(fanuc))
