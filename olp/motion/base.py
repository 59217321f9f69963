"""What every motion generator shares: the request, the planned path, and validate -> plan -> sample.

A generator turns one move (a `MoveRequest`: the instruction, the joints it starts from, its
targets resolved to TCP poses in the robot base frame) into a `MovePath`: samples along the
path by arc length, each with joints, TCP pose and path fraction u in [0, 1]. Timing comes later
(`olp.motion.timing`), after neighbouring paths are blended (`olp.motion.blending`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PPoly

from olp.geometry import flange_of, matrix_to_quat
from olp.motion.curves import joined_spline
from olp.issues import Issue
from olp.motion.errors import ConfigurationChange, NoIkSolution, ZeroLengthMove
from olp.motion.options import MotionOptions
from olp.motion.resolve import ResolvedTarget
from olp.motion.tracking import follow_path
from olp.robot.batch import flange_poses, tcp_jacobian_one

MIN_SAMPLES = 4
MAX_SAMPLES = 20000
ZERO_LENGTH = 1e-7  # m or rad: less than this is no motion


@dataclass(frozen=True)
class MoveRequest:
    instruction: object
    index: int
    q_start: np.ndarray
    tool: np.ndarray  # flange -> TCP, 4x4
    targets: tuple[ResolvedTarget, ...]  # (ResolvedTarget lives in olp.motion.resolve)


@dataclass(frozen=True)
class MoveLimits:
    """Speed limits of one move before the override: TCP speed (m/s), TCP path acceleration
    (m/s^2), TCP rotation speed (rad/s) and fractions of the axes' velocity and acceleration."""

    tcp_speed: float = math.inf
    tcp_acceleration: float = math.inf
    orientation_speed: float = math.inf
    joint_velocity: float = 1.0
    joint_acceleration: float = 1.0


@dataclass
class MovePath:
    """One move solved in space: samples at path fractions u (N,) with joints q (N, n) and TCP poses
    (N, 4, 4) in the robot base frame. `kind` is 'joint' (PTP: a straight line in joint space) or
    'cartesian' (the TCP follows `geometry`)."""

    index: int
    instruction: object
    kind: str
    u: np.ndarray
    q: np.ndarray
    tcp: np.ndarray
    tool: np.ndarray
    limits: MoveLimits
    geometry: object = None
    warnings: list = field(default_factory=list)
    _spline: PPoly | None = field(default=None, repr=False)
    at_targets: tuple[np.ndarray, ...] = ()  # joints where the path passes each target before the last

    @property
    def q_end(self) -> np.ndarray:
        return self.q[-1]

    @property
    def slot_joints(self) -> tuple[np.ndarray, ...]:
        """The joints at each of the move's targets, in slot order (the last: where it ends)."""
        return (*self.at_targets, self.q_end)

    @property
    def corner(self) -> np.ndarray:
        """The programmed end point of the TCP."""
        return self.tcp[-1, :3, 3]

    @property
    def blends_in_space(self) -> bool:
        """Blends with a Cartesian neighbour are made in space when the orientation is known."""
        return self.kind == "cartesian" and getattr(self.geometry, "mode", "joint") != "joint"

    def q_at(self, u) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        if self.kind == "joint":
            return self.q[0] + u[..., None] * (self.q[-1] - self.q[0])
        if self._spline is None:
            self._spline = joined_spline(self.u, self.q, {})
        return self._spline(u)

    def tangent_at(self, u: float, robot) -> np.ndarray:
        """Unit direction of the joint path at u (the slope over joint-space arc length).

        Exact for Cartesian moves: dq/du solves J(q) dq/du = dX/du, the path's own rate of
        position and rotation (a slope read off the samples would bend the ends of the timed path).
        """
        if self.kind == "joint":
            d = self.q[-1] - self.q[0]
        else:
            d = self._joint_rate(float(u), robot)
        return d / np.linalg.norm(d)

    def _joint_rate(self, u: float, robot) -> np.ndarray:
        # at the ends the samples themselves (the spline through them passes them; no spline needed)
        q = self.q[0] if u == 0.0 else self.q[-1] if u == 1.0 else self.q_at(np.array([u]))[0]
        _, jac = tcp_jacobian_one(robot.chain, q, self.tool)
        h = 1e-6
        lo, hi = max(u - h, 0.0), min(u + h, 1.0)
        ends = self.geometry.matrices(np.array([lo, hi]))
        dp = (ends[1, :3, 3] - ends[0, :3, 3]) / (hi - lo)
        if self.geometry.mode == "joint":  # wrist axes linear in u, the arm follows the position
            dw = self.q[-1, 3:] - self.q[0, 3:]
            dq_arm = _lstsq(jac[:3, :3], dp - jac[:3, 3:] @ dw)
            return np.concatenate([dq_arm, dw])
        rel = ends[1, :3, :3] @ ends[0, :3, :3].T
        w = 0.5 * np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]]) / (hi - lo)
        return _lstsq(jac, np.concatenate([dp, w]))

    def position_at(self, u, robot) -> np.ndarray:
        """TCP positions (N, 3) at fractions u: the exact path for Cartesian moves."""
        if self.kind == "cartesian":
            return self.geometry.positions(u)
        return (flange_poses(robot.chain, self.q_at(u)) @ self.tool)[:, :3, 3]


def _lstsq(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.linalg.lstsq(a, b, rcond=None)[0] for a matrix and a vector: the LAPACK call it makes
    (numpy's gufunc, the same numbers) without its wrapper, which costs as much again; its own
    path where the numbers are not finite (it raises or warns as it does)."""
    if _LSTSQ is not None and np.isfinite(a).all() and np.isfinite(b).all():
        rcond = _EPS * max(a.shape)
        x = _LSTSQ(a, b[:, None], rcond, signature="ddd->ddid")[0][:, 0]
        if np.isfinite(x).all():
            return x
    return np.linalg.lstsq(a, b, rcond=None)[0]


_LSTSQ = getattr(getattr(np.linalg, "_umath_linalg", None), "lstsq", None)
_EPS = float(np.finfo(float).eps)


class CartesianPath:
    """A TCP path parametrised by the fraction u of its arc length; orientation by `mode`:
    'slerp' (start to target, finishing with the position), 'constant' (the start orientation;
    for arcs, constant relative to the path) or 'joint' (set by the wrist axes, not here)."""

    mode = "slerp"
    length = 0.0  # m
    angle = 0.0  # rad, total rotation
    turning = 0.0  # rad the path direction turns (arcs, splines): small arcs need samples too

    def positions(self, u) -> np.ndarray:
        raise NotImplementedError

    def rotations(self, u) -> np.ndarray:
        raise NotImplementedError

    def matrices(self, u) -> np.ndarray:
        u = np.atleast_1d(np.asarray(u, dtype=float))
        out = np.zeros((len(u), 4, 4))
        out[:, :3, :3] = self.rotations(u)
        out[:, :3, 3] = self.positions(u)
        out[:, 3, 3] = 1.0
        return out

    def sample_fractions(self, options: MotionOptions) -> np.ndarray:
        n = max(self.length / options.position_step, max(self.angle, self.turning) / options.angle_step)
        n = int(min(max(math.ceil(n) + 1, MIN_SAMPLES), MAX_SAMPLES))
        return np.linspace(0.0, 1.0, n)


class Orientation:
    """Orientation along a path from R_start to R_end; 'constant' may turn about an axis with the
    path (arcs: constant relative to the path)."""

    def __init__(self, mode: str, r_start, r_end, turn_axis=None, turn_angle: float = 0.0) -> None:
        self.mode = mode
        self.r_start, self.r_end = np.asarray(r_start, float), np.asarray(r_end, float)
        self.turn_axis, self.turn_angle = turn_axis, turn_angle
        if mode == "constant":
            self.angle = abs(turn_angle)
        else:
            rel = self.r_start.T @ self.r_end
            self.angle = float(np.arccos(np.clip((np.trace(rel) - 1) / 2, -1.0, 1.0)))
        self._rodrigues = self._fold()

    def _fold(self):
        """R(u) = A + sin(u t) B + (1 - cos(u t)) C with constant A, B, C, t (Rodrigues about a
        fixed axis): the slerp (about the relative rotation's axis, in the start frame) or the
        turn (about the world axis), without quaternions per call. None: a constant orientation."""
        if self.mode == "constant":
            if self.turn_axis is None or self.turn_angle == 0.0:
                return None
            axis, total, before = np.asarray(self.turn_axis, float), float(self.turn_angle), False
        else:  # the relative quaternion as quat_slerp takes it: shortest path, angle 2 h <= pi
            # (the quaternion of r_start^T r_end is conj(q_start) q_end: one conversion, not two)
            rel = matrix_to_quat(self.r_start.T @ self.r_end)
            v = rel[1:]
            half = math.atan2(float(np.linalg.norm(v)), float(rel[0]))
            if half < 1e-12:
                return None
            axis, total, before = v, 2.0 * half, True
        x, y, z = axis / np.linalg.norm(axis)
        k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
        r = self.r_start
        if before:  # r_start @ R_axis(angle)
            return r, r @ k, r @ k @ k, total
        return r, k @ r, k @ k @ r, total

    def __call__(self, u) -> np.ndarray:
        u = np.atleast_1d(np.asarray(u, dtype=float))
        if self._rodrigues is None:
            return np.broadcast_to(self.r_start, (len(u), 3, 3)).copy()
        a, b, c, total = self._rodrigues
        angle = u * total
        return a + np.sin(angle)[:, None, None] * b + (1.0 - np.cos(angle))[:, None, None] * c


class MoveGenerator:
    """validate -> geometry -> sample. Subclasses override what differs; Cartesian moves share
    `sample` (IK along the path)."""

    kind = "cartesian"

    def __init__(self, robot, options: MotionOptions | None = None) -> None:
        self.robot = robot
        self.options = options or MotionOptions()

    def plan(self, request: MoveRequest) -> MovePath:
        self.validate(request)
        geometry = self.geometry(request)
        return self.sample(request, geometry)

    def validate(self, request: MoveRequest) -> None:
        if request.q_start.shape != (self.robot.dof,):
            raise ValueError(f"start joints need {self.robot.dof} values, got {request.q_start.shape}")

    def geometry(self, request: MoveRequest) -> CartesianPath:
        raise NotImplementedError

    def limits(self, request: MoveRequest) -> MoveLimits:
        ins = request.instruction
        acc = ins.acceleration if ins.acceleration is not None else self.options.path_acceleration
        return MoveLimits(ins.speed, acc, self.options.orientation_speed)

    def start_pose(self, request: MoveRequest) -> np.ndarray:
        return flange_poses(self.robot.chain, request.q_start[None])[0] @ request.tool  # (the batch FK: quicker)

    def check_length(self, path: CartesianPath) -> None:
        if path.length < ZERO_LENGTH and path.angle < ZERO_LENGTH:
            raise ZeroLengthMove("the move ends where it starts", hint="delete it or teach a different point")

    def sample(self, request: MoveRequest, path: CartesianPath) -> MovePath:
        u = path.sample_fractions(self.options)
        tcp = path.matrices(u)
        wrist = None
        if path.mode == "joint":
            q_end = self.end_joints(request, tcp[-1])
            wrist = request.q_start[3:] + u[:, None] * (q_end[3:] - request.q_start[3:])
        q = follow_path(self.robot, tcp, request.tool, request.q_start, u, wrist=wrist,
                        checks=self.options.checks)
        if wrist is not None:
            if np.max(np.abs(q[-1] - q_end)) > 1e-6:
                raise ConfigurationChange("with joint-interpolated orientation the arm arrives in another "
                                          "configuration", fraction=1.0, hint="use slerp orientation or PTP")
            tcp = flange_poses(self.robot.chain, q) @ request.tool
        return MovePath(request.index, request.instruction, "cartesian", u, q, tcp, request.tool,
                        self.limits(request), path, self.check_configuration(request, q[-1]))

    def check_configuration(self, request: MoveRequest, q_end: np.ndarray) -> list[Issue]:
        """A Cartesian move keeps its configuration; a controller ignores the target's (KUKA S/T on
        LIN and CIRC), so a target taught in another one is a warning: it arrives differently."""
        target = request.targets[-1]
        if getattr(request.instruction, "angle", None) is not None:
            return []  # a CIRC with a circle angle does not end at its target
        if target.flags is not None and not self.robot.matches(q_end, target.flags):
            got = self.robot.config_flags(q_end)
            have = got.kuka if type(target.flags).__name__ == "KukaStatusTurn" else f"cf {got.abb}"
            message = (f"the target was taught with {target.flags}; the move keeps its configuration and "
                       f"arrives with {have} (use PTP to change it)")
            return [Issue("warning", "configuration_differs", message, request.index,
                          source=getattr(request.instruction, "source", None))]
        want = target.branch if target.branch is not None else (
            self.robot.branch(target.joints) if target.joints is not None else None)
        if want is None:
            return []
        got = self.robot.branch(q_end)
        if got == want:
            return []
        message = (f"the target was taught in configuration {want.shoulder}/{want.elbow}/{want.wrist}; the move "
                   f"keeps {got.shoulder}/{got.elbow}/{got.wrist} and arrives there (use PTP to change it)")
        return [Issue("warning", "configuration_differs", message, request.index,
                      source=getattr(request.instruction, "source", None))]

    def joints_at(self, request: MoveRequest, move: MovePath, u: float) -> np.ndarray:
        """The joints where the path is at fraction `u` (outside [0, 1]: where the path's geometry
        continues): the path pose solved on the configuration of the nearest sample, nearest to
        the joints interpolated there (with joint-interpolated orientation, those joints)."""
        guess = move.q_at(np.array([min(max(u, 0.0), 1.0)]))[0]
        if move.geometry.mode == "joint":
            return guess
        robot = self.robot
        flange = flange_of(move.geometry.matrices(np.array([u]))[0], request.tool)
        result = robot.ik(flange, near=guess, branch=robot.branch(guess) if robot.closed_form else None)
        return result.best if result else guess

    def end_joints(self, request: MoveRequest, tcp_end: np.ndarray) -> np.ndarray:
        """Joints at the end pose on the start's configuration (for joint-interpolated orientation)."""
        robot = self.robot
        flange = flange_of(tcp_end, request.tool)
        # closed-form arms: the start's branch; numeric IK walks from the start to the nearest one
        branch = robot.branch(request.q_start) if robot.closed_form else None
        result = robot.ik(flange, near=request.q_start, branch=branch)
        if not result:
            raise NoIkSolution(f"the end pose cannot be reached in the start configuration ({result.reason})",
                               fraction=1.0)
        return result.best
