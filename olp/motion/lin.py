"""LIN: the TCP on the straight line from the start to the target (lecture 10.3.2).

Position and orientation share the path fraction u, so they finish together (the lecture's
t_e = max(t_ep, t_ew) falls out of timing both under their own limits). Orientation: 'slerp'
from the start to the target orientation, 'constant' (the start orientation; the target's is
ignored, as KUKA's #CONSTANT does) or 'joint' (the wrist axes move linearly, the position follows
the line).
"""

from __future__ import annotations

import numpy as np

from olp.motion.base import CartesianPath, MoveGenerator, MoveRequest, Orientation


class LinePath(CartesianPath):
    def __init__(self, start: np.ndarray, end: np.ndarray, mode: str = "slerp") -> None:
        self.mode = mode
        self.p0, self.p1 = start[:3, 3].copy(), end[:3, 3].copy()
        self.length = float(np.linalg.norm(self.p1 - self.p0))
        self.orientation = Orientation(mode, start[:3, :3], end[:3, :3])
        self.angle = self.orientation.angle

    def positions(self, u) -> np.ndarray:
        u = np.atleast_1d(np.asarray(u, dtype=float))
        return self.p0 + u[:, None] * (self.p1 - self.p0)

    def rotations(self, u) -> np.ndarray:
        return self.orientation(u)


class LinGenerator(MoveGenerator):
    def geometry(self, request: MoveRequest) -> LinePath:
        path = LinePath(self.start_pose(request), request.targets[0].tcp, request.instruction.orientation)
        self.check_length(path)
        return path
