"""Can the robot reach every target of a program, in the configuration the target asks for?

Pure kinematics (no trajectory needed), so it also runs when planning fails; where a plan is at
hand, the planner's joints at a target (`JointPath.solutions`) show it reached as programmed
without solving it again (a CIRC's auxiliary point, passed with the path's orientation, and the
targets the plan lacks are solved). For a target that is
not reachable as asked, the issue lists the configurations that do reach it (branch, KUKA S/T,
ABB cf and the axis values), or says that only the joint limits or the workspace are in the way.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from olp.motion.resolve import TargetResolver
from olp.program.instructions import MOVES, targets_of
from olp.program.targets import CartesianTarget, JointTarget, PointRef
from olp.issues import Issue


PLANNED_TOL = 1e-7  # m (and rotation matrix entries): planned joints this near a target's flange reach it


def reach_issues(program, cell, placement, robot, where, solutions=None) -> list[Issue]:
    """One issue per instruction target the robot cannot take as programmed. `solutions`: the
    planner's joint solution per (instruction, target slot) (`JointPath.solutions`): a target whose
    planned joints put the flange on it, within the joint limits and in the configuration it asks
    for, is reached as programmed; only the targets the plan has no such joints for are solved."""
    slots, targets = [], {}
    resolver = _resolver(cell, placement.base, robot)
    external = None
    if getattr(placement, "external_mechanisms", ()):  # a track or positioner: where the axes are then
        from olp.motion.external import move_external_values, resolver_at

        external, resolvers = move_external_values(program, cell, placement), {}
    for index, ins in enumerate(program.instructions):
        if not isinstance(ins, MOVES):
            continue
        here, ext_key, moving = resolver, None, False
        if external is not None and index in external:
            before = [external[i] for i in external if i < index]
            # a move that moves the external axes passes its auxiliary points on the way (the
            # planner solves them there); its target is checked where the axes arrive
            moving = bool(before) and not np.allclose(before[-1], external[index], atol=1e-9)
            ext_key = tuple(np.round(external[index], 12))
            if ext_key not in resolvers:
                resolvers[ext_key] = resolver_at(cell, placement, robot, external[index])
            here = resolvers[ext_key]
        refs = targets_of(ins)
        for k, ref in enumerate(refs):
            if moving and k < len(refs) - 1:
                continue
            target = program.resolve(ref)
            name = f"point {ref.name!r}" if isinstance(ref, PointRef) else f"target {k + 1}"
            key = (name, id(target), getattr(ins, "tool", None), ext_key)  # a point used twice is solved once
            slots.append((index, k, ref, key))
            targets.setdefault(key, (here, target, getattr(ins, "tool", None), name))
    seen = dict.fromkeys(_planned(robot, targets, slots, solutions or {}))  # reached by the plan: no issue
    issues = []
    for index, k, ref, key in slots:
        if key not in seen:
            here, target, tool, name = targets[key]
            if isinstance(target, JointTarget):
                seen[key] = _joint_target(robot, target, name)
            else:
                seen[key] = _cartesian_target(here, robot, target, tool, name)
        if seen[key] is not None:
            message, details = seen[key][0], dict(seen[key][1])
            details["target"] = ref.name if isinstance(ref, PointRef) else k
            issues.append(Issue("error", "reach", message, **where(index), details=details))
    return issues


@lru_cache(maxsize=8)
def _resolver(cell, base, robot) -> TargetResolver:
    """The cell's TargetResolver for a robot, kept (cells, poses and robots are values)."""
    return TargetResolver.for_cell(cell, base, robot)


def _planned(robot, targets: dict, slots: list, solutions: dict) -> set:
    """The keys of the Cartesian targets a planned solution reaches as programmed: forward
    kinematics of the planned joints (all at once) puts the flange on the target's flange pose,
    the joints are within their limits, and their configuration code (the planner's, from
    `Robot.branch`) and axis values have the branch and flags the target asks for (what `Robot.ik`
    with them would find)."""
    from olp.robot import choice
    from olp.robot.batch import flange_poses

    keys, planned = [], []
    for index, k, _, key in slots:
        solution = solutions.get((index, k))
        if solution is not None and isinstance(targets[key][1], CartesianTarget) \
                and len(solution.joints) == robot.dof:
            keys.append(key)
            planned.append(solution)
    if not keys:
        return set()
    q = np.array([s.joints for s in planned], dtype=float)
    inside = np.all((q >= robot.lower) & (q <= robot.upper), axis=1).tolist()
    flanges = flange_poses(robot.chain, q)
    out = set()
    for key, solution, q_one, flange, ok in zip(keys, planned, q, flanges, inside):
        if not ok or key in out:
            continue
        here, target, tool, _ = targets[key]
        if np.max(np.abs(flange[:3] - here.flange(target, tool)[:3])) > PLANNED_TOL:
            continue  # (a CIRC's auxiliary point is passed with the path's orientation, not its own)
        if target.branch is not None and solution.code != target.branch.code:
            continue
        if target.flags is not None and not choice.allows_one(
                choice.rules_of(target.flags, robot.dof), solution.code, robot.to_controller_deg(q_one).tolist()):
            continue  # (the flags as Robot.ik judges them, with the configuration code the planner recorded)
        out.add(key)
    return out


def _joint_target(robot, target: JointTarget, name: str):
    q = np.asarray(target.joints)
    if len(q) != robot.dof:
        return f"{name} has {len(q)} axis values, the robot has {robot.dof}", {}
    outside = [j for j in range(robot.dof) if not robot.lower[j] <= q[j] <= robot.upper[j]]
    if not outside:
        return None
    axes = robot.axis_names or robot.joint_names
    deg = robot.to_controller_deg(q)
    text = ", ".join(f"{axes[j]} = {deg[j]:.1f} deg" for j in outside)
    return f"{name} is outside the joint limits ({text})", {"joints": [robot.joint_names[j] for j in outside]}


def _cartesian_target(resolver, robot, target: CartesianTarget, tool: str, name: str):
    pose = resolver.flange(target, tool)
    near = robot.home if target.joints_hint is None else np.asarray(target.joints_hint)
    if len(near) != robot.dof:
        near = robot.home
    asked = target.branch
    if robot.ik(pose, near=near, branch=asked, flags=target.flags):
        return None
    other = robot.ik(pose, near=near)
    if other:
        alternatives = [_describe(robot, q, b) for q, b in zip(other.solutions, other.branches)]
        seen, unique = set(), []
        for alt in alternatives:  # one line per branch: the nearest turn of each
            if alt["branch"] not in seen:
                seen.add(alt["branch"])
                unique.append(alt)
        listing = "; ".join(f"{a['branch']} ({a['kuka']}, ABB cf {a['abb']})" for a in unique)
        wanted = _branch_text(asked) + ("" if target.flags is None else f" with {target.flags}")
        return (f"{name} cannot be reached as {wanted}; reachable as: {listing}",
                {"asked": wanted, "alternatives": unique})
    if robot.ik(pose, near=near, within_limits=False):
        return (f"{name} is inside the workspace but needs joints beyond their limits",
                {"reason": "joint_limits"})
    distance = _beyond(robot, pose)
    beyond = f" (about {distance * 1000:.0f} mm too far)" if distance else ""
    return f"{name} is outside the robot's workspace{beyond}", {"reason": "workspace"}


def _describe(robot, q, branch) -> dict:
    flags = robot.config_flags(q)
    return {"branch": _branch_text(branch), "kuka": f"S {flags.kuka.s} T {flags.kuka.t}",
            "abb": str(flags.abb), "axes_deg": [round(float(v), 3) for v in robot.to_controller_deg(q)]}


def _branch_text(branch) -> str:
    return "any configuration" if branch is None else f"{branch.shoulder}/{branch.elbow}/{branch.wrist}"


def _beyond(robot, pose: np.ndarray) -> float | None:
    """For arms with a spherical wrist: how far the wrist centre is beyond the arm's reach."""
    if robot.opw is None or not robot.controller.reach_m:
        return None
    centre = pose[:3, :3] @ robot.opw.wrist_in_flange + pose[:3, 3]
    shoulders = []
    for q1 in np.linspace(-math.pi, math.pi, 180, endpoint=False):  # axis 2 circles axis 1
        q = np.array(robot.home, dtype=float)
        q[0] = q1
        shoulders.append(robot.chain.fk_frames(q)[0][1][:3, 3])
    nearest = float(np.min(np.linalg.norm(np.array(shoulders) - centre, axis=1)))
    excess = nearest - _arm_reach(robot)
    return excess if excess > 0 and math.isfinite(excess) else None


def _arm_reach(robot) -> float:
    """Longest shoulder-to-wrist-centre distance over the elbow's range (sampled)."""
    frames, _ = robot.chain.fk_frames(robot.home)
    best = 0.0
    for q3 in np.linspace(robot.lower[2], robot.upper[2], 181):
        q = np.array(robot.home, dtype=float)
        q[2] = q3
        f, flange = robot.chain.fk_frames(q)
        centre = flange[:3, :3] @ robot.opw.wrist_in_flange + flange[:3, 3]
        best = max(best, float(np.linalg.norm(centre - f[1][:3, 3])))
    return best
