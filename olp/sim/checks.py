"""Check a program in its cell: plan it, then every check along the trajectory, into a CheckReport.

    report = check_program(cell, program)            # plans with olp.motion
    report = check_path(cell, program, path)          # an already planned JointPath

The cycle starts at the first PTP's target (`olp.motion.cycle`): how the robot gets there is
not part of the program. Problems are collected, never raised: a program that cannot be planned gives
a 'planning' issue, and the instructions before the failing one are still checked, as is every
target's reach. Bad arguments raise at once.
"""

from __future__ import annotations

import math
import time as clock
from dataclasses import dataclass, field, replace

import numpy as np

from olp.motion.cycle import plan_cycle, start_joints  # noqa: F401  (start_joints: for the GUI)
from olp.motion.errors import MotionError
from olp.program.validate import label
from olp.sim import motion_checks
from olp.sim.path import JointPath
from olp.sim.reach import reach_issues
from olp.issues import Issue
from olp.sim.report import CheckReport
from olp.sim.sweep import SweepOptions


# Progress: the share of the bar planning takes when a check plans the program itself, and where
# each check along the path starts (the collision sweep takes the rest, by the path's time).
# (Measured on a 600-line program: planning about half the time; the collision set-up, building
# the world and the sweep's bounds, about a third of the rest.)
PLANNING_SHARE = 0.5
CHECK_STARTS = {"reach": 0.0, "joint_limit": 0.01, "joint_speed": 0.02, "singularity": 0.03, "collision": 0.12}
WORLD_BUILT, PHASES_FOUND, SWEEP_START = 0.25, 0.3, 0.45


def _part(progress, start: float, end: float):
    """`progress` for a part of the work: its fractions 0..1 become start..end."""
    if progress is None:
        return None
    return lambda fraction, *_: progress(start + (end - start) * min(1.0, max(0.0, float(fraction))))


@dataclass(frozen=True)
class CheckOptions:
    clearance: float = 0.002  # m: nearer than this is a warning
    joint_margin: float = math.radians(1.0)  # rad: nearer a joint limit than this is a warning
    speed_tolerance: float = 0.01  # fraction above a joint's speed/acceleration limit tolerated
    singularity: dict = field(default_factory=lambda: {
        "wrist": math.radians(5.0), "shoulder": 0.05, "elbow": math.radians(5.0)})
    max_cycle_time: float | None = None  # s: longer is an error
    collisions: bool = True
    sweep: SweepOptions | None = None  # details of the collision sweep (clearance taken from above)

    def sweep_options(self) -> SweepOptions:
        return replace(self.sweep or SweepOptions(), clearance=self.clearance)


def check_program(cell, program, options: CheckOptions | None = None, *, progress=None) -> CheckReport:
    """Plan `program` with olp.motion and check it; `progress(fraction)` is called now and then."""
    from olp.errors import OlpError

    options = options or CheckOptions()
    started, started_at = clock.perf_counter(), clock.time()
    try:
        path, warnings = plan_path(program, cell, progress=_part(progress, 0.0, PLANNING_SHARE))
        planned = clock.perf_counter()
    except OlpError as err:
        if not isinstance(err, MotionError):
            raise
        planning = clock.perf_counter() - started
        index = getattr(err, "instruction", None)
        issue = Issue("error", "planning", err.message, index, time=getattr(err, "time", None),
                      source=_source(program, index), details={"motion_kind": getattr(err, "kind", "motion"),
                                                        "hint": err.hint, **getattr(err, "details", {})})
        report = _check_before(cell, program, index, options, _part(progress, PLANNING_SHARE, 1.0))
        report.issues = _labelled(program, _ordered([issue] + [i for i in report.issues if i.kind != "cycle_time"]))
        report.cycle_time = None
        report.stats.setdefault("check_seconds", {})["planning"] = planning
        report.stats["seconds"] = clock.perf_counter() - started
        report.started = started_at
        return report
    report = check_path(cell, program, path, options, progress=_part(progress, PLANNING_SHARE, 1.0),
                        planning_warnings=warnings)
    report.stats["planning_seconds"] = planned - started
    report.stats["check_seconds"]["planning"] = planned - started
    report.stats["seconds"] = clock.perf_counter() - started
    report.started = started_at
    return report


def _check_before(cell, program, index, options, progress) -> CheckReport:
    """Everything before the instruction planning failed at (if that part plans), plus the reach
    of every target."""
    report = None
    planned = plan_head(program, cell, index)
    if planned is not None:
        head, path, warnings = planned
        if path is not None:
            report = check_path(cell, head, path, options, progress=progress, planning_warnings=warnings)
            report.issues = [i for i in report.issues if i.kind != "reach"]
            report.notes.append(f"planning stopped at {label(program, index)}: checked the instructions "
                                "before it")
    if report is None:
        report = _report(cell, program)
    report.program = program.name
    report.issues += _reach(cell, program, None)
    return report


def plan_head(program, cell, index: int | None):
    """(the program up to instruction `index`, its path, warnings) if that part plans, else None."""
    from dataclasses import replace as changed

    from olp.errors import OlpError

    if not index:
        return None
    head = changed(program, instructions=program.instructions[:index])
    try:
        path, warnings = plan_path(head, cell)
    except OlpError:
        return None
    return head, path, warnings


def check_path(cell, program, path: JointPath, options: CheckOptions | None = None, *, progress=None,
               planning_warnings=()) -> CheckReport:
    """Every check along an already planned path."""
    options = options or CheckOptions()
    started = clock.perf_counter()
    report = _report(cell, program)
    report.started = clock.time()
    placement = cell.robot(program.robot)
    robot = _robot(placement)
    where = _where(program, path)
    seconds = report.stats.setdefault("check_seconds", {})  # wall clock per check (the JUnit case times)

    def timed(check, run, *args):
        begin = clock.perf_counter()
        if progress is not None:  # a cancel is looked at in progress reports: one before each check
            progress(CHECK_STARTS[check])
        found = run(*args)
        seconds[check] = seconds.get(check, 0.0) + clock.perf_counter() - begin
        return found

    issues = [_planning_warning(program, w) for w in planning_warnings]
    issues += timed("reach", _reach, cell, program, path, robot)  # the plan's joints, the targets it lacks solved
    issues += timed("joint_limit", motion_checks.joint_limit_issues, robot, path, options.joint_margin, where)
    issues += timed("joint_speed", motion_checks.speed_issues, robot, path, options.speed_tolerance, where)
    issues += timed("singularity", motion_checks.singularity_issues, robot, path, options.singularity, where)
    if options.collisions:  # the sampling check is made with the collision sweep and counted in its time
        issues += timed("collision", _collision_issues, cell, program, path, options, progress, report,
                        {placement.model: robot})
    duration = path.duration
    report.cycle_time = duration
    if options.max_cycle_time is not None and duration > options.max_cycle_time:
        issues.append(Issue("error", "cycle_time", f"cycle time {duration:.2f} s is longer than the "
                            f"required {options.max_cycle_time:.2f} s", time=duration,
                            details={"seconds": duration, "limit": options.max_cycle_time}))
    else:
        issues.append(Issue("info", "cycle_time", f"cycle time {duration:.2f} s", time=duration,
                            details={"seconds": duration}))
    report.issues = _labelled(program, _ordered(issues))
    report.timing = instruction_timing(program, path)
    report.stats.update(samples=len(path.t), seconds=clock.perf_counter() - started)
    return report


def plan_path(program, cell, progress=None) -> tuple[JointPath, tuple]:
    """Plan with olp.motion from the program's first point; (path, the planner's warnings).
    Raises its MotionError. `progress(fraction)` is called before each instruction."""
    trajectory, warnings = plan_cycle(program, cell, progress=progress)
    return JointPath.from_trajectory(trajectory, program), warnings


# -- collisions ----------------------------------------------------------------------------------


def check_collisions(cell, program, path: JointPath, options: CheckOptions | None = None, *,
                     progress=None) -> CheckReport:
    """Only the collision part of `check_path` (the sweep's collision and clearance episodes as
    issues; no cycle time), e.g. to light colliding bodies right after planning, before a full check."""
    options = options or CheckOptions()
    report = _report(cell, program)
    report.issues = _labelled(program, _collision_issues(cell, program, path, options, progress, report))
    return report


def _collision_issues(cell, program, path, options, progress, report, loaded=None) -> list[Issue]:
    from olp.sim.carry import carry_phases
    from olp.sim.sweep import sweep
    from olp.sim.world_cache import world_for

    from olp.sim.partners import process_partners

    sweep_options = options.sweep_options()
    if sweep_options.process_partners is None:
        sweep_options = replace(sweep_options, process_partners=process_partners(cell, program))
    tools = sorted({getattr(ins, "tool", None) for ins in program.instructions} - {None})
    with world_for(cell, program.robot, tools=tools, loaded=loaded) as world:  # kept between checks
        report.notes += world.notes
        if path.ext is not None:  # a track or positioner moves: the sampling check of olp.sim.external
            from olp.sim.external import ARM_STEP, external_collision_issues

            report.notes.append(f"external axes: collisions checked at samples {math.degrees(ARM_STEP):g} deg of "
                                "axis motion apart (olp.sim.external), not by the continuous sweep")
            return external_collision_issues(world, path, program, options.clearance)
        if progress is not None:
            progress(WORLD_BUILT)
        phases = carry_phases(world, path, program, sweep_options.rest_depth)
        if progress is not None:
            progress(PHASES_FOUND)
        duration = max(path.duration, 1e-9)
        swept = _part(progress, SWEEP_START, 1.0)
        tick = None if progress is None else (lambda now: swept((now - path.t[0]) / duration))
        result = sweep(world, path, phases, sweep_options, tick)
        reach = _joint_reach(world)
    report.stats.update(states=result.states, queries=result.queries)
    issues = []
    collided = [e for e in result.episodes if e.kind == "collision"]
    for episode in result.episodes:
        if episode.kind == "clearance" and any(
                c.pair.key == episode.pair.key and c.start <= episode.end + 1e-6 and episode.start <= c.end + 1e-6
                for c in collided):
            continue  # the approach to or the exit from a collision reported already
        issues.append(_episode_issue(episode, sweep_options, path, program))
    sampling = motion_checks.sampling_issue(path, reach)
    if sampling is not None:
        issues.append(sampling)
    return issues


def _joint_reach(world) -> np.ndarray:
    """Per joint, how far the farthest point it moves is from its axis (for the sampling check)."""
    from olp.sim.bounds import arm_bounds

    bounds = arm_bounds(world.robot)  # (kept: robots do not change)
    points = np.vstack([p for p in bounds.link_points().values() if len(p)])
    return bounds.coefficients(points, world.robot.dof)


def _episode_issue(episode, options: SweepOptions, path: JointPath, program) -> Issue:
    pair = episode.pair
    a, b = pair.a.label, pair.b.label
    details = {"category": pair.category, "start": episode.start, "end": episode.end,
               "worst_time": episode.time,
               "point": None if episode.point is None else [float(v) for v in episode.point]}
    if episode.kind == "collision":
        depth = -episode.distance
        details["depth_m"] = depth
        message = (f"{a} collides with {b} ({pair.category}), {depth * 1000:.1f} mm deep, "
                   f"from {episode.start:.3f} s to {episode.end:.3f} s")
        at, severity = episode.start, "error"
    else:
        details["clearance_m"] = episode.distance
        message = (f"{a} passes {b} at {episode.distance * 1000:.1f} mm "
                   f"(clearance margin {options.clearance * 1000:.1f} mm) at {episode.time:.3f} s")
        at, severity = episode.time, "warning"
    index = path.instruction_at(at)
    return Issue(severity, episode.kind, message, index, time=at, source=_source(program, index),
                 bodies=pair.bodies, links=pair.links, details=details)


# -- bookkeeping ---------------------------------------------------------------------------------


def _robot(placement):
    from olp.robot.library import load_robot

    return load_robot(placement.model)


def _report(cell, program) -> CheckReport:
    placement = cell.robot(program.robot)
    return CheckReport(cell=cell.name, program=program.name, robot=placement.name)


def _reach(cell, program, path, robot=None) -> list[Issue]:
    placement = cell.robot(program.robot)

    def where(index):
        span = path.span(index) if path is not None else None
        return {"instruction": index, "time": span[0] if span else None, "source": _source(program, index)}

    solutions = path.solutions if path is not None else None  # the planner's joints at the targets
    return reach_issues(program, cell, placement, robot or _robot(placement), where, solutions)


def _where(program, path: JointPath):
    def where(time: float):
        index = path.instruction_at(time)
        return {"instruction": index, "time": float(time), "source": _source(program, index)}

    return where


def _source(program, index: int | None) -> str | None:
    if index is None or not 0 <= index < len(program.instructions):
        return None
    source = getattr(program.instructions[index], "source", None)
    return str(source) if source is not None and str(source) else None


def _planning_warning(program, warning) -> Issue:
    index = getattr(warning, "instruction", None)
    return Issue("warning", "planning", warning.message, index, time=warning.time, source=_source(program, index),
                 details={"motion_kind": warning.kind})


def _labelled(program, issues: list[Issue]) -> list[Issue]:
    """Prefix each message with its instruction as the pendant numbers it ('LIN #9: ...')."""
    out = []
    for issue in issues:
        if issue.instruction is not None and 0 <= issue.instruction < len(program.instructions):
            prefix = label(program, issue.instruction)
            if not issue.message.startswith(prefix):
                issue = replace(issue, message=f"{prefix}: {issue.message}")
        out.append(issue)
    return out


def _ordered(issues: list[Issue]) -> list[Issue]:
    rank = {"error": 0, "warning": 1, "info": 2}
    return sorted(issues, key=lambda i: (rank[i.severity], i.time if i.time is not None else -1.0))


def instruction_timing(program, path: JointPath) -> list[dict]:
    """Start and end (s) of each instruction; instructions without samples take no time."""
    rows, now = [], float(path.t[0])
    for index in range(len(program.instructions)):
        span = path.span(index)
        start, end = (now, now) if span is None else span
        rows.append({"index": index, "label": label(program, index), "start": start, "end": end,
                     "duration": end - start})
        now = end
    return rows
