"""Inverse kinematics along a Cartesian path: one joint vector per path sample, on one branch.

Each sample takes the solution nearest to the previous one. Arms with a closed form get all
eight branches of every sample at once (`Robot.ik_batch`) and keep the branch of the start;
the others (and the joint-interpolated orientation mode, which fixes the wrist axes) follow the
path by Newton steps: sequentially over coarse nodes, then all samples at once from the
interpolated nodes. Then the path is checked, and the earliest problem raises a typed error:
out of reach, a singularity (wrist, shoulder, elbow), a jump between neighbouring samples, a
change of configuration, a joint limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.geometry import flange_of
from olp.motion.errors import (
    ConfigurationChange,
    JointLimitViolated,
    MotionError,
    NoIkSolution,
    SingularityOnPath,
)
from olp.robot import native
from olp.robot.batch import path_check, singularity_measures, tcp_jacobian, tcp_jacobian_one

NEWTON_TOL = 1e-10  # m and rad: the accuracy the closed form gives, so both routes agree
NODE_STRIDE = 8  # samples between sequentially solved nodes (samples are a few mm apart)


@dataclass(frozen=True)
class PathChecks:
    """How close to a singularity a Cartesian path may come, and the largest joint step (rad)
    between neighbouring samples before it counts as a jump."""

    wrist: float = math.radians(1.0)
    shoulder: float = 0.01
    elbow: float = math.radians(1.0)
    max_step: float = 0.15


def _wrap(a):
    return np.remainder(a + np.pi, 2 * np.pi) - np.pi


def follow_path(robot, tcp, tool, q_start, u, *, wrist=None, checks: PathChecks = PathChecks()) -> np.ndarray:
    """Joint vectors (N, n) putting the TCP (tool: flange -> TCP, 4x4) on the poses `tcp` (N, 4, 4).

    `u` (N,) is the path fraction of each sample (for error messages). With `wrist` (N, n - 3)
    the last axes are prescribed and only the TCP position is followed.
    """
    tcp = np.asarray(tcp, dtype=float)
    q_start = np.asarray(q_start, dtype=float)
    if wrist is None and robot.closed_form:
        q, problems = _follow_closed_form(robot, flange_of(tcp, tool), q_start)
    else:
        q, problems = _follow_newton(robot, tcp, tool, q_start, wrist)
    problems += _check(robot, q, checks)
    if problems:
        index, _, error = min(problems, key=lambda p: (p[0], p[1]))
        error.fraction = float(u[index])
        error.details["sample"] = int(index)
        raise error
    return q


# -- closed form ------------------------------------------------------------------------------


def _follow_closed_form(robot, flange, q_start):
    sols, _ = robot.ik_batch(flange)  # (N, 8, n), wrapped; NaN where out of reach
    kernel = native.kernel
    if kernel is not None and sols.ndim == 3 and sols.shape[1] == 8 and 0 < len(sols) and sols.shape[2] < 8:
        q = np.empty((len(sols), sols.shape[2]))  # the same numbers, compiled (tests/motion/test_tracking_native.py)
        b, lost, flip = kernel.follow_track(np.ascontiguousarray(sols), np.ascontiguousarray(q_start, dtype=float), q)
        if b < 0:
            return _out_of_reach(flange, q_start)
        return q, _track_problems(robot, sols, q, q_start, b, lost, flip)
    return _track(robot, sols, q_start)


def _track(robot, sols, q_start):
    """The joints along the branch of the batch IK's answers `sols` nearest the start, and the
    problems: `follow_track` of the compiled kernel in numpy (its reference)."""
    reach = ~np.isnan(sols[..., 0])
    start = np.where(reach[0], np.linalg.norm(_wrap(sols[0] - q_start), axis=1), np.inf)
    if not np.isfinite(start).any():
        return _out_of_reach(sols, q_start)
    b = int(np.argmin(start))
    track = sols[:, b]
    lost = np.flatnonzero(~reach[:, b])
    lost = int(lost[0]) if lost.size else -1
    if lost >= 0:
        i = lost
        track = np.where(reach[:, b, None], track, np.nan)
        track[i:] = track[i - 1] if i > 0 else q_start
    steps = _wrap(np.diff(np.vstack([q_start, track]), axis=0))
    q = q_start + np.cumsum(steps, axis=0)
    # nearest solution to the previous sample on another branch: a configuration change
    prev = np.vstack([q_start, q[:-1]])
    dist = np.linalg.norm(_wrap(sols - prev[:, None]), axis=2)
    dist = np.where(reach, dist, np.inf)
    own = np.linalg.norm(q - prev, axis=1)
    other = np.delete(dist, b, axis=1).min(axis=1)
    flips = np.flatnonzero(other < own - 1e-9)
    return q, _track_problems(robot, sols, q, q_start, b, lost, int(flips[0]) if flips.size else -1)


def _out_of_reach(samples, q_start):
    return np.repeat(q_start[None], len(samples), 0), [(0, 0, NoIkSolution("the start pose is out of reach"))]


def _track_problems(robot, sols, q, q_start, b: int, lost: int, flip: int) -> list:
    """The problems of a track on branch b: the first sample off it (`lost`), the first where
    another branch is nearer the sample before (`flip`); -1 where there is none."""
    problems = []
    if lost >= 0:
        others = (~np.isnan(sols[lost, :, 0])).any()
        message = ("the path leaves the workspace of the start configuration" if others
                   else "the path leaves the robot's reach")
        problems.append((lost, 0, NoIkSolution(message, hint="move the points closer or use PTP")))
    if flip >= 0:
        i = flip
        prev = q[i - 1] if i > 0 else q_start
        dist = np.where(~np.isnan(sols[i, :, 0]), np.linalg.norm(_wrap(sols[i] - prev), axis=1), np.inf)
        b2 = int(np.argmin(dist))
        message = (f"the nearest solution changes configuration from {_describe(robot, q[i])} "
                   f"to {_describe(robot, sols[i, b2])}")
        problems.append((i, 3, ConfigurationChange(message, hint="a LIN or CIRC keeps its configuration; use PTP")))
    return problems


def _describe(robot, q) -> str:
    branch = robot.branch(q)
    return f"{branch.shoulder}/{branch.elbow}/{branch.wrist}"


# -- Newton -----------------------------------------------------------------------------------


def _newton(chain, target, tool, q, wrist, iterations, tol=NEWTON_TOL, check_last=True):
    """Damped Newton steps for all samples at once; returns q and which samples converged.

    With check_last=False the last step is not evaluated again (ok then says nothing): for
    seeds, which a later batch refines and checks anyway.
    """
    q = q.copy()
    free = chain.dof if wrist is None else 3
    ok = np.zeros(len(q), dtype=bool)
    for k in range(iterations + (1 if check_last else 0)):
        if wrist is not None:
            q[:, 3:] = wrist
        tcp, jac = tcp_jacobian(chain, q, tool)
        err = target[:, :3, 3] - tcp[:, :3, 3]
        if wrist is None:
            rot_err = _rotation_error(target[:, :3, :3] @ np.swapaxes(tcp[:, :3, :3], 1, 2))
            err = np.concatenate([err, rot_err], axis=1)
            jac = jac[:, :, :free]
        else:
            jac = jac[:, :3, :free]
        ok = np.max(np.abs(err), axis=1) < tol
        if ok.all() or k == iterations:
            break
        m = err.shape[1]
        jjt = jac @ np.swapaxes(jac, 1, 2) + 1e-12 * np.eye(m)
        step = np.einsum("nmk,nm->nk", jac, np.linalg.solve(jjt, err[..., None])[..., 0])
        norm = np.linalg.norm(step, axis=1, keepdims=True)
        step *= np.minimum(1.0, 0.5 / np.maximum(norm, 1e-300))
        q[~ok, :free] += step[~ok]
    if wrist is not None:
        q[:, 3:] = wrist
    return q, ok


def _rotation_error(m: np.ndarray) -> np.ndarray:
    """Rotation vectors of the matrices (N, 3, 3): the axis from the skew part, the angle from
    atan2 (Newton's errors are small, so the skew part defines the axis well)."""
    v = 0.5 * np.stack([m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]], axis=1)
    sin = np.linalg.norm(v, axis=1)
    angle = np.arctan2(sin, 0.5 * (np.trace(m, axis1=1, axis2=2) - 1.0))
    scale = np.where(sin > 1e-12, angle / np.maximum(sin, 1e-300), 1.0)
    return v * scale[:, None]


NODE_SECOND_STEP = 1e-2  # rad: a node's first Newton step longer than this gets a second one


def _node_newton(chain, target, tool, q, wrist, iterations=2):
    """`_newton` for one sample, unbatched (the sequential nodes): the same damped, clipped
    steps; it stops after the first step unless that step was longer than NODE_SECOND_STEP."""
    q = q.copy()
    free = chain.dof if wrist is None else 3
    eye = np.eye(3 if wrist is not None else 6)
    for _ in range(iterations):
        if wrist is not None:
            q[3:] = wrist
        tcp, jac = tcp_jacobian_one(chain, q, tool)
        err = target[:3, 3] - tcp[:3, 3]
        if wrist is None:
            err = np.concatenate([err, _rotation_error_one(target[:3, :3] @ tcp[:3, :3].T)])
        else:
            jac = jac[:3, :free]
        step = jac.T @ np.linalg.solve(jac @ jac.T + 1e-12 * eye, err)
        norm = math.sqrt(float(step @ step))
        if norm > 0.5:
            step *= 0.5 / norm
        q[:free] += step
        if norm <= NODE_SECOND_STEP:
            break
    if wrist is not None:
        q[3:] = wrist
    return q


def _rotation_error_one(m: np.ndarray) -> np.ndarray:
    """`_rotation_error` of one matrix (3, 3)."""
    v = 0.5 * np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    sin = math.sqrt(float(v @ v))
    angle = math.atan2(sin, 0.5 * (m[0, 0] + m[1, 1] + m[2, 2] - 1.0))
    return v * (angle / sin) if sin > 1e-12 else v


def _follow_newton(robot, tcp, tool, q_start, wrist):
    chain = robot.chain
    n = len(tcp)
    nodes = sorted(set(range(0, n, NODE_STRIDE)) | {n - 1})
    q_nodes, prev, before = [], q_start, None
    for k in nodes:
        guess = prev if before is None else prev + (prev - before)  # straight-line predictor
        w = None if wrist is None else wrist[k]
        # nodes only seed the batch below (which checks every sample): one step from the
        # predictor will do, a second one where the first had far to go
        before, prev = prev, _node_newton(chain, tcp[k], tool, guess, w)
        q_nodes.append(prev)
    q_nodes = np.array(q_nodes)
    idx = np.arange(n)
    guess = np.column_stack([np.interp(idx, nodes, q_nodes[:, j]) for j in range(chain.dof)])
    q, ok = _newton(chain, tcp, tool, guess, wrist, 10)
    problems = []
    if not ok.all():
        i = int(np.flatnonzero(~ok)[0])
        # after a singularity found at the same sample: Newton stalls at singularities
        problems.append((i, 1.5, NoIkSolution("inverse kinematics did not converge on the path")))
    # No branch comparison here: a continuous Newton path changes configuration only through a
    # singularity or a jump, which _check reports where they happen (and Robot.branch of arms
    # without a closed form can change label between neighbouring samples away from any).
    return q, problems


# -- checks -----------------------------------------------------------------------------------


def _check(robot, q, checks: PathChecks) -> list[tuple[int, int, MotionError]]:
    compiled = path_check(robot, q, checks.max_step)
    if compiled is not None:  # the measures and the first jump and limit in one call
        rows, jump, limit = compiled
        measures = {"wrist": rows[:, 0], "shoulder": rows[:, 1], "elbow": rows[:, 2]}
        near = (rows < np.array([checks.wrist, checks.shoulder, checks.elbow])).any()
        problems = _singular(robot, measures, checks) if near else []
        if jump >= 0:
            problems.append(_jump(robot, q, measures, checks, jump))
        if limit >= 0:
            problems.append(_beyond(robot, q, limit))
        return problems
    measures = singularity_measures(robot, q)
    problems = _singular(robot, measures, checks)
    steps = np.abs(np.diff(q, axis=0))
    jumps = np.flatnonzero(steps.max(axis=1) > checks.max_step)
    if jumps.size:
        problems.append(_jump(robot, q, measures, checks, int(jumps[0]) + 1))
    low, high = q < robot.lower - 1e-9, q > robot.upper + 1e-9
    bad = np.flatnonzero((low | high).any(axis=1))
    if bad.size:
        problems.append(_beyond(robot, q, int(bad[0])))
    return problems


def _singular(robot, measures, checks: PathChecks) -> list[tuple[int, int, MotionError]]:
    """The first sample closer to a singularity than the checks allow (wrist, then shoulder, then elbow)."""
    problems = []
    for kind, tol, unit in (("wrist", checks.wrist, "deg"), ("shoulder", checks.shoulder, "mm"),
                            ("elbow", checks.elbow, "deg")):
        close = np.flatnonzero(measures[kind] < tol)
        if close.size:
            i = int(close[0])
            value = measures[kind][i] * (1000.0 if unit == "mm" else 180.0 / math.pi)
            problems.append((i, 1, SingularityOnPath(
                f"the path passes through a {kind} singularity ({kind} measure {value:.2f} {unit})",
                hint="move the points away from the singularity, change the orientation, or use PTP",
                details={"singularity": kind})))
            break
    return problems


def _jump(robot, q, measures, checks: PathChecks, i: int) -> tuple[int, int, MotionError]:
    """Sample i is further from the one before than checks.max_step on some axis."""
    steps = np.abs(q[i] - q[i - 1])
    axis = int(np.argmax(steps))
    nearest = min(("wrist", "shoulder", "elbow"), key=lambda k: measures[k][i] / getattr(checks, k))
    return (i, 2, SingularityOnPath(
        f"axis {robot.axis_names[axis]} would jump by {math.degrees(steps[axis]):.1f} deg "
        f"between neighbouring path points (close to the {nearest} singularity)",
        hint="move the points away from the singularity or use PTP", details={"singularity": nearest}))


def _beyond(robot, q, i: int) -> tuple[int, int, MotionError]:
    """Sample i is beyond a joint limit (by more than 1e-9)."""
    low, high = q[i] < robot.lower - 1e-9, q[i] > robot.upper + 1e-9
    axis = int(np.flatnonzero(low | high)[0])
    limit = robot.lower[axis] if low[axis] else robot.upper[axis]
    return (i, 4, JointLimitViolated(
        f"axis {robot.axis_names[axis]} reaches {math.degrees(q[i, axis]):.1f} deg, beyond its limit "
        f"{math.degrees(limit):.1f} deg", hint="re-teach the points or turn the tool", details={"axis": axis}))
