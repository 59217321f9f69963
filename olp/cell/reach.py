"""`Cell.reach`: can a robot of the cell take a target, in which configurations, and how far is
each from the joint limits and from the singular positions (RoboDK's "is this target reachable").

Pure kinematics on the cell's data: the target is put in the robot's base through the cell's
frames, the tool's TCP and the robot's placement, every inverse-kinematics solution within the
joint limits is listed (closed-form arms: every branch and every extra turn of an axis), and each
solution's margins are measured at once (`olp.robot.batch.singularity_measures`), with the same
measures and default thresholds as the checks (`Robot.singularity`, `SingularityMeasures.nearest`).
No collisions: `olp check` judges those along the path.

    reach = cell.reach(Pose.from_kuka_abc(1200, 0, 800, 0, 180, 0), tool="torch")
    reach.reachable, len(reach.configurations)
    best = reach.best                    # the configuration farthest from limits and singularities
    best.limit_margin, best.limit_axis   # rad to the nearest limit, and which axis
    best.wrist, best.elbow, best.shoulder, best.singular
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.geometry import Pose, flange_of

# The score that picks `best` (as olp.optimise.reachmap scores a solution): the smallest of the
# margins, each over a reference, clipped to 0..1; 1 is comfortably clear of everything.
LIMIT_REF = math.radians(15.0)
WRIST_REF = math.radians(15.0)
ELBOW_REF = math.radians(15.0)
SHOULDER_REF = 0.1  # m


@dataclass(frozen=True)
class Configuration:
    """One joint solution of a reach query and its margins (SI: rad, m)."""

    joints: tuple[float, ...]  # rad, the robot's joint values
    axes_deg: tuple[float, ...]  # the axis values the controller shows, degrees
    branch: str  # 'front/up/noflip' ...
    kuka: str  # 'S 2 T 10' (KUKA Status and Turn)
    abb: str  # ABB confdata
    limit_margin: float  # rad (m for a linear axis): the axis nearest a limit, its distance to it
    limit_axis: str  # that axis' name
    wrist: float  # rad: axis 5 away from aligning axes 4 and 6
    elbow: float  # rad: from stretched or folded
    shoulder: float  # m: wrist centre from axis 1
    singular: str | None  # 'wrist', 'shoulder' or 'elbow' when within the check's threshold
    score: float  # 0..1, min(limit / 15 deg, wrist / 15 deg, elbow / 15 deg, shoulder / 0.1 m)
    matches: bool  # in the configuration the target asks for (always True when it asks none)


@dataclass(frozen=True)
class Reach:
    """The answer of `Cell.reach`: every configuration (nearest the robot's home first)."""

    robot: str  # the robot placement's name
    flange: Pose  # the flange pose that puts the TCP on the target, in the robot's base frame
    configurations: tuple[Configuration, ...]
    reason: str | None = None  # why there is none: 'workspace' or 'joint_limits'

    @property
    def reachable(self) -> bool:
        """Reachable in the configuration the target asks for (any, if it asks none)."""
        return any(c.matches for c in self.configurations)

    @property
    def best(self) -> Configuration | None:
        """Of the matching configurations, the one with the highest score (then the largest limit margin)."""
        matching = [c for c in self.configurations if c.matches]
        return max(matching, key=lambda c: (c.score, c.limit_margin), default=None)


def reach(cell, target, robot: str | None = None, *, tool: str = "tool0", frame: str = "world",
          near=None) -> Reach:
    """See `Cell.reach`."""
    placement = cell.robot(robot)
    model = _load(placement.model)
    asked_branch = asked_flags = None
    # olp.program's targets by their fields (olp.cell stands below olp.program and does not import it)
    if hasattr(target, "joints") and not hasattr(target, "pose"):  # JointTarget
        q = np.asarray(target.joints, dtype=float)
        if len(q) != model.dof:
            raise ValueError(f"the joint target has {len(q)} values, robot {placement.name!r} has {model.dof} axes")
        flange = model.fk(q)
        inside = bool(np.all((model.lower <= q) & (q <= model.upper)))
        solutions = [(q, model.branch(q))] if inside else []
        reason = None if inside else "joint_limits"
        return Reach(placement.name, _as_pose(flange), _measured(model, solutions, None, None), reason)
    if hasattr(target, "pose") and hasattr(target, "frame"):  # CartesianTarget
        pose, frame = target.pose, target.frame
        asked_branch, asked_flags = target.branch, target.flags
        near = near if near is not None else target.joints_hint
    elif isinstance(target, Pose):
        pose = target
    else:
        raise TypeError(f"reach takes a Pose, a CartesianTarget or a JointTarget, not {type(target).__name__}")
    ext = getattr(target, "ext", None)
    if placement.external_mechanisms:  # a track, a positioner: where the target's ext puts them (else home)
        tree = cell.kinematics()
        values = tree.home_external(placement.name) if ext is None or len(ext) != len(
            tree.external_axes(placement.name)) else np.array(ext.values)
        axes = tree.axes_of(placement.name, values)
    else:
        tree = axes = None
    flange = flange_of(cell.express(pose, placement.name, frame, axes, tree=tree), cell.tool(tool).tcp)
    near = model.home if near is None or len(near) != model.dof else np.asarray(near, dtype=float)
    found = model.ik(flange, near=near)
    solutions = list(zip(found.solutions, found.branches))
    reason = None
    if not solutions:
        reason = "joint_limits" if model.ik(flange, near=near, within_limits=False) else "workspace"
    return Reach(placement.name, flange, _measured(model, solutions, asked_branch, asked_flags), reason)


def _load(model_name: str):
    from olp.robot.library import load_robot

    return load_robot(model_name)


def _as_pose(flange) -> Pose:
    return flange if isinstance(flange, Pose) else Pose.from_matrix(np.asarray(flange))


def _measured(model, solutions, branch, flags) -> tuple[Configuration, ...]:
    from olp.robot.batch import singularity_measures
    from olp.robot.robot import SingularityMeasures

    if not solutions:
        return ()
    q = np.array([s for s, _ in solutions], dtype=float)
    measures = singularity_measures(model, q) if model.dof >= 6 else None
    gaps = np.minimum(q - model.lower, model.upper - q)
    names = model.axis_names or model.joint_names
    out = []
    for k, (qk, br) in enumerate(solutions):
        axis = int(np.argmin(gaps[k]))
        wrist, elbow, shoulder = ((float(measures[m][k]) for m in ("wrist", "elbow", "shoulder"))
                                  if measures is not None else (math.inf, math.inf, math.inf))
        singular = SingularityMeasures(wrist, shoulder, elbow, math.nan).nearest()
        cfg = model.config_flags(qk)
        score = min(gaps[k, axis] / LIMIT_REF, wrist / WRIST_REF, elbow / ELBOW_REF, shoulder / SHOULDER_REF)
        matches = (branch is None or br == branch) and (flags is None or model.matches(qk, flags))
        out.append(Configuration(
            tuple(float(v) for v in qk), tuple(float(v) for v in model.to_controller_deg(qk)),
            f"{br.shoulder}/{br.elbow}/{br.wrist}" if br is not None else "-",
            f"S {cfg.kuka.s} T {cfg.kuka.t}", str(cfg.abb), float(gaps[k, axis]), names[axis],
            wrist, elbow, shoulder, singular, float(np.clip(score, 0.0, 1.0)), bool(matches)))
    return tuple(out)
