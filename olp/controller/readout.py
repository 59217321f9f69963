"""Where the robot is, as the pendant shows it: joints, axis values, flange and TCP poses, the
configuration, the external axes (mm, deg), the readout in the active base and tool (the base
and the frames where the external axes put them: `olp.controller.mechanisms`). A part of
`VirtualController` (it gets it as `ctl`), without state of its own."""

from __future__ import annotations

import numpy as np

from olp.controller.conventions import Readout
from olp.geometry import Pose


class Position:
    def __init__(self, ctl) -> None:
        self.ctl = ctl

    @property
    def joints(self) -> np.ndarray:
        return self.ctl.q.copy()

    @property
    def axes_deg(self) -> np.ndarray:
        return self.ctl.robot.to_controller_deg(self.ctl.q)

    @property
    def flange_world(self) -> Pose:
        return Pose.from_matrix(self.ctl.base_matrix @ self.ctl.robot.fk_matrix(self.ctl.q))

    @property
    def tcp_world(self) -> Pose:
        return self.flange_world @ self.ctl.cell.tool(self.ctl.tool).tcp

    def tcp_in(self, frame: str) -> Pose:
        """The TCP in a cell frame ('world', a base, or 'robot' for the robot base)."""
        ctl = self.ctl
        where = ctl.placement.name if frame == "robot" else frame
        return ctl.cell.express(self.tcp_world, where, axes=ctl.mechanism_axes() or None, tree=ctl.tree)

    def axis_ranges_deg(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of each axis in the controller's degrees at the robot's pose, the
        others kept (FANUC: the J3 range moves with J2)."""
        return self.ctl.jogger.axes.ranges_deg(self.ctl.q)

    @property
    def config(self):
        return self.ctl.robot.config_flags(self.ctl.q)

    @property
    def ext_display(self) -> tuple[float, ...]:
        """The external axes in mm (sliding) and degrees (turning)."""
        return tuple(a.to_display(float(v)) for a, v in zip(self.ctl.external_axes, self.ctl.ext))

    def readout(self) -> Readout:
        ctl = self.ctl
        readout = Readout.of(self.tcp_in(ctl.base), self.axes_deg, self.config, ctl.base, ctl.tool)
        if not ctl.external_axes:
            return readout
        from dataclasses import replace

        return replace(readout, ext=self.ext_display, ext_names=tuple(a.name for a in ctl.external_axes),
                       ext_units=tuple(a.unit for a in ctl.external_axes))
