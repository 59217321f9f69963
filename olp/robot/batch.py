"""Kinematics over many joint vectors at once: joint frames, flange poses, TCP Jacobians,
singularity measures -- the one home of batched kinematics (planning, checks, sweeps, jogging).

`Robot` answers one joint vector at a time; following a path, checking a trajectory or
monitoring a jog needs the same for a few hundred samples without a Python loop per sample.
The measures mirror `Robot.singularity`. Two walks down the chain: `joint_frames` (Rodrigues
with the fixed rotation folded in; origins, axes, flange) and `moving_frames` (the frame each
joint moves, for the collision sweep's bounds).
"""

from __future__ import annotations

import math

import numpy as np

from olp.robot import native


class _Prepared:
    """The chain's constant parts folded for fast batches: joint i turns by
    F_i R_i(q) = A0 + sin(q) A1 + (1 - cos(q)) A2 (Rodrigues with the fixed rotation in front)."""

    def __init__(self, chain) -> None:
        self.chain = chain
        self.steps = []
        for joint, fixed in zip(chain.joints, chain.fixed):
            f = fixed[:3, :3]
            x, y, z = joint.axis
            k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
            self.steps.append((fixed[:3, 3].copy(), f @ joint.axis, joint.type == "prismatic", f, f @ k, f @ k @ k))
        self.end_rot, self.end_pos = chain.end[:3, :3].copy(), chain.end[:3, 3].copy()
        # the three Rodrigues terms stacked: F_i R_i(q) = (1, sin q, 1 - cos q) @ stacked, as 3x3
        self.stacked = [np.stack([a0, a1, a2]).reshape(3, 9) for _, _, _, a0, a1, a2 in self.steps]
        self.revolute = np.array([j.type != "prismatic" for j in chain.joints])
        self.all_revolute = bool(self.revolute.all())
        self.wrist = _wrist_terms(chain) if chain.dof >= 6 else None
        # the same, flat for the compiled walk (native.kernel.chain_frames): per joint offset, axis,
        # A0, A1, A2, prismatic; then the end rotation and position
        self.packed = np.concatenate(
            [np.concatenate([offset, axis, a0.ravel(), a1.ravel(), a2.ravel(), [float(prismatic)]])
             for offset, axis, prismatic, a0, a1, a2 in self.steps] + [self.end_rot.ravel(), self.end_pos])


_PREPARED: dict[int, _Prepared] = {}


def _prepared(chain) -> _Prepared:
    found = _PREPARED.get(id(chain))
    if found is None or found.chain is not chain:
        found = _PREPARED[id(chain)] = _Prepared(chain)
    return found


def joint_frames(chain, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint origins (N, n, 3), joint axes (N, n, 3) in the base frame and flange poses (N, 4, 4)."""
    q = np.asarray(q, dtype=float)
    prep = _prepared(chain)
    n_samples = q.shape[0]
    kernel = native.kernel
    if kernel is not None and q.ndim == 2 and q.shape[1] == chain.dof:  # the same walk, compiled
        origins = np.empty((n_samples, chain.dof, 3))
        axes = np.empty((n_samples, chain.dof, 3))
        flange = np.empty((n_samples, 4, 4))
        kernel.chain_frames(prep.packed, np.ascontiguousarray(q), origins, axes, flange)
        return origins, axes, flange
    return _joint_frames(prep, chain, q)


def _joint_frames(prep: _Prepared, chain, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """joint_frames in numpy: the reference of the compiled walk."""
    n_samples = q.shape[0]
    # every joint's own turn F_i R_i(q) for all samples at once: (1, sin, 1 - cos) @ (A0, A1, A2)
    coef = np.stack([np.ones_like(q), np.sin(q), 1.0 - np.cos(q)], axis=2)  # (N, n, 3)
    rot, pos = None, np.zeros((n_samples, 3))
    origins = np.empty((n_samples, chain.dof, 3))
    axes = np.empty((n_samples, chain.dof, 3))
    for i, (offset, axis, prismatic, a0, _, _) in enumerate(prep.steps):
        local = np.broadcast_to(a0, (n_samples, 3, 3)) if prismatic else (coef[:, i] @ prep.stacked[i]).reshape(
            n_samples, 3, 3)
        if rot is None:  # the first joint: the base frame so far
            pos = pos + offset
            axes[:, i] = axis
            rot = local.copy()
        else:
            pos = pos + rot @ offset
            axes[:, i] = rot @ axis
            rot = rot @ local
        origins[:, i] = pos
        if prismatic:
            pos = pos + axes[:, i] * q[:, i : i + 1]
    flange = np.zeros((n_samples, 4, 4))
    flange[:, :3, :3] = rot @ prep.end_rot
    flange[:, :3, 3] = pos + rot @ prep.end_pos
    flange[:, 3, 3] = 1.0
    return origins, axes, flange


def tcp_jacobian_one(chain, q: np.ndarray, tool: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """TCP pose (4, 4) and Jacobian (6, n) for one joint vector: `tcp_jacobian` without the batch
    overhead, for sequential solves along a path."""
    prep = _prepared(chain)
    n = chain.dof
    kernel = native.kernel
    if kernel is not None and n <= 16:  # the same numbers, compiled
        tcp, jac = np.empty((4, 4)), np.empty((6, n))
        kernel.tcp_jacobian_one(prep.packed, np.ascontiguousarray(q, dtype=float),
                                np.ascontiguousarray(tool, dtype=float), tcp, jac)
        return tcp, jac
    rot, pos = np.eye(3), np.zeros(3)
    origins, axes = np.empty((n, 3)), np.empty((n, 3))
    for i, (offset, axis, prismatic, a0, a1, a2) in enumerate(prep.steps):
        pos = pos + rot @ offset
        origins[i] = pos
        axes[i] = rot @ axis
        if prismatic:
            rot = rot @ a0
            pos = pos + axes[i] * q[i]
        else:
            rot = rot @ (a0 + math.sin(q[i]) * a1 + (1.0 - math.cos(q[i])) * a2)
    flange = np.eye(4)
    flange[:3, :3] = rot @ prep.end_rot
    flange[:3, 3] = pos + rot @ prep.end_pos
    tcp = flange @ tool
    d = tcp[:3, 3] - origins
    jac = np.empty((6, n))
    jac[0] = axes[:, 1] * d[:, 2] - axes[:, 2] * d[:, 1]  # axis x (TCP - origin), rows v then w
    jac[1] = axes[:, 2] * d[:, 0] - axes[:, 0] * d[:, 2]
    jac[2] = axes[:, 0] * d[:, 1] - axes[:, 1] * d[:, 0]
    jac[3:] = axes.T
    if not prep.all_revolute:
        prismatic = ~prep.revolute
        jac[:3, prismatic] = axes[prismatic].T
        jac[3:, prismatic] = 0.0
    return tcp, jac


def flange_jacobian(chain, q) -> np.ndarray:
    """Geometric Jacobian (6, n) of the flange for one joint vector (rows v, w)."""
    return tcp_jacobian_one(chain, np.asarray(q, dtype=float), _EYE)[1]


_EYE = np.eye(4)


def flange_poses(chain, q: np.ndarray) -> np.ndarray:
    """Flange poses (N, 4, 4) for joints (N, n); the same as Robot.fk_batch, faster for paths."""
    return joint_frames(chain, np.atleast_2d(q))[2]


def _cross(a, b):
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def tcp_jacobian(chain, q: np.ndarray, tool: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """TCP poses (N, 4, 4) and geometric Jacobians (N, 6, n) of the TCP point (rows v, w)."""
    origins, axes, flange = joint_frames(chain, q)
    kernel = native.kernel
    if kernel is not None:  # the same numbers, compiled; the Jacobian laid out as numpy's below
        tcp, jac = np.empty((len(flange), 4, 4)), np.empty((len(flange), chain.dof, 6))
        kernel.tcp_jacobian(_prepared(chain).packed, np.ascontiguousarray(tool, dtype=float), origins, axes, flange,
                            tcp, jac)
        return tcp, jac.transpose(0, 2, 1)
    tcp = flange @ tool
    revolute = _prepared(chain).revolute
    linear = np.where(revolute[None, :, None], _cross(axes, tcp[:, None, :3, 3] - origins), axes)
    angular = axes * revolute[None, :, None]
    return tcp, np.concatenate([linear, angular], axis=2).transpose(0, 2, 1)


def wrist_angle(robot, q: np.ndarray) -> np.ndarray:
    """Angle between axes 4 and 6 folded to [0, pi/2] (0 = wrist singular), for (N, n) joints.

    It depends on q5 alone: axis 4 is the rotation axis of q4, so a4 . a6 = e4^T F5 R5(q5) F6 e6.
    """
    chain = robot.chain
    if chain.dof < 6:
        return np.full(len(q), np.inf)
    cos_part, sin_part, rest = _prepared(chain).wrist
    c, s = np.cos(q[:, 4]), np.sin(q[:, 4])
    dot = cos_part * c + sin_part * s + rest * (1 - c)
    return np.arccos(np.clip(np.abs(dot), 0.0, 1.0))


def _wrist_terms(chain) -> tuple[float, float, float]:
    """wrist_angle's constants: a4 . a6 = A cos q5 + B sin q5 + C (1 - cos q5)."""
    e4 = chain.joints[3].axis @ chain.fixed[4][:3, :3]  # row vector e4^T F5
    b = chain.fixed[5][:3, :3] @ chain.joints[5].axis
    k = chain.joints[4].axis
    # Rodrigues: R5 b = b c + (k x b) s + k (k . b)(1 - c)
    return e4 @ b, e4 @ np.cross(k, b), (e4 @ k) * (k @ b)


def singularity_measures(robot, q: np.ndarray) -> dict[str, np.ndarray]:
    """wrist (rad), shoulder (m), elbow (rad) for (N, n) joints, as `Robot.singularity` defines them."""
    q = np.asarray(q, dtype=float)
    origins, axes, flange = joint_frames(robot.chain, q)
    if robot.opw is not None:
        centre = flange[:, :3, 3] + flange[:, :3, :3] @ robot.opw.wrist_in_flange
    else:  # as Robot.singularity: the origin of joint 5 stands in for the wrist centre
        centre = origins[:, 4] if robot.dof >= 5 else flange[:, :3, 3]
    d1 = axes[:, 0] / np.linalg.norm(axes[:, 0], axis=1, keepdims=True)
    off = centre - origins[:, 0]
    shoulder = np.linalg.norm(off - np.sum(off * d1, axis=1, keepdims=True) * d1, axis=1)
    if robot.opw is not None:
        v = -robot.opw.s3 * q[:, 2] - robot.opw.elbow_stretched
        elbow = np.abs(np.remainder(v + np.pi, 2 * np.pi) - np.pi)
        elbow = np.minimum(elbow, np.pi - elbow)
    else:
        upper = origins[:, 2] - origins[:, 1]
        fore = centre - origins[:, 2]
        cos = np.sum(upper * fore, axis=1) / (np.linalg.norm(upper, axis=1) * np.linalg.norm(fore, axis=1))
        elbow = np.arccos(np.clip(np.abs(cos), 0.0, 1.0))
    return {"wrist": wrist_angle(robot, q), "shoulder": shoulder, "elbow": elbow}


def path_check(robot, q: np.ndarray, max_step: float):
    """`singularity_measures` of joints q (N, dof) as columns (N, 3: wrist, shoulder, elbow) and the first sample whose largest step from the
    one before exceeds `max_step` and the first beyond a joint limit by more than 1e-9 (-1: none), in
    one compiled call after the chain walk (native.kernel.path_check: the same formulas, the measures
    within an ulp or two of numpy's); None where the kernel is not there (or takes no such q)."""
    kernel = native.kernel
    q = np.asarray(q, dtype=float)
    if kernel is None or q.ndim != 2 or q.shape[1] != robot.dof or robot.dof < 3 or not len(q):
        return None
    origins, axes, flange = joint_frames(robot.chain, q)
    measures = np.empty((len(q), 3))
    jump, limit = kernel.path_check(np.ascontiguousarray(q), origins, axes, flange, _check_params(robot, max_step),
                                    np.ascontiguousarray(robot.lower, dtype=float),
                                    np.ascontiguousarray(robot.upper, dtype=float), measures)
    return measures, jump, limit


def _check_params(robot, max_step: float) -> np.ndarray:
    """path_check's constants: max_step, OPW or not, the wrist centre in the flange, s3, the
    stretched elbow's angle, the wrist angle's three constants."""
    opw = robot.opw
    wrist = _prepared(robot.chain).wrist or (math.nan,) * 3
    arm = (1.0, *opw.wrist_in_flange, opw.s3, opw.elbow_stretched) if opw is not None else (0.0,) * 6
    return np.array([max_step, *arm, *wrist], dtype=float)


def segment_frames(chain, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotations (N, dof, 3, 3) and origins (N, dof, 3) of the frame each joint moves (after its
    motion), in the robot base frame, for joints q (N, dof)."""
    rotations, origins = moving_frames(chain, q)
    return np.stack(rotations, axis=1), np.stack(origins, axis=1)


def moving_frames(chain, q: np.ndarray) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """`segment_frames` as one array per joint: rotations (N, 3, 3), origins (N, 3)."""
    n = q.shape[0]
    rot = np.broadcast_to(np.eye(3), (n, 3, 3))
    pos = np.zeros((n, 3))
    rotations, origins = [], []
    for i, (joint, fixed) in enumerate(zip(chain.joints, chain.fixed)):
        pos = pos + times(rot, fixed[:3, 3])
        rot = times(rot, fixed[:3, :3])
        if joint.type == "prismatic":
            pos = pos + times(rot, joint.axis) * q[:, i:i + 1]
        else:
            rot = turned(rot, joint.axis / np.linalg.norm(joint.axis), q[:, i])
        rotations.append(rot)
        origins.append(pos)
    return rotations, origins


def times(rotations: np.ndarray, other: np.ndarray) -> np.ndarray:
    """rotations (N, 3, 3) @ one matrix (3, 3) or vector (3,), as one product (not N small ones)."""
    n = len(rotations)
    out = np.reshape(rotations, (3 * n, 3)) @ other
    return out.reshape((n, 3, 3) if other.ndim == 2 else (n, 3))


def turned(rotations: np.ndarray, axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """rotations (N, 3, 3) @ axis_rotation(axis, angles): Rodrigues with two products in all."""
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    return rotations + s * times(rotations, k) + (1.0 - c) * times(rotations, k @ k)
