"""The robot library: folders `robots/<name>/` holding `robot.urdf` and optional `robot.toml`.

Searched in order: the folders in $OLP_ROBOT_PATH (os.pathsep-separated), then the library shipped
with olp. A user adds a robot by dropping a folder with a URDF into one of them.
"""

from __future__ import annotations

import math
import os
import tomllib
from functools import lru_cache
from pathlib import Path

from olp.errors import OlpError
from olp.robot.model import ControllerData

_PACKAGE_ROOT = Path(__file__).resolve().parents[2]


def library_dirs() -> list[Path]:
    dirs = [Path(p) for p in os.environ.get("OLP_ROBOT_PATH", "").split(os.pathsep) if p]
    for candidate in (_PACKAGE_ROOT / "robots", Path(__file__).resolve().parents[1] / "data" / "robots"):
        if candidate.is_dir():
            dirs.append(candidate)
    return dirs


def robot_dirs() -> dict[str, Path]:
    """name -> folder, first one found wins (so a user's folder can shadow a shipped robot)."""
    found: dict[str, Path] = {}
    for base in library_dirs():
        for folder in sorted(base.iterdir()):
            if (folder / "robot.urdf").is_file() and folder.name not in found:
                found[folder.name] = folder
    return found


def robot_names() -> list[str]:
    return sorted(robot_dirs())


def find_robot(name: str) -> Path:
    """The folder of a robot given by library name, folder path or URDF path."""
    path = Path(name)
    if path.suffix == ".urdf" and path.is_file():
        return path.parent
    if (path / "robot.urdf").is_file():
        return path
    dirs = robot_dirs()
    if name in dirs:
        return dirs[name]
    close = [n for n in dirs if name.lower() in n or n in name.lower()]
    raise OlpError(f"unknown robot {name!r}",
                   hint=f"known robots: {', '.join(sorted(dirs)) or 'none'}"
                   + (f" (did you mean {close[0]!r}?)" if close else "")
                   + "; or give the path of a folder holding robot.urdf")


def load_robot(name: str):
    """Load a robot by library name or folder path (cached: robots are read-only)."""
    return _load(str(find_robot(name).resolve()))


@lru_cache(maxsize=None)
def _load(folder: str):
    from olp.robot.robot import Robot
    from olp.robot.urdf import read_urdf

    folder_path = Path(folder)
    urdf_path = folder_path / "robot.urdf"
    if not urdf_path.is_file():
        urdf_path = next(folder_path.glob("*.urdf"))
    urdf = read_urdf(urdf_path)
    from olp.robot.kinematics import build_chain

    chain = build_chain(urdf)
    controller = read_controller_data(folder_path / "robot.toml", chain, folder_path.name)
    return Robot(folder_path.name, urdf, controller, str(folder_path))


def _line_of(text: str, key: str) -> int | None:
    for number, line in enumerate(text.splitlines(), 1):
        if line.strip().startswith(key):
            return number
    return None


def read_controller_data(path: Path, chain, default_name: str) -> ControllerData:
    """robot.toml, or sensible defaults when the folder has none."""
    n = chain.dof
    limits = [j.limits for j in chain.joints]
    velocity = [lim.velocity for lim in limits]
    defaults = dict(
        display_name=default_name, axis_names=tuple(j.name for j in chain.joints),
        axis_sign=(1.0,) * n, axis_offset=(0.0,) * n,
        acceleration=tuple(min(3.0 * v, 20.0) for v in velocity),
        jerk=tuple(min(30.0 * v, 200.0) for v in velocity),
        home=tuple(0.0 if lim.lower <= 0.0 <= lim.upper else (lim.lower + lim.upper) / 2 for lim in limits),
    )
    if not path.is_file():
        return ControllerData(**defaults)
    text = path.read_text(encoding="utf-8")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise OlpError(f"malformed TOML: {err}", file=path, hint="fix the TOML syntax") from None

    def fail(key: str, message: str, hint: str | None = None) -> OlpError:
        return OlpError(message, file=path, line=_line_of(text, key), hint=hint)

    def vector(table: dict, key: str, scale: float = 1.0):
        if key not in table:
            return None
        values = table[key]
        if not isinstance(values, list) or len(values) != n:
            raise fail(key, f"{key} needs {n} values (one per actuated joint)")
        try:
            out = tuple(float(v) * scale for v in values)
        except (TypeError, ValueError):
            raise fail(key, f"{key} must be numbers") from None
        if not all(math.isfinite(v) for v in out):
            raise fail(key, f"{key} contains NaN or infinity")
        return out

    robot, axes, home = data.get("robot", {}), data.get("axes", {}), data.get("home", {})
    values = dict(defaults)
    for key in ("display_name", "vendor", "controller", "language"):
        if key in robot:
            values[key] = str(robot[key])
    for key in ("payload_kg", "reach_m"):
        if key in robot:
            values[key] = float(robot[key])
    names = axes.get("names")
    if names is not None:
        if not isinstance(names, list) or len(names) != n:
            raise fail("names", f"axes.names needs {n} names")
        values["axis_names"] = tuple(str(x) for x in names)
    for key, field, scale in (("sign", "axis_sign", 1.0), ("offset_deg", "axis_offset", math.pi / 180),
                              ("acceleration_deg_s2", "acceleration", math.pi / 180),
                              ("jerk_deg_s3", "jerk", math.pi / 180)):
        vec = vector(axes, key, scale)
        if vec is not None:
            values[field] = vec
    if any(s not in (1.0, -1.0) for s in values["axis_sign"]):
        raise fail("sign", "axes.sign values must be 1 or -1")
    for field, key in (("acceleration", "acceleration_deg_s2"), ("jerk", "jerk_deg_s3")):
        if any(v <= 0 for v in values[field]):
            raise fail(key, f"axes.{key} must be positive")
    axes_deg = vector(home, "axes_deg")
    if axes_deg is not None:
        q = tuple((math.radians(a) - o) / s for a, o, s in zip(axes_deg, values["axis_offset"], values["axis_sign"]))
        for name, value, lim in zip(values["axis_names"], q, limits):
            if not lim.lower - 1e-9 <= value <= lim.upper + 1e-9:
                raise fail("axes_deg", f"home position of {name} ({math.degrees(value):.3f} deg) is outside "
                           f"its limits [{math.degrees(lim.lower):.1f}, {math.degrees(lim.upper):.1f}] deg")
        values["home"] = q
    return ControllerData(**values)
