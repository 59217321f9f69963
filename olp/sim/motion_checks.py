"""Checks of the joint trajectory itself: limits, speed and acceleration, singularities, sampling.

Each returns a list of `Issue`; a problem lasting over many samples is one issue (its worst
sample), per joint or per kind of singularity.
"""

from __future__ import annotations

import math

import numpy as np

from olp.robot.batch import singularity_measures
from olp.sim.path import JointPath
from olp.issues import Issue

SAMPLING_SLACK = 0.001  # m: joint-linear interpolation may deviate this much before we say so


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) sample index of every run of True in a boolean array."""
    padded = np.concatenate([[False], mask, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(int)))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]


def joint_limit_issues(robot, path: JointPath, margin: float, where) -> list[Issue]:
    """Outside a limit: error; within `margin` (rad) of one: warning."""
    issues = []
    for j, name in enumerate(robot.axis_names or robot.joint_names):
        q = path.q[:, j]
        low, high = robot.lower[j], robot.upper[j]
        for severity, kind, mask in (("error", "joint_limit", (q < low) | (q > high)),
                                     ("warning", "joint_limit_margin",
                                      ((q < low + margin) | (q > high - margin)) & (q >= low) & (q <= high))):
            for first, last in runs(mask):
                k = first + int(np.argmax(np.maximum(low - q[first:last + 1], q[first:last + 1] - high)))
                value = q[k]
                limit = low if abs(value - low) < abs(value - high) else high
                deg = robot.to_controller_deg(path.q[k])[j]
                beyond = "beyond" if kind == "joint_limit" else "within"
                amount = abs(value - limit) if kind == "joint_limit" else margin
                message = (f"{name} reaches {deg:.2f} deg, {beyond} {math.degrees(amount):.2f} deg of its "
                           f"{'lower' if limit == low else 'upper'} limit")
                issues.append(Issue(severity, kind, message, **where(path.t[k]),
                                    details={"joint": robot.joint_names[j], "value_rad": float(value),
                                             "limit_rad": float(limit), "until": float(path.t[last])}))
    return issues


def derivatives(path: JointPath) -> tuple[np.ndarray, np.ndarray]:
    """qd and qdd: the trajectory's own, else finite differences."""
    if path.qd is not None and path.qdd is not None:
        return np.asarray(path.qd, float), np.asarray(path.qdd, float)
    if len(path.t) < 3:
        zeros = np.zeros_like(path.q)
        return zeros, zeros
    t = path.t + np.arange(len(path.t)) * 1e-12  # repeated times at instruction boundaries
    qd = np.gradient(path.q, t, axis=0) if path.qd is None else np.asarray(path.qd, float)
    qdd = np.gradient(qd, t, axis=0) if path.qdd is None else np.asarray(path.qdd, float)
    return qd, qdd


def speed_issues(robot, path: JointPath, tolerance: float, where) -> list[Issue]:
    """Joint speed or acceleration above the robot's limit by more than `tolerance` (fraction)."""
    qd, qdd = derivatives(path)
    issues = []
    for kind, values, limits, unit in (("joint_speed", qd, robot.velocity_limits, "deg/s"),
                                       ("joint_acceleration", qdd, robot.acceleration_limits, "deg/s^2")):
        if len(limits) != robot.dof:
            continue
        ratio = np.abs(values) / np.maximum(limits, 1e-12)
        for j, name in enumerate(robot.axis_names or robot.joint_names):
            for first, last in runs(ratio[:, j] > 1.0 + tolerance):
                k = first + int(np.argmax(ratio[first:last + 1, j]))
                message = (f"{name} {kind.split('_')[1]} {math.degrees(abs(values[k, j])):.1f} {unit} is "
                           f"{100 * (ratio[k, j] - 1):.0f}% above its limit {math.degrees(limits[j]):.1f} {unit}")
                issues.append(Issue("error", kind, message, **where(path.t[k]),
                                    details={"joint": robot.joint_names[j], "value": float(values[k, j]),
                                             "limit": float(limits[j]), "until": float(path.t[last])}))
    return issues


SINGULARITY_UNITS = {"wrist": ("deg", math.degrees), "shoulder": ("mm", lambda v: v * 1000.0),
                     "elbow": ("deg", math.degrees)}


_MEASURED: list = [None]  # (robot, path digest, measures) of the path checked last


def measures_of(robot, path: JointPath) -> dict[str, np.ndarray]:
    """`singularity_measures` of the path's samples; those of the path checked last are kept (a
    warm check of the same path reads them)."""
    digest = path.digest()
    kept = _MEASURED[0]
    if kept is None or kept[0] is not robot or kept[1] != digest:
        kept = _MEASURED[0] = (robot, digest, singularity_measures(robot, path.q))
    return kept[2]


def singularity_issues(robot, path: JointPath, tolerances: dict[str, float], where) -> list[Issue]:
    """Warnings where a measure falls below its tolerance (wrist/elbow rad, shoulder m)."""
    measures = measures_of(robot, path)
    issues = []
    for kind, values in measures.items():
        tol = tolerances.get(kind)
        if tol is None:
            continue
        unit, show = SINGULARITY_UNITS[kind]
        for first, last in runs(values < tol):
            k = first + int(np.argmin(values[first:last + 1]))
            message = (f"{kind} singularity: {kind} measure {show(values[k]):.1f} {unit} "
                       f"(warning below {show(tol):.1f} {unit}), until {path.t[last]:.3f} s")
            issues.append(Issue("warning", "singularity", message, **where(path.t[k]),
                                details={"type": kind, "value": float(values[k]), "tolerance": tol,
                                         "until": float(path.t[last])}))
    return issues


def sampling_issue(path: JointPath, reach: np.ndarray) -> Issue | None:
    """How far the true motion may leave the joint-linear interpolation the collision check assumes:
    about |second difference| / 8 per joint between samples, times the joint's reach (m)."""
    if len(path.t) < 3:
        return None
    second = np.abs(path.q[2:] - 2 * path.q[1:-1] + path.q[:-2]) / 8.0
    slack = second @ reach
    k = int(np.argmax(slack))
    if slack[k] <= SAMPLING_SLACK:
        return None
    return Issue("warning", "sampling",
                 f"samples are sparse: between samples the path may leave the straight joint-space "
                 f"interpolation by up to {slack[k] * 1000:.1f} mm; collisions are checked on the interpolation",
                 time=float(path.t[k + 1]), details={"slack_m": float(slack[k])})
