"""Which joint solution every target of a program stands for, and the flags that select it.

For each target of each move: the joints the simulation used (the planner's choice when a
Trajectory is given; else, as the planner does, the solution nearest the previous target,
honouring the target's branch, or the taught joints_hint), then the pose as the file will hold it
(rounded by the plugin's `PoseCodec`) solved again near those joints. The configuration flags come
from that last solution, i.e. from exactly the numbers the controller reads: an axis sitting on
0 deg in the simulation may be -1e-6 deg after rounding, and the turn bit has to say so.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from operator import attrgetter
from typing import Protocol

import numpy as np

from olp.cell.model import WORLD, Cell
from olp.geometry import Pose
from olp.geometry import rotations as rot
from olp.motion.resolve import TargetResolver
from olp.post.api import Issue
from olp.post.kinematics import ArmSolver, Constraints
from olp.post.numbers import fixed_rows_read
from olp.program.instructions import Circ, Lin, Ptp, Spline, targets_of
from olp.program.program import Program
from olp.program.targets import CartesianTarget, JointTarget, PointRef, Target
from olp.program.validate import label
from olp.robot.configuration import ANY, ConfigFlags, branch_code, code_branch

HINT_TOLERANCE = np.radians(0.05)  # a joints_hint this close to a solution of its pose picks it
WRITTEN_TOLERANCE = np.radians(0.01)  # rounding may move the controller's solution this much


class PoseCodec(Protocol):
    """How a plugin writes a pose: values in its units, and how many decimals each gets."""

    decimals: tuple[int, ...]
    min_decimals: tuple[int, ...]

    def encode(self, positions: np.ndarray, quaternions: np.ndarray) -> np.ndarray:
        """(N, 3) m and (N, 4) w-first -> (N, m) values in file units."""

    def decode(self, values: np.ndarray) -> np.ndarray:
        """(N, m) values -> (N, 4, 4) poses."""


@dataclass
class TargetSolution:
    index: int  # instruction index
    slot: int  # position among the instruction's targets (CIRC: 0 = auxiliary point)
    target: Target  # resolved
    point: str | None  # the taught point's name, None for an inline target
    tool: str
    frame: str = WORLD  # frame the pose is written in (a path move's points share one)
    pose: Pose | None = None  # TCP in `frame`; None for joint targets of PTP moves
    converted: str | None = None  # why the written form differs from the target, if it does
    joints_sim: np.ndarray | None = None  # rad, the simulated solution
    text: tuple[str, ...] | None = None  # pose values as written
    joints: np.ndarray | None = None  # rad, what the controller computes from text and flags
    flags: ConfigFlags | None = None
    code: int | None = None  # branch code of joints_sim (olp.post.kinematics)
    runtime: object = None  # structured programs: the target as computed at run time (olp.post.structured)
    ext: np.ndarray | None = None  # m or rad: the external axes E1.. at this target (None: the robot has none)

    @property
    def cartesian(self) -> bool:
        return self.pose is not None


_index_and_slot = attrgetter("index", "slot")


@dataclass
class Solution:
    robot: object
    base: Pose  # robot base in world
    items: list[TargetSolution]
    issues: list[Issue] = field(default_factory=list)
    external_axes: tuple = ()  # olp.cell.kinematics.ExternalAxis of the robot: E1.. with their units

    def __post_init__(self) -> None:
        self._at = dict(zip(map(_index_and_slot, self.items), self.items))

    def at(self, index: int, slot: int = -1) -> TargetSolution:
        if slot < 0:
            slot = max(k for i, k in self._at if i == index)
        return self._at[(index, slot)]

    def of(self, index: int) -> list[TargetSolution]:
        return [t for t in self.items if t.index == index]

    def ext_display(self, item: TargetSolution) -> tuple[float, ...]:
        """The external axes at `item` as a file writes them: mm for a track, degrees for a turning
        axis, E1.. in order (empty for a robot without external axes)."""
        if item.ext is None or not self.external_axes:
            return ()
        return tuple(a.to_display(float(v)) for a, v in zip(self.external_axes, item.ext))


def solve_program(program: Program, cell: Cell, codec: PoseCodec, *, trajectory=None, robot=None) -> Solution:
    from olp.robot.library import load_robot

    placement = cell.robot(program.robot)
    robot = robot or load_robot(placement.model)
    at = _Mechanisms(program, cell, placement, robot, trajectory)
    items, issues = _items(program, cell, robot, at)
    solver = ArmSolver(robot)
    cart = [t for t in items if t.cartesian]
    if cart:
        positions = np.array([t.pose.position for t in cart])
        quats = np.array([t.pose.quaternion for t in cart])
        flange = at.flanges(cart, _matrices(positions, rot.quat_to_matrix(quats)))
        _solve_simulated(program, robot, solver, items, cart, flange, trajectory, issues)
        _solve_written(program, at, solver, codec, cart, positions, quats, issues)
    return Solution(robot, placement.base, items, issues, at.axes)


class _Mechanisms:
    """Where the robot's external axes stand at each target, and the resolver there: frames on a
    positioner turned, the robot base moved along its track. Without external axes: the cell's
    fixed frames and base. The values at a move's target are the planner's (Trajectory.target_ext)
    or else the program's (olp.motion.external.external_values: given, or chosen by the program's
    rule), a SPLINE's inner points' those where the path passes them (Trajectory.slot_ext, else
    external_values); a CIRC's auxiliary point
    takes the values between its start and target in the proportion of its angle on the arc, as the
    coordinated move passes it."""

    def __init__(self, program, cell: Cell, placement, robot, trajectory) -> None:
        from olp.motion.external import external_values, has_external_axes

        self.cell, self.placement, self.robot = cell, placement, robot
        self.axes: tuple = ()
        self.at_move: dict[int, np.ndarray] = {}
        self.at_slot: dict[tuple[int, int], np.ndarray] = {}  # a SPLINE's inner points passed with moving axes
        self.resolvers = ResolversAt(cell, placement, robot)
        self.tree = None  # the cell's kinematic tree, for a robot with external axes
        if has_external_axes(cell, placement):
            self.tree = tree = cell.kinematics()
            self.axes = tree.external_axes(placement.name)
            self.home = tree.home_external(placement.name)
            self.at_move, self.at_slot = external_values(program, cell, placement)
            planned = getattr(trajectory, "target_ext", None) or {}
            self.at_move.update({int(i): np.asarray(e, dtype=float) for i, e in planned.items()})
            self.at_slot.update({(int(i), int(k)): np.asarray(e, dtype=float)
                                 for (i, k), e in (getattr(trajectory, "slot_ext", None) or {}).items()})

    def before(self, index: int) -> np.ndarray | None:
        """The values the moves before instruction `index` left (home at the start)."""
        if not self.axes:
            return None
        earlier = [i for i in self.at_move if i < index]
        return self.at_move[max(earlier)] if earlier else self.home

    def resolver(self, ext) -> TargetResolver:
        return self.resolvers.resolver(ext)

    def flanges(self, cart: list[TargetSolution], poses_in_frame: np.ndarray) -> np.ndarray:
        return self.resolvers.flanges([t.frame for t in cart], poses_in_frame, [t.tool for t in cart],
                                      [t.ext for t in cart])

    def mechanism_axes(self, ext) -> dict | None:
        """{mechanism: joint values} of the robot's external axes at `ext` (None: it has none)."""
        return None if ext is None else self.tree.axes_of(self.placement.name, ext)

    def express(self, pose: Pose, given_in: str, frame: str, ext) -> Pose:
        """A pose in frame `given_in` expressed in `frame`, with the mechanisms at `ext`."""
        return self.cell.express(pose, frame, given_in, self.mechanism_axes(ext), tree=self.tree)

    def tcp_in(self, frame: str, joints: np.ndarray, tool: str, ext) -> Pose:
        """The TCP of `joints` in `frame`, with the mechanisms at `ext` (the robot base on its track)."""
        tcp = Pose.from_matrix(self.robot.fk_matrix(joints)) @ self.cell.tool(tool).tcp  # in the robot base
        return self.cell.express(tcp, frame, self.placement.name, self.mechanism_axes(ext), tree=self.tree)


class ResolversAt:
    """Target resolvers of a robot where its external axes stand (None: the cell as placed),
    one per set of values, and flange poses batched per set (exports and imports share them)."""

    def __init__(self, cell: Cell, placement, robot) -> None:
        self.cell, self.placement, self.robot = cell, placement, robot
        self._cache: dict[tuple, TargetResolver] = {}

    @staticmethod
    def key(ext) -> tuple:
        return () if ext is None else tuple(np.round(np.asarray(ext, dtype=float), 12))

    def resolver(self, ext) -> TargetResolver:
        key = self.key(ext)
        if key not in self._cache:
            if ext is None:
                self._cache[key] = TargetResolver.for_cell(self.cell, self.placement.base)
            else:
                from olp.motion.external import resolver_at

                self._cache[key] = resolver_at(self.cell, self.placement, self.robot, np.asarray(ext, float))
        return self._cache[key]

    def flanges(self, frames, poses: np.ndarray, tools, exts) -> np.ndarray:
        """Flange in the robot base, base^-1 frame P tool^-1, for N targets with the mechanisms at
        their `exts` (N values or Nones). Done per (mechanism values, frame, tool): a program has
        a few of them, and TargetResolver.flanges broadcasts a group's one frame and one tool
        over its poses (stacking a frame and a tool matrix per pose cost more than the products)."""
        poses = np.asarray(poses, dtype=float)
        key = self.key
        if all(ext is None for ext in exts):  # no external axes: the cell as placed
            frames, tools = list(frames), list(tools)
            if frames and frames.count(frames[0]) == len(frames) and tools.count(tools[0]) == len(tools):
                return self.resolver(None).flanges(frames[:1], poses, tools[:1])  # one frame, one tool
            groups = _groups(zip(frames, tools))
            keys = None
        else:
            keys = [key(ext) for ext in exts]
            groups = _groups(zip(keys, frames, tools))
        if len(groups) == 1:
            ((*_, frame, tool), rows), = groups.items()
            return self.resolver(None if keys is None else exts[0]).flanges([frame], poses, [tool])
        out = np.zeros((len(frames), 4, 4))
        for (*_, frame, tool), rows in groups.items():
            rows = np.array(rows)
            out[rows] = self.resolver(None if keys is None else exts[rows[0]]).flanges([frame], poses[rows], [tool])
        return out


def _groups(keys) -> dict:
    """key -> the positions holding it, in order of first appearance."""
    groups: dict = {}
    for r, k in enumerate(keys):
        rows = groups.get(k)
        if rows is None:
            groups[k] = [r]
        else:
            rows.append(r)
    return groups


def _arc_fraction(start, aux, end) -> float:
    """How far along the arc start -> aux -> end the auxiliary point lies (by angle; 0.5 when the
    points are not a circle)."""
    a, b = np.asarray(aux) - np.asarray(start), np.asarray(end) - np.asarray(start)
    normal = np.cross(a, b)
    nn = float(normal @ normal)
    if nn < 1e-18:
        return 0.5
    centre = np.asarray(start) + (np.cross(normal, a) * (b @ b) + np.cross(b, normal) * (a @ a)) / (2 * nn)
    u, v = np.asarray(start) - centre, np.asarray(aux) - centre
    w = np.asarray(end) - centre
    axis = normal / np.sqrt(nn)

    def angle(x):
        return float(np.arctan2(axis @ np.cross(u, x), u @ x)) % (2 * np.pi)

    total = angle(w) or 2 * np.pi
    return min(max(angle(v) / total, 0.0), 1.0)


# -- targets ----------------------------------------------------------------------------------


def _items(program: Program, cell: Cell, robot, at: _Mechanisms) -> tuple[list[TargetSolution], list[Issue]]:
    items: list[TargetSolution] = []
    issues: list[Issue] = []
    resolve = program.resolve
    append, fixed_axes = items.append, not at.axes
    for i, ins in enumerate(program.instructions):
        if fixed_axes and (type(ins) is Ptp or type(ins) is Lin):  # the usual move: one point, its own frame
            ref = ins.target
            target = resolve(ref)
            if isinstance(target, CartesianTarget):
                append(TargetSolution(i, 0, target, ref.name if isinstance(ref, PointRef) else None, ins.tool,
                                      target.frame, target.pose))
                continue
        refs = targets_of(ins)
        if not refs:
            continue
        resolved = [resolve(t) for t in refs]
        path = isinstance(ins, (Lin, Circ, Spline))
        frame = None  # a path move's points are written in the frame of its last Cartesian point
        if path:
            last = resolved[-1]
            frame = last.frame if isinstance(last, CartesianTarget) else \
                next((t.frame for t in reversed(resolved) if isinstance(t, CartesianTarget)), WORLD)
        for k, (ref, target) in enumerate(zip(refs, resolved)):
            ext = at.at_slot.get((i, k), at.at_move.get(i)) if at.axes else None
            point = ref.name if isinstance(ref, PointRef) else None
            if not isinstance(target, JointTarget) and (not path or frame == target.frame):  # the usual case
                items.append(TargetSolution(i, k, target, point, ins.tool, target.frame, target.pose, ext=ext))
                continue
            item = TargetSolution(i, k, target, point, ins.tool, ext=ext)
            if isinstance(target, JointTarget):
                item.joints_sim = np.array(target.joints, dtype=float)
                if path:
                    item.frame = frame
                    item.pose = at.tcp_in(frame, item.joints_sim, ins.tool, item.ext)
                    item.converted = "joint target on a path move, written as its Cartesian pose"
            else:
                item.frame = frame if path else target.frame
                item.pose = target.pose
                if item.frame != target.frame:
                    item.pose = at.express(target.pose, target.frame, item.frame, item.ext)
                    item.converted = f"expressed in {item.frame}, the frame of the move's target"
            items.append(item)
        if at.axes and isinstance(ins, Circ) and len(refs) == 2:
            _aux_ext(items[-2], items[-1], items[:-2], at)
    return items, issues


def _aux_ext(aux: TargetSolution, end: TargetSolution, before: list[TargetSolution], at: _Mechanisms) -> None:
    """The external axes at a CIRC's auxiliary point: between the values at its start and target
    (the coordinated move turns them with the path fraction), in proportion to its angle on the arc."""
    start_ext, previous = at.before(aux.index), before[-1] if before else None
    if previous is None or end.pose is None or aux.pose is None:
        aux.ext = start_ext + 0.5 * (end.ext - start_ext)
        return
    start = previous.pose if previous.frame == end.frame and previous.pose is not None else None
    if start is None and previous.joints_sim is not None:
        start = at.tcp_in(end.frame, previous.joints_sim, previous.tool, previous.ext)
    fraction = 0.5 if start is None else _arc_fraction(start.position, aux.pose.position, end.pose.position)
    aux.ext = start_ext + fraction * (end.ext - start_ext)


def _matrices(positions, rotations) -> np.ndarray:
    T = np.zeros((len(positions), 4, 4))
    T[:, :3, :3] = rotations
    T[:, :3, 3] = positions
    T[:, 3, 3] = 1.0
    return T


# -- the simulated solution -------------------------------------------------------------------


def _solve_simulated(program, robot, solver, items, cart, flange, trajectory, issues) -> None:
    """The simulated solution of every Cartesian target: the taught joints_hint picks the nearest
    solution; else the planner's solution at the target's slot (Trajectory.solutions) picks the
    nearest one with the planner's configuration code (at a CIRC's auxiliary point the planner has
    the path's orientation, the file the point's own); otherwise the solution nearest the previous
    target's."""
    n = len(cart)
    seeds = np.zeros((n, robot.dof))
    seeded = np.zeros(n, bool)
    wanted = np.full(n, ANY)
    planned = _trajectory_seeds(trajectory, program, robot.dof) if trajectory is not None else {}
    known = np.zeros(n, bool)
    for r, t in enumerate(cart):
        if t.joints_sim is not None:
            known[r] = True
            continue
        target = t.target
        if target.joints_hint is not None:
            seeds[r], seeded[r] = target.joints_hint, True
        elif planned and (t.index, t.slot) in planned:
            seeds[r], wanted[r] = planned[(t.index, t.slot)]
            seeded[r] = True
        elif isinstance(target, CartesianTarget) and target.branch:
            wanted[r] = branch_code(target.branch)
    if solver.batched:
        cands = solver.candidates(flange, np.where(seeded, seeds[:, solver.hint_axis], 0.0))

        def solve_rows(rows, s):
            if 2 * len(rows) < n:
                return solver.select(cands.take(rows), s, Constraints(wanted[rows]))
            # most rows (a round after the first changes nearly all seeds): all of them, without
            # copying their solutions; each row is chosen on its own, the others' answers are dropped
            every = np.zeros((n, robot.dof))
            every[rows] = s
            q, ok, code = solver.select(cands, every, Constraints(wanted))
            return q[rows], ok[rows], code[rows]
    else:
        solve_rows = lambda rows, s: solver.solve(flange[rows], s, Constraints(wanted[rows]))  # noqa: E731
    solved = np.zeros((n, robot.dof))
    found = np.zeros(n, bool)
    codes = np.full(n, ANY)
    rows = np.flatnonzero(seeded)
    if len(rows):
        solved[rows], found[rows], codes[rows] = solve_rows(rows, seeds[rows])
        for r in rows:
            hint = cart[r].target.joints_hint
            if hint is not None and found[r] and np.max(np.abs(solved[r] - hint)) > HINT_TOLERANCE:
                issues.append(_issue(program, cart[r], "warning", "hint_mismatch",
                                     "its joints_hint is not a solution of its pose; the nearest solution is used"))
    start = np.asarray(robot.home, dtype=float)
    if planned:  # the joints at the first planned move's end
        first = min(i for i, _ in planned)
        start = planned[(first, max(k for i, k in planned if i == first))][0]
    _solve_chained(items, cart, solved, found, codes, ~seeded & ~known, start, solve_rows,
                   walk=not solver.batched)
    for r, (t, ok, q, code) in enumerate(zip(cart, found.tolist(), solved, codes.tolist())):
        if t.joints_sim is not None:
            t.code = None
        elif ok:
            t.joints_sim, t.code = q, code
        else:
            why = "no solution with the taught configuration" if wanted[r] != ANY else "the pose is out of reach"
            issues.append(_issue(program, t, "error", "reach", f"no joint solution ({why})"))


def _solve_chained(items, cart, solved, found, codes, chained, start, solve_rows, passes: int = 30,
                   walk: bool = False) -> None:
    """Targets solved nearest the previous target's solution, as a planner walks the program.

    Sequential by definition, but batched: solve every chained target from its predecessor's
    current solution and repeat until nothing changes. The fixed point satisfies the same
    recurrence as the sequential walk, so it is the same answer; after `passes` rounds the rest is
    walked one by one from the first target that still changed. A round solves again only the
    targets whose predecessor changed (the others would give what they have). With `walk` (a
    solver that takes the points one by one anyway, where every round costs a whole walk) the
    program is walked from its first target at once.
    """
    # The joints each position in `items` leaves (a found Cartesian solution, a joint target's
    # joints), the last row standing for `start`; each chained row takes the nearest one before it.
    left = np.zeros((len(items) + 1, len(start)))
    has = np.zeros(len(items), bool)
    if len(cart) == len(items):  # every target Cartesian: cart is items, row r at position r
        order, joints = range(len(items)), [None] * len(items)
        rows = np.flatnonzero(chained)
        at_cart = cart_rows = np.arange(len(items))
        before = rows - 1  # the position just before each chained row
    else:
        row = {id(t): r for r, t in enumerate(cart)}
        order = [row.get(id(t)) for t in items]  # None: a joint target (known joints)
        joints = [t.joints_sim for t in items]
        rows = np.array([r for r in order if r is not None and chained[r]], dtype=int)
        at_cart = np.array([p for p, r in enumerate(order) if r is not None], dtype=int)
        cart_rows = np.array([r for r in order if r is not None], dtype=int)
        for p, (r, q) in enumerate(zip(order, joints)):
            if r is None and q is not None:
                left[p], has[p] = q, True
        position = {r: p for p, r in enumerate(order) if r is not None}
        before = np.array([position[r] for r in rows], dtype=int) - 1
    if not len(rows):
        return
    left[-1] = start
    steps = np.arange(len(items))

    def predecessors() -> np.ndarray:
        left[at_cart] = solved[cart_rows]
        has[at_cart] = found[cart_rows]
        last = np.maximum.accumulate(np.where(has, steps, -1))  # -1: none yet, i.e. start
        return left[np.where(before >= 0, last[np.maximum(before, 0)], -1)]

    if walk:
        _walk(order, joints, solved, found, codes, chained, start, solve_rows, rows[0])
        return
    seeds = np.tile(start, (len(rows), 1))
    solved[rows], found[rows], codes[rows] = solve_rows(rows, seeds)
    changed = np.zeros(len(rows), bool)
    for _ in range(passes):
        wanted = predecessors()
        dirty = np.flatnonzero(np.any(wanted != seeds, axis=1))
        changed[:] = False
        if not len(dirty):
            return
        sub = rows[dirty]
        before_q, before_ok = solved[sub].copy(), found[sub].copy()
        seeds[dirty] = wanted[dirty]
        solved[sub], found[sub], codes[sub] = solve_rows(sub, seeds[dirty])
        changed[dirty] = (found[sub] != before_ok) | (found[sub] & np.any(np.abs(solved[sub] - before_q) > 1e-12,
                                                                           axis=1))
        if not changed.any():
            return
    _walk(order, joints, solved, found, codes, chained, start, solve_rows, rows[int(np.argmax(changed))])


def _walk(order, joints, solved, found, codes, chained, start, solve_rows, first) -> None:
    """The slow walk: the chained targets from row `first` on, one by one, each from the last
    solution before it (`order`: each item's row, None for a joint target with `joints`)."""
    previous, walking = start, False
    for r, q in zip(order, joints):
        if r is not None:
            walking = walking or r == first
            if walking and chained[r]:
                q_r, ok, code = solve_rows(np.array([r]), previous[None, :])
                solved[r], found[r], codes[r] = q_r[0], ok[0], code[0]
            q = solved[r] if found[r] else None
        previous = previous if q is None else q


def _trajectory_seeds(trajectory, program, dof: int) -> dict[tuple[int, int], tuple[np.ndarray, int]]:
    """(instruction, slot) -> (joints, branch code or ANY) the planner took there
    (`Trajectory.solutions`; olp's planners, the external-axes one included, record every slot).
    Moves it has no slots of but a last target (`target_joints`, from another planner) give that,
    without a code; a trajectory without either the last joint sample of each instruction."""
    taken = getattr(trajectory, "target_joints", None) or {}
    planned = getattr(trajectory, "solutions", None) or {}
    if not taken and not planned:
        taken = _last_samples(trajectory, dof)
    last = {i: len(targets_of(ins)) - 1 for i, ins in enumerate(program.instructions)}
    out = {(int(i), last[int(i)]): (np.asarray(q, dtype=float), ANY) for i, q in taken.items()
           if last.get(int(i), -1) >= 0}
    out.update({(int(i), int(k)): (np.asarray(s.joints, dtype=float), int(s.code)) for (i, k), s in planned.items()})
    return out


def _last_samples(trajectory, dof: int) -> dict[int, np.ndarray]:
    index = None
    for name in ("instruction", "instructions", "instruction_index"):
        if hasattr(trajectory, name):
            index = np.asarray(getattr(trajectory, name))
            break
    q = np.asarray(getattr(trajectory, "q", None), dtype=float)
    if index is None or q.ndim != 2 or q.shape[1] != dof or len(index) != len(q):
        raise TypeError("a trajectory needs q (samples x axes) and instruction (one index per sample)")
    seeds = {}
    for sample, i in enumerate(index):
        if i is not None and int(i) >= 0:
            seeds[int(i)] = q[sample]
    return seeds


# -- the solution of the pose as written --------------------------------------------------------


def _solve_written(program, at: _Mechanisms, solver, codec, cart, positions, quats, issues) -> None:
    values = codec.encode(positions, quats)
    texts, numbers = fixed_rows_read(values, codec.decimals, codec.min_decimals)  # as written, as read back
    written = codec.decode(numbers)
    flange = at.flanges(cart, written)
    home = solver.robot.home
    seeds, wanted = [], []  # per point: the seed (None: not simulated), the wanted code
    for t in cart:
        q = t.joints_sim
        if q is not None and t.code is None:  # a joint target on a path move
            t.code = branch_code(solver.robot.branch(q))
        seeds.append(q), wanted.append(t.code)
    sim = np.array([q is not None for q in seeds], dtype=bool)
    if not sim.all():
        seeds = [home if q is None else q for q in seeds]
        wanted = [code if simulated else ANY for simulated, code in zip(sim.tolist(), wanted)]
    seeds, wanted = np.array(seeds, dtype=float), np.array(wanted)
    q, found, codes = solver.solve(flange, seeds, Constraints(wanted))
    good = sim & found
    flags = iter(solver.flags_batch(q[good], codes[good]))
    moved = np.max(np.abs(q - seeds), axis=1)
    far = (moved > WRITTEN_TOLERANCE).tolist()
    for r, (t, text, simulated, ok, joints) in enumerate(zip(cart, texts, sim.tolist(), found.tolist(), q)):
        t.text = text
        if not simulated:
            continue
        if not ok:
            issues.append(_issue(program, t, "error", "rounding",
                                 "rounded to the file's precision it has no solution on its branch"))
            continue
        t.joints, t.flags = joints, next(flags)
        if far[r]:
            axis = solver.robot.axis_names[int(np.argmax(np.abs(q[r] - t.joints_sim)))]
            issues.append(_issue(
                program, t, "warning", "singularity",
                f"rounded to the file's precision, {axis} moves by {np.degrees(moved[r]):.3f} deg: "
                "the point is next to a singularity, the controller may turn the wrist differently"))


def configuration_changes(program: Program, solution: Solution) -> list[Issue]:
    """Path moves whose targets lie on another branch than where the move starts: the arm would
    pass a singularity on the way, which a controller refuses (KUKA keeps S on LIN and CIRC;
    ABB stops with ConfL \\On)."""

    out, previous, flagged = [], None, set()
    for t in solution.items:
        code = t.code
        if code is None and t.joints_sim is not None:
            code = branch_code(solution.robot.branch(t.joints_sim))
        ins = program.instructions[t.index]
        if (isinstance(ins, (Lin, Circ, Spline)) and code is not None and previous is not None
                and code != previous and t.index not in flagged):
            flagged.add(t.index)
            a, b = code_branch(previous), code_branch(code)
            out.append(_issue(program, t, "warning", "configuration_change",
                              f"the arm changes configuration along this path move ({a.shoulder}/{a.elbow}/"
                              f"{a.wrist} -> {b.shoulder}/{b.elbow}/{b.wrist}): it passes a singularity, which the "
                              "controller will not do on a path move (KUKA keeps S on LIN/CIRC, ABB stops with "
                              "ConfL \\On); the simulation and the robot part ways here"))
        previous = code if code is not None else previous
    return out


def _issue(program: Program, t: TargetSolution, severity: str, kind: str, text: str) -> Issue:
    name = t.point or f"target {t.slot + 1}"
    ins = program.instructions[t.index]
    return Issue(severity, kind, f"{label(program, t.index)} {name}: {text}", t.index,
                 source=getattr(ins, "source", None))


def describe(program: Program, t: TargetSolution) -> str:
    return f"{label(program, t.index)} {t.point or f'target {t.slot + 1}'}"
