"""Configuration (branch) of an arm: which of the IK solutions a joint vector is.

Vendor-neutral `Branch`; the vendor encodings (KUKA S/T, ABB cf1/cf4/cf6/cfx) are computed from
joint values here because they depend on the arm's geometry, and live with the robot.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Shoulder = Literal["front", "back"]
Elbow = Literal["up", "down"]
Wrist = Literal["noflip", "flip"]


@dataclass(frozen=True)
class Branch:
    """One of the (up to) eight closed-form solution families of a 6-axis arm.

    shoulder: the wrist centre lies in front of axis 1 ("front") or behind it ("back", overhead).
    elbow: the elbow lies above ("up") or below ("down") the line from shoulder to wrist centre,
        judged in the arm's usual floor-mounted sense.
    wrist: axis 5 is positive ("noflip") or negative ("flip").
    """

    shoulder: Shoulder = "front"
    elbow: Elbow = "up"
    wrist: Wrist = "noflip"

    def __post_init__(self) -> None:
        if self.shoulder not in ("front", "back"):
            raise ValueError(f"shoulder must be 'front' or 'back', not {self.shoulder!r}")
        if self.elbow not in ("up", "down"):
            raise ValueError(f"elbow must be 'up' or 'down', not {self.elbow!r}")
        if self.wrist not in ("noflip", "flip"):
            raise ValueError(f"wrist must be 'noflip' or 'flip', not {self.wrist!r}")


@dataclass(frozen=True)
class KukaStatusTurn:
    """KUKA Status and Turn. S bit 0: wrist centre behind A1; bit 1: A3 beyond the stretched angle;
    bit 2: A5 < 0. T bit i: axis A(i+1) < 0."""

    s: int
    t: int

    def __str__(self) -> str:
        return f"S {self.s} ('B{self.s:03b}'), T {self.t} ('B{self.t:06b}')"


@dataclass(frozen=True)
class AbbConfData:
    """ABB confdata: quadrants of axes 1, 4, 6 (floor(angle / 90 deg)) and cfx
    (4: wrist centre behind axis 1, 2: behind the lower arm, 1: axis 5 < 0)."""

    cf1: int
    cf4: int
    cf6: int
    cfx: int

    def __str__(self) -> str:
        return f"[{self.cf1},{self.cf4},{self.cf6},{self.cfx}]"


@dataclass(frozen=True)
class ConfigFlags:
    branch: Branch
    kuka: KukaStatusTurn
    abb: AbbConfData


def encode_flags(branch: Branch, axes_deg) -> ConfigFlags:
    """Vendor encodings of a branch, given the controller's displayed axis values in degrees."""
    import math

    back, down, flip = branch.shoulder == "back", branch.elbow == "down", branch.wrist == "flip"
    s = int(back) | (int(not down) << 1) | (int(flip) << 2)
    t = sum(1 << i for i, value in enumerate(axes_deg[:6]) if value < 0.0)
    quadrant = lambda deg: int(math.floor(deg / 90.0))  # noqa: E731
    cfx = 4 * int(back) + 2 * int(down) + int(flip)
    abb = AbbConfData(quadrant(axes_deg[0]), quadrant(axes_deg[3]), quadrant(axes_deg[5]), cfx)
    return ConfigFlags(branch, KukaStatusTurn(s, t), abb)


def branch_from_kuka_status(s: int) -> Branch:
    return Branch("back" if s & 1 else "front", "up" if s & 2 else "down", "flip" if s & 4 else "noflip")


def branch_from_abb_cfx(cfx: int) -> Branch:
    return Branch("back" if cfx & 4 else "front", "down" if cfx & 2 else "up", "flip" if cfx & 1 else "noflip")
