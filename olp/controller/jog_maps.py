"""What a jog moves in: the jog frame's 6-vector, the controller's axis values and a single axis's
turn, each mapped to flange poses or joints in the robot base (used by olp.controller.jog)."""

from __future__ import annotations

import math

import numpy as np

from olp.geometry import tool_inverse


class CartesianMap:
    """s (6,) in the jog frame -> flange pose in the robot base -> joints."""

    def __init__(self, robot, base: np.ndarray, tool: np.ndarray, q0, frame_rotation: np.ndarray) -> None:
        self.robot = robot
        self.base_inv = np.linalg.inv(base)
        self.tool_inv = tool_inverse(np.asarray(tool, dtype=float))  # flange = TCP @ tool^-1 (olp.geometry)
        self.tcp0 = base @ robot.fk_matrix(q0) @ tool
        self.frame = np.asarray(frame_rotation, dtype=float)
        self.revolute = np.array([j.type != "prismatic" for j in robot.chain.joints])
        self.last_flange: np.ndarray | None = None  # the flange pose of the last joints() found
        # flange(s) = base^-1 @ TCP(s) @ tool^-1 with TCP(s) = [F R(s) F^T R0, p0 + F s_xyz]: its
        # constant factors once, so a step costs R(s) and three 3x3 products
        rb, pb = self.base_inv[:3, :3], self.base_inv[:3, 3]
        rt, pt = self.tool_inv[:3, :3], self.tool_inv[:3, 3]
        ft_r0 = self.frame.T @ self.tcp0[:3, :3]
        self._a = rb @ self.frame  # base^-1 rotation into the jog frame
        self._b = ft_r0 @ rt
        self._c = ft_r0 @ pt
        self._d = rb @ self.tcp0[:3, 3] + pb

    def flange(self, s) -> np.ndarray:
        s = np.asarray(s, dtype=float)
        turn = _rotation(s[3:])
        flange = np.empty((4, 4))
        flange[:3, :3] = self._a @ turn @ self._b
        flange[:3, 3] = self._a @ (turn @ self._c + s[:3]) + self._d
        flange[3] = (0.0, 0.0, 0.0, 1.0)
        return flange

    def joints(self, s, near) -> np.ndarray | None:
        """The IK solution nearest `near`, whole turns unwrapped towards it (limits are the
        guard's business, so a solution just past a limit is still found and refused there)."""
        near = np.asarray(near, dtype=float)
        flange = self.flange(s)
        if self.robot.closed_form:  # the closed form alone: no branch labels, no sorting
            solutions = self.robot.ik_closed_form(flange, near)
        else:
            solutions = list(self.robot.ik(flange, near=near, within_limits=False).solutions)
        if not solutions:
            return None
        self.last_flange = flange
        q = np.array(solutions, dtype=float)  # (k, dof), all candidates at once
        q = np.where(self.revolute, q + 2 * np.pi * np.round((near - q) / (2 * np.pi)), q)
        d = np.sum((q - near) ** 2, axis=1)
        return q[int(np.argmin(d))]  # the first of equals, as a loop with `<` takes it


class AxisMap:
    """The robot's axes as its controller counts them: p (rad) = sign * q + offset, plus the
    axis couplings of robot.toml (FANUC: J3 against the horizon = URDF J3 - URDF J2). Column k
    of `matrix` is how the URDF joints move per radian of controller axis k with the other
    controller axes kept: jogging FANUC's J2 alone moves URDF J3 as well, so that the
    controller's J3 stays."""

    def __init__(self, robot) -> None:
        self.robot = robot
        n = robot.dof
        zero = robot.from_controller_deg(np.zeros(n))
        self.matrix = np.stack([robot.from_controller_deg(np.degrees(np.eye(n)[k])) - zero for k in range(n)], axis=1)

    def coupled(self, key: int) -> bool:
        """Does controller axis `key` move more than its own URDF joint?"""
        return int(np.count_nonzero(np.abs(self.matrix[:, key]) > 1e-12)) > 1

    def values(self, q) -> np.ndarray:
        return np.radians(self.robot.to_controller_deg(q))

    def joints(self, p) -> np.ndarray:
        return self.robot.from_controller_deg(np.degrees(np.asarray(p, dtype=float)))

    def limits(self, per_joint) -> np.ndarray:
        """Per-controller-axis limits (speed, acceleration, jerk) from per-joint ones: the
        tightest of the joints an axis moves, scaled by how much it moves them."""
        u = np.abs(self.matrix)
        ratio = np.where(u > 1e-12, np.asarray(per_joint, dtype=float)[:, None] / np.maximum(u, 1e-12), np.inf)
        return ratio.min(axis=0)

    def ranges_deg(self, q) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of each controller axis (deg) with the other controller axes kept, at q:
        the URDF limits seen through the couplings (FANUC's J3 range moves with J2)."""
        robot, q = self.robot, np.asarray(q, dtype=float)
        now = robot.to_controller_deg(q)
        lower, upper = np.empty(robot.dof), np.empty(robot.dof)
        for k in range(robot.dof):
            u = self.matrix[:, k]
            moved = np.abs(u) > 1e-12
            a = (robot.lower[moved] - q[moved]) / u[moved]
            b = (robot.upper[moved] - q[moved]) / u[moved]
            lower[k] = now[k] + math.degrees(float(np.max(np.minimum(a, b))))
            upper[k] = now[k] + math.degrees(float(np.min(np.maximum(a, b))))
        return lower, upper


class AxisTurn:
    """Flange poses of an axis jog without FK: turning axis k alone by d turns (or, prismatic,
    moves) everything beyond it about (along) that axis where it stands, so
    flange(q) = W(d) flange(q0) with W the turn about joint k's axis at q0, and q0's FK once.
    A coupled jog moves several joints (`keys`, FANUC's J2 with J3): the turns compose, the
    nearest the base outermost, flange(q) = W_a(d_a) W_b(d_b) flange(q0) for a < b, each
    about its joint's axis where it stands at q0."""

    def __init__(self, robot, q0: np.ndarray, key: int, keys=None) -> None:
        from olp.robot.batch import joint_frames

        origins, axes, flange = joint_frames(robot.chain, np.asarray(q0, dtype=float)[None])
        self.keys = tuple(sorted(int(k) for k in (keys if keys is not None else (key,))))
        self.key = key
        self.q0 = np.asarray(q0, dtype=float)[list(self.keys)]
        self.flange0 = flange[0]
        self.origins = [origins[0, k] for k in self.keys]
        self.axes = [axes[0, k] / np.linalg.norm(axes[0, k]) for k in self.keys]
        self.prismatic = [robot.chain.joints[k].type == "prismatic" for k in self.keys]

    def flange(self, q) -> np.ndarray:
        pose = self.flange0
        for k, q0, origin, axis, prismatic in reversed(list(zip(self.keys, self.q0, self.origins, self.axes,
                                                               self.prismatic))):
            d = float(q[k]) - float(q0)
            turn = np.eye(4)
            if prismatic:
                turn[:3, 3] = axis * d
            else:
                turn[:3, :3] = r = _rotation(axis * d)
                turn[:3, 3] = origin - r @ origin
            pose = turn @ pose
        return pose


def _rotation(rotvec) -> np.ndarray:
    """Rodrigues for one small rotation vector (faster than the general batched helper)."""
    x, y, z = (float(v) for v in rotvec)
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-15:
        return np.eye(3)
    x, y, z = x / angle, y / angle, z / angle
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array([[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
                     [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
                     [z * x * t - y * s, z * y * t + x * s, c + z * z * t]])
