"""The robot's external axes as the controller has them: the mechanisms of the cell's kinematic
tree that move it or its work (a track, a positioner, a turntable: `olp.cell.kinematics`), their
axes E1..En (SI) with the values they start at, what the jog engine needs to jog them
(`olp.controller.jog_values.ExternalAxes`), and where a set of their values puts the robot base
and the cell's frames. A robot without such mechanisms has no axes (`tree` None) and stands on
its placement's base.
"""

from __future__ import annotations

import numpy as np

from olp.controller.jog_values import ExternalAxes


class Mechanisms:
    def __init__(self, cell, placement) -> None:
        self.placement = placement
        self.tree = cell.kinematics() if placement.external_mechanisms else None
        self.axes = self.tree.external_axes(placement.name) if self.tree is not None else ()

    def start(self, ext=None) -> np.ndarray:
        """The axes' values to start at (SI): `ext`, or their home values; ValueError for the
        wrong number of values."""
        values = np.array([a.home for a in self.axes] if ext is None else ext, dtype=float).reshape(-1)
        if len(values) != len(self.axes):
            raise ValueError(f"external axis values need {len(self.axes)} values, got {len(values)}")
        return values

    def jog_axes(self, assess, margin: float) -> ExternalAxes | None:
        """The axes as jogging needs them (None without any); `assess(q, ext)` is the guard's
        check with the mechanisms at ext, `margin` (rad) the software limit switches' margin."""
        if not self.axes:
            return None
        carries = [a.mechanism == self.placement.on for a in self.axes]
        jerk = [self.tree.mechanisms[a.mechanism].robot.jerk_limits[a.index] for a in self.axes]
        return ExternalAxes(self.axes, jerk, carries, assess, margin)

    def axes_of(self, ext) -> dict:
        """{mechanism: joint values} at the external axis values `ext` ({} without any)."""
        return self.tree.axes_of(self.placement.name, ext) if self.tree is not None else {}

    def robot_base(self, ext) -> np.ndarray:
        """The robot base in world (on its track's carriage where `ext` puts it)."""
        if self.tree is None or self.placement.on is None:
            return self.placement.base.matrix
        return self.tree.robot_base(self.placement.name, self.axes_of(ext))

    def frame_pose(self, cell, name: str, ext):
        """Frame `name` of `cell` in world, on a positioner or turntable where `ext` puts it."""
        return cell.frame_pose(name, self.axes_of(ext) or None)
