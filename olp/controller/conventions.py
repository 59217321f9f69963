"""What differs between the vendors' pendants: names of the coordinate systems and jog keys, the
modes that allow jogging, and the position readout (KUKA: A B C and S/T; ABB: quaternion and cf)."""

from __future__ import annotations

from dataclasses import dataclass

from olp.controller.jog import COORDINATES
from olp.controller.state import Mode

COORDINATE_LABELS = {
    "KUKA": {"axis": "Axes", "world": "World", "base": "Base", "tool": "Tool"},
    "ABB": {"axis": "Axes", "world": "World", "robot": "Base", "base": "Wobj", "tool": "Tool"},
}
DEFAULT_LABELS = {"axis": "Axes", "world": "World", "robot": "Robot", "base": "Base", "tool": "Tool"}
# KUKA jogs in T1 only; ABB also in manual full speed (at reduced speed, as every jog here)
JOG_MODES = {"KUKA": (Mode.T1,), "ABB": (Mode.T1, Mode.T2)}
# KUKA's A, B, C turn about Z, Y and X; ABB's Rx, Ry, Rz about X, Y and Z
ROTATION_KEYS = {"KUKA": ("A", "B", "C", (5, 4, 3))}
DEFAULT_ROTATION_KEYS = ("Rx", "Ry", "Rz", (3, 4, 5))


def coordinate_systems(vendor: str) -> list[tuple[str, str]]:
    labels = COORDINATE_LABELS.get(vendor, DEFAULT_LABELS)
    return [(key, labels[key]) for key in COORDINATES if key in labels]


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

    @classmethod
    def of(cls, pose, axes_deg, flags, base: str, tool: str) -> Readout:
        """`pose`: the TCP in the base; `flags`: olp.robot ConfigFlags of the joints."""
        x, y, z, a, b, c = pose.to_kuka_abc()
        abb = flags.abb
        return cls(tuple(float(v) for v in axes_deg), (x, y, z), (a, b, c), pose.quaternion, base, tool,
                   flags.kuka.s, flags.kuka.t, (abb.cf1, abb.cf4, abb.cf6, abb.cfx))
