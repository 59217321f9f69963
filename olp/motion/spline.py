"""SPLINE: a smooth TCP path from the start through the targets (lecture 10.3.4-10.3.7).

The curve is the C2 cubic spline ('natural' or 'clamped') or the Bezier spline with the
supporting-point factor tau (`olp.motion.curves`), reparametrised by arc length so u is the
fraction of the path. Orientation passes through the targets' orientations on a C2 rotation
spline ('slerp': scipy's RotationSpline, as `olp.motion.curves.RotationCurve` builds it faster),
stays at the start orientation ('constant') or follows the wrist axes ('joint').
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from olp.motion.base import ZERO_LENGTH, CartesianPath, MoveGenerator, MovePath, MoveRequest
from olp.motion.curves import BezierCurve, CubicCurve, RotationCurve, arc_length_table
from olp.motion.errors import ZeroLengthMove


class SplinePath(CartesianPath):
    def __init__(self, poses: np.ndarray, mode: str = "slerp", kind: str = "natural", tau: float = 1.0) -> None:
        self.mode = mode
        points = poses[:, :3, 3]
        self.curve = BezierCurve(points, tau) if kind == "bezier" else CubicCurve(points, kind)
        self._t, self._s = arc_length_table(self.curve)
        self.length = float(self._s[-1])
        chords = np.diff(self.curve(self._t), axis=0)
        chords = chords[np.linalg.norm(chords, axis=1) > 0]
        unit = chords / np.linalg.norm(chords, axis=1, keepdims=True)
        self.turning = float(np.sum(np.arccos(np.clip(np.sum(unit[1:] * unit[:-1], axis=1), -1.0, 1.0))))
        nodes = np.interp(self.curve.node_params, self._t, self._s) / self.length
        self.node_fractions = nodes
        self.r_start = poses[0, :3, :3]
        self.angle, self._rotations = 0.0, None
        if mode != "constant":
            self._rotations = RotationCurve(nodes, Rotation.from_matrix(poses[:, :3, :3]))
            self.angle = float(np.sum(self._rotations.steps.magnitude()))

    def positions(self, u) -> np.ndarray:
        u = np.clip(np.atleast_1d(np.asarray(u, dtype=float)), 0.0, 1.0)
        return self.curve(np.interp(u * self.length, self._s, self._t))

    def rotations(self, u) -> np.ndarray:
        u = np.clip(np.atleast_1d(np.asarray(u, dtype=float)), 0.0, 1.0)
        if self._rotations is None:
            return np.broadcast_to(self.r_start, (len(u), 3, 3)).copy()
        return self._rotations(u)


class SplineGenerator(MoveGenerator):
    def geometry(self, request: MoveRequest) -> SplinePath:
        poses = np.stack([self.start_pose(request)] + [t.tcp for t in request.targets])
        gaps = np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1)
        if np.any(gaps < ZERO_LENGTH):
            k = int(np.flatnonzero(gaps < ZERO_LENGTH)[0])
            where = "the start and point 1" if k == 0 else f"points {k} and {k + 1}"
            raise ZeroLengthMove(f"{where} of the spline coincide", hint="delete the repeated point")
        opts = self.options
        return SplinePath(poses, request.instruction.orientation, opts.spline, opts.bezier_tau)

    def sample(self, request: MoveRequest, path: SplinePath) -> MovePath:
        move = super().sample(request, path)
        move.at_targets = tuple(self.joints_at(request, move, float(u)) for u in path.node_fractions[1:-1])
        return move
