"""Program statements from a curve: taught points and PTP / LIN / CIRC / SPLINE instructions,
checked against the robot before anything is inserted.

    taught = teach_curve(curve, "workpiece", program, cell, TeachSettings(...), index=5)
    taught.issues                    # what cannot be reached, collected (olp.sim.report.Issue)
    doc.apply(taught_edit(program, taught, 5))   # one undo step; or insert_into_program(...)

Every point gets the arm configuration and the joints it is reached with (as a pendant stores
them). The moves are planned with olp.motion once before they are handed out, so a path that
would cross a singularity between two good points is reported too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from olp.cell.model import FLANGE, WORLD
from olp.geometry import Pose
from olp.program.instructions import MOVES, Circ, Comment, Lin, Ptp, Spline, targets_of
from olp.program.targets import CartesianTarget, JointTarget, PointRef
from olp.sim.report import Issue
from olp.teach.edit import ProgramEdit, apply_to_program, clamp_index
from olp.teach.polyline import Curve
from olp.teach.reach import PointProblem, ReachResult, ReachSettings, solve_path, spun
from olp.teach.seam import PathSamples, PathSettings, SeamPlan, path_samples, plan_seam

ROLE_SUFFIX = {"approach": "app", "retract": "ret"}


@dataclass(frozen=True)
class TeachSettings:
    path: PathSettings = field(default_factory=PathSettings)
    reach: ReachSettings = field(default_factory=ReachSettings)
    prefix: str = "S"  # points are called S1_1, S1_2, ..., S1_app, S1_ret (S2_... if S1_ is taken)
    comment: bool = True  # a comment line before the moves says what they are
    verify: bool = True  # plan the moves with olp.motion before handing them out


@dataclass
class TaughtPath:
    plan: SeamPlan
    frame: str
    tool: str
    points: dict[str, CartesianTarget]  # in path order
    instructions: list
    issues: list[Issue]
    reach: ReachResult
    world: np.ndarray  # (P, 4, 4) TCP poses in world, as taught (tool turn included)
    ext: np.ndarray | None = None  # the external axes (SI) it was taught at: where the program has them
    start: np.ndarray | None = None  # the joints the robot stands at before the path (rad)
    start_from: str = "home"  # where those come from, in words ("the planned joints of line 4")

    @property
    def ok(self) -> bool:
        return not any(i.severity == "error" for i in self.issues)

    @property
    def spin(self) -> float:
        return self.reach.spin

    @property
    def poses(self) -> np.ndarray:
        """(P, 4, 4) the TCP poses in the frame, as taught (tool turn included)."""
        return spun(self.plan.poses, self.spin)

    @property
    def branch(self):
        return self.reach.branch

    def summary(self) -> str:
        counts = ", ".join(f"{n} {kind}" for kind, n in self.plan.counts().items())
        turn = f"; tool turned {math.degrees(self.spin):+.0f} deg about Z" if abs(self.spin) > 1e-9 else ""
        problems = sum(1 for i in self.issues if i.severity == "error")
        state = f"; {problems} problem{'s' if problems != 1 else ''}" if problems else ""
        return f"{len(self.points)} points: {counts}{turn}; {self.plan.lead_in()}{state}"

    def choices(self) -> str:
        """What was chosen for the user, in words: the turn about tool Z, the arm configuration,
        tool X, the approach and retract, and the joints the path starts from."""
        tool = self.plan.tool
        branch = self.branch
        arm = f"{branch.shoulder}/{branch.elbow}/{branch.wrist}" if branch is not None else "none reachable"
        heading = {"path": "along the travel", "fixed": "held fixed"}.get(tool.heading if tool else "", "auto")
        return (f"turn about tool Z {math.degrees(self.spin):+.0f} deg, arm {arm}, tool X {heading}, "
                f"{self.plan.lead_in()}; from {self.start_from}")


def teach_curve(curve: Curve, frame: str, program, cell, settings: TeachSettings = TeachSettings(), *,
                index: int | None = None, tool: str | None = None, plan: SeamPlan | None = None,
                trajectory=None) -> TaughtPath:
    """Statements that take the program's robot along `curve` (coordinates in cell frame `frame`),
    to be inserted at `index` (default: the end). `trajectory`: the program's plan, if there is
    one (olp.motion.Trajectory): the path starts from the joints it took at the move before.
    A robot with external axes is taught where the program has them at `index` (the plan's
    values at the move before, else olp.motion.external_rules'): a frame on a positioner and
    the robot base on a track stand where those axes put them."""
    from olp.robot.library import load_robot

    index = len(program.instructions) if index is None else max(0, min(index, len(program.instructions)))
    placement = cell.robot(program.robot)
    robot = load_robot(placement.model)
    tool = tool or tool_before(program, cell, index)
    stand = Standing.at(program, cell, placement, robot, index, trajectory)
    near, start = start_before(program, cell, robot, placement, index, trajectory, stand.resolver())
    # base^-1 @ frame, and tcp^-1: a flange pose is left @ tcp_pose @ right
    left = stand.express(Pose(), placement.name, frame).matrix
    right = stand.resolver().tool_inverse(tool)
    best = None
    up = tuple(stand.express(Pose(), frame).rotation[:, 2])  # world up in the frame
    groups = [[plan]] if plan is not None else _plans(curve, settings.path, up)
    for group in groups:
        for candidate in group:
            names = point_names(program, settings.prefix, candidate.roles)
            found = _solve(robot, stand, candidate, names, frame, tool, near, left, right, settings)
            if best is None or len(found[0].problems) < len(best[1][0].problems):
                best = (candidate, found, names)
            if found[0].ok or _seam_out_of_reach(candidate, *found):
                break  # done, or no other approach brings the seam itself into reach
        if best[1][0].ok:
            break
    plan, (result, samples), names = best
    points = _targets(plan, names, frame, result, samples)
    instructions = _instructions(plan, names, settings, tool)
    issues = _issues(plan, names, samples, result.problems)
    world = stand.express(Pose(), WORLD, frame).matrix @ spun(plan.poses, result.spin)
    return TaughtPath(plan, frame, tool, points, instructions, issues, result, world, stand.ext, near, start)


APPROACH_SCALES = (1.0, 0.6, 0.3)  # of the asked approach and retract distances, tried in this order
MIN_APPROACH = 0.01  # m: 'auto' shortens no approach below this (nor one asked shorter)


def _plans(curve: Curve, path: PathSettings, up=(0.0, 0.0, 1.0)):
    """Groups of plans to try, one group per tool X heading (for heading 'auto': along the path
    first, then held fixed); within a group, for approach direction 'auto', the approach and
    retract back along tool Z, straight up (`up`, in the curve's frame) and along the surface
    normal, at the asked distance, then shorter."""
    tool = path.tool
    headings = ("path", "fixed") if tool.heading == "auto" else (tool.heading,)
    for heading in headings:
        yield (plan_seam(curve, replace(path, tool=variant)) for variant in approach_variants(
            replace(tool, heading=heading, up=tuple(float(v) for v in up))))


def approach_variants(tool):
    """The tool settings to try for `tool.approach_direction` 'auto' (else just `tool`)."""
    if tool.approach_direction != "auto":
        yield tool
        return
    if tool.approach <= 0 and tool.retract <= 0:  # no approach or retract point: nothing to choose
        yield replace(tool, approach_direction="tool")
        return
    directions = ("tool", "up") + (("normal",) if tool.lead or tool.tilt else ())
    seen = set()
    for scale in APPROACH_SCALES:
        approach = _shorter(tool.approach, scale)
        retract = _shorter(tool.retract, scale)
        for direction in directions:
            key = (direction, round(approach, 6), round(retract, 6))
            if key not in seen:
                seen.add(key)
                yield replace(tool, approach_direction=direction, approach=approach, retract=retract)


def _shorter(distance: float, scale: float) -> float:
    return distance if distance <= MIN_APPROACH else max(MIN_APPROACH, distance * scale)


def _seam_out_of_reach(plan: SeamPlan, result: ReachResult, samples: PathSamples) -> bool:
    """A point on the seam itself is out of reach (another approach will not change that)."""
    seam = {int(samples.at_pose[p]) for p, role in enumerate(plan.roles) if role == "seam"}
    return any(p.kind == "reach" and p.index in seam for p in result.problems)


def _solve(robot, stand, plan, names, frame, tool, near, left, right, settings):
    samples = path_samples(plan)

    def flange_of(spin: float) -> np.ndarray:
        return left @ spun(samples.matrices, spin) @ right

    def verify(result: ReachResult) -> list[PointProblem]:
        points = _targets(plan, names, frame, result, samples)
        return _planning_problems(robot, stand.resolver(points), plan, names, settings.path, tool, result, samples)

    return solve_path(robot, flange_of, near, settings.reach, verify if settings.verify else None,
                      steps=samples.planner_steps()), samples


# -- what the program has before the insertion point --------------------------------------------


@dataclass(frozen=True)
class Standing:
    """Where the cell stands at the insertion point: the robot's external axes `ext` (SI, None
    for a robot without any) and what follows from them, the frames on a positioner and the base
    on a track (`express`, `resolver`)."""

    cell: object
    placement: object
    robot: object
    ext: np.ndarray | None = None
    tree: object = None

    @classmethod
    def at(cls, program, cell, placement, robot, index: int, trajectory=None) -> Standing:
        """The external axes where the moves before line `index` leave them: the plan's
        (`trajectory`, when given and it has them), else the program's (its targets' ext, its
        rules: olp.motion.external_rules.resolve_external); home before the first move."""
        if not placement.external_mechanisms:
            return cls(cell, placement, robot)
        from olp.motion.external_rules import resolve_external

        tree = cell.kinematics()
        moves = [k for k in range(min(index, len(program.instructions))) if isinstance(program.instructions[k], MOVES)]
        planned = getattr(trajectory, "target_ext", None) or {}
        if moves and moves[-1] in planned:
            ext = np.asarray(planned[moves[-1]], dtype=float)
        else:
            ext = resolve_external(program, cell, placement, strict=False).before(index)
        return cls(cell, placement, robot, np.array(ext, dtype=float), tree)

    @property
    def axes(self) -> dict | None:
        """{mechanism: joint values} at `ext` (None: no external axes)."""
        return None if self.ext is None else self.tree.axes_of(self.placement.name, self.ext)

    def express(self, pose: Pose, frame: str, given_in: str | None = None) -> Pose:
        """Cell.express with the mechanisms where they stand (a robot's name: its base)."""
        return self.cell.express(pose, frame, given_in, self.axes, tree=self.tree)

    def resolver(self, points=None):
        """The target resolver with the frames and the robot base where they stand."""
        from olp.motion.resolve import TargetResolver

        if self.ext is None:
            return TargetResolver.for_cell(self.cell, self.placement.base, self.robot, points)
        from olp.motion.external import resolver_at

        return resolver_at(self.cell, self.placement, self.robot, self.ext, points)



def tool_before(program, cell, index: int) -> str:
    """The tool of the move before `index`, else of the first move after, else the cell's first."""
    moves = [ins for ins in program.instructions if isinstance(ins, MOVES)]
    before = [ins for ins in program.instructions[:index] if isinstance(ins, MOVES)]
    if before:
        return before[-1].tool
    if moves:
        return moves[0].tool
    return cell.tools[0].name if cell.tools else FLANGE


def joints_before(program, cell, robot, placement, index: int, trajectory=None, resolver=None) -> np.ndarray:
    """The joints the robot stands at before line `index`: those the planner took at the last
    target before it (`trajectory`, the program's plan, when given and it has them), else that
    target's taught joints, else its solution (through `resolver`, default the cell's frames and
    the placement's base: `Standing.resolver` where external axes have them)."""
    return start_before(program, cell, robot, placement, index, trajectory, resolver)[0]


def start_before(program, cell, robot, placement, index: int, trajectory=None, resolver=None) -> tuple[np.ndarray, str]:
    """`joints_before` and where they come from, in words ("the planned joints of line 4")."""
    from olp.motion.resolve import TargetResolver

    for k in range(min(index, len(program.instructions)) - 1, -1, -1):
        ins = program.instructions[k]
        if not isinstance(ins, MOVES):
            continue
        planned = _planned(trajectory, k)
        if planned is not None and len(planned) == robot.dof:
            return planned, f"the planned joints of line {k + 1}"
        target = program.resolve(targets_of(ins)[-1])
        if isinstance(target, JointTarget) and len(target.joints) == robot.dof:
            return np.asarray(target.joints, dtype=float), f"the joints of line {k + 1}"
        if isinstance(target, CartesianTarget):
            if target.joints_hint is not None and len(target.joints_hint) == robot.dof:
                return np.asarray(target.joints_hint, dtype=float), f"the taught joints of line {k + 1}"
            resolver = resolver or TargetResolver.for_cell(cell, placement.base)
            flange = resolver.flange(target, ins.tool)
            result = robot.ik(flange, branch=target.branch)
            if result:
                return result.best, f"the point of line {k + 1} solved"
        break
    return np.asarray(robot.home, dtype=float), "home"


def _planned(trajectory, instruction: int) -> np.ndarray | None:
    """The joints the plan took at the last target of `instruction` (Trajectory.solution), if any."""
    if trajectory is None:
        return None
    try:
        return np.array(trajectory.solution(instruction).joints, dtype=float)
    except KeyError:
        return None


def point_names(program, prefix: str, roles) -> list[str]:
    """Free names for the path's points: PREFIXn_1, PREFIXn_2, ... with the first free n."""
    group = 1
    while any(name.startswith(f"{prefix}{group}_") for name in program.points):
        group += 1
    names, k = [], 0
    for role in roles:
        if role in ROLE_SUFFIX:
            names.append(f"{prefix}{group}_{ROLE_SUFFIX[role]}")
        else:
            k += 1
            names.append(f"{prefix}{group}_{k}")
    return names


# -- building -----------------------------------------------------------------------------------


def _targets(plan: SeamPlan, names, frame: str, result: ReachResult, samples: PathSamples) -> dict[str, CartesianTarget]:
    poses = spun(plan.poses, result.spin)
    out = {}
    for name, pose, q in zip(names, poses, result.joints[samples.at_pose]):
        hint = tuple(float(v) for v in q) if np.all(np.isfinite(q)) else None
        out[name] = CartesianTarget(Pose.from_matrix(pose), frame, result.branch, hint)
    return out


def _instructions(plan: SeamPlan, names, settings: TeachSettings, tool: str) -> list:
    path = settings.path
    out = []
    if settings.comment:
        tool_settings = path.tool
        out.append(Comment(
            f"curve teach: {sum(1 for r in plan.roles if r == 'seam')} points on {1000 * plan.curve.length:.1f} mm, "
            f"lead {math.degrees(tool_settings.lead):.1f} deg, tilt {math.degrees(tool_settings.tilt):.1f} deg"))
    for move in plan.moves:
        refs = [PointRef(names[t]) for t in move.targets]
        speed = path.speed if move.role == "seam" else path.approach_speed
        if move.kind == "PTP":
            out.append(Ptp(refs[0], speed=path.approach_velocity, zone=move.zone, tool=tool))
        elif move.kind == "LIN":
            out.append(Lin(refs[0], speed=speed, zone=move.zone, tool=tool))
        elif move.kind == "CIRC":
            out.append(Circ(refs[0], refs[1], speed=speed, zone=move.zone, tool=tool))
        else:
            out.append(Spline(tuple(refs), speed=speed, zone=move.zone, tool=tool))
    return out


def _planning_problems(robot, resolver, plan, names, path: PathSettings, tool, result,
                       samples: PathSamples) -> list[PointProblem]:
    """Plan the moves after the first from the first point's joints (`resolver`: the taught
    points, the frames and the base where they stand); a MotionError becomes a problem at the
    point the failing move goes to."""
    from olp.motion import plan_instructions
    from olp.motion.errors import MotionError

    settings = TeachSettings(path=path, comment=False, verify=False)
    moves = _instructions(plan, names, settings, tool)[1:]
    try:
        plan_instructions(robot, moves, start=result.joints[samples.at_pose[plan.moves[0].targets[-1]]],
                          resolver=resolver)
    except MotionError as error:
        k = error.instruction if error.instruction is not None else 0
        move = plan.moves[k + 1] if k + 1 < len(plan.moves) else plan.moves[-1]
        message = error.message.split(": ", 1)[-1]
        sample = int(samples.at_pose[move.targets[-1]])
        return [PointProblem(sample, "planning", f"the move to it cannot be planned: {message}")]
    return []


def _issues(plan: SeamPlan, names, samples: PathSamples, problems) -> list[Issue]:
    """One issue per point and kind: a problem between two points belongs to the move's end point."""
    sample_pose = {int(s): p for p, s in enumerate(samples.at_pose)}
    seen, out = set(), []
    for problem in problems:
        pose = sample_pose.get(problem.index)
        where = ""
        if pose is None:
            pose = plan.moves[int(samples.move[problem.index])].targets[-1]
            where = "on the way to it: "
        key = (pose, problem.kind)
        if key in seen:
            continue
        seen.add(key)
        out.append(Issue("error", problem.kind, f"point {names[pose]}: {where}{problem.message}",
                         details={"point": names[pose], "index": pose}))
    return out


# -- inserting ----------------------------------------------------------------------------------


def _check_names(program, taught: TaughtPath) -> None:
    taken = [name for name in taught.points if name in program.points]
    if taken:
        raise ValueError(f"the program has points {', '.join(taken)} already: teach the curve again")


def taught_edit(program, taught: TaughtPath, index: int | None = None) -> ProgramEdit:
    """The taught points and instructions to insert at `index` (default: the end), as a plain
    edit (olp.session's `Document.apply` makes it one undo step)."""
    _check_names(program, taught)
    count = len(taught.instructions)
    return ProgramEdit(f"Curve teach: {len(taught.points)} points, {count} lines", dict(taught.points),
                       clamp_index(program, index), tuple(taught.instructions))


def insert_into_program(program, taught: TaughtPath, index: int | None = None) -> int:
    """Add the points and insert the instructions at `index` (default: the end); returns the
    index of the first inserted line."""
    edit = taught_edit(program, taught, index)
    apply_to_program(program, edit)
    return edit.index
