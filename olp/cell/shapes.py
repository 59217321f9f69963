"""Shapes of tools, parts and fixtures: a mesh file or a primitive. SI units (m).

Primitives are centred on their body's frame (the cylinder's axis is z), as in URDF and PyBullet.
A mesh's coordinates are in its body's frame, in the file's `unit`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

MESH_SUFFIXES = (".stl", ".obj", ".ply", ".glb")
MESH_UNITS = {"m": 1.0, "mm": 0.001}
MAX_SIZE = 50.0  # m; anything larger is a typo (mm written as m, an extra zero)


def _check_length(value: float, what: str) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"{what} must be a positive length, got {value!r}")
    if value > MAX_SIZE:
        raise ValueError(f"{what} is {value:g} m, more than {MAX_SIZE:g} m: is the unit right?")
    return value


@dataclass(frozen=True)
class Mesh:
    """A mesh file (STL, OBJ, PLY or GLB), `file` relative to the cell folder as written."""

    file: str
    unit: str = "mm"

    def __post_init__(self) -> None:
        if not self.file:
            raise ValueError("mesh file name is empty")
        if Path(self.file).suffix.lower() not in MESH_SUFFIXES:
            raise ValueError(
                f"mesh {self.file!r} is not one of {', '.join(MESH_SUFFIXES)}"
            )
        if self.unit not in MESH_UNITS:
            raise ValueError(f"mesh unit must be one of {sorted(MESH_UNITS)}, not {self.unit!r}")

    @property
    def scale(self) -> float:
        """Factor from file coordinates to metres."""
        return MESH_UNITS[self.unit]


@dataclass(frozen=True)
class Box:
    size: tuple[float, float, float]  # m, along x, y, z

    def __post_init__(self) -> None:
        if len(self.size) != 3:
            raise ValueError(f"box size needs 3 lengths, got {len(self.size)}")
        size = tuple(_check_length(v, f"box size {axis}") for v, axis in zip(self.size, "xyz"))
        object.__setattr__(self, "size", size)


@dataclass(frozen=True)
class Cylinder:
    radius: float  # m
    length: float  # m, along z

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _check_length(self.radius, "cylinder radius"))
        object.__setattr__(self, "length", _check_length(self.length, "cylinder length"))


@dataclass(frozen=True)
class Sphere:
    radius: float  # m

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _check_length(self.radius, "sphere radius"))


Shape = Mesh | Box | Cylinder | Sphere
