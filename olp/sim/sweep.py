"""Collisions along a joint path without stepping over any: conservative advancement, pair by pair.

Each checked pair is measured at some time t: its clearance d, exactly (PyBullet, within `reach`)
or as a lower bound (the gap between bounding boxes). Until the bound on how far its bodies can
move relative to each other (`olp.sim.bounds`, summed along the path, joints linear between
samples) reaches the distance from d to the next level that matters, the pair cannot have crossed
that level, so it is not measured again before then: from clear, the clearance margin; from too
near, contact (in steps of at most `near_step`, which also finds the closest pass); in contact,
only the end is wanted, coarsely. Pairs are measured when due, and at one state several that will
soon be due. A new contact is bisected back to its first moment, and its deepest moment is found
by a Lipschitz search over the contact (`olp.sim.deepest`). Every pair advances by at least
`min_motion` and the sweep by at least `min_step`, so it always ends; a contact shallower than
`min_motion` can be missed.

A tool is measured against its process partners (`process_partners`: the workpiece, the part it
picks; `olp.sim.partners`) without its process zone (`tcp_zone` around the TCP, cut out of its
geometry by `olp.sim.zone`): its contacts there are the work, and its clearance there would hold
the steps small all along a seam. Against every other body the whole tool counts.

What the path alone gives (its moving frames, the motion bounds along it, each phase's setup) and
each contact's deepest moment are kept on the World (`World.memo`), under keys that hold
everything they depend on: a check of the same path again reads them instead of working them out.

The bookkeeping of each state (which pairs are due, their box gaps, the distance queries, the due
times of pairs that stay clear) is compiled where the kernel is built (`olp.sim.native`,
olp/sim/_sweepkernel.c: `_kernel_phase`), with the same numbers; pairs coming near or into contact,
and those near or in contact, are settled here (`_settle`). The Python code is the reference.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import dataclass, field
from operator import itemgetter

import numpy as np

from olp.robot.batch import moving_frames, segment_frames
from olp.sim.bounds import arm_bounds, local_sphere, rigid_steps, turn_angles
from olp.sim import native
from olp.sim.boxes import FEW, PhaseBoxes
from olp.sim.deepest import deepest
from olp.sim.path import JointPath
from olp.sim.world import MARGIN, Pair, World

CLEAR, NEAR, CONTACT = 0, 1, 2
EARLY = 0.5  # a pair may be measured this fraction of its period early
BATCH = 40  # due times of this many pairs or more are found in one numpy search
MEMO_SIZE = 512  # entries kept in World.memo
PATH_MEMO = "swept path"  # World.memo's entry for the path swept last (`_derived`)


@dataclass(frozen=True)
class SweepOptions:
    clearance: float = 0.002  # m: closer than this is a clearance warning
    touch: float = 1e-4  # m: penetration up to this counts as touching, not as a collision
    reach: float = 0.1  # m: the farthest a pair is measured exactly (beyond: by bounding boxes)
    reach_concave: float = 0.04  # m: the same against triangle meshes (dearer with distance)
    min_reach: float = 0.005  # m: the nearest a pair is measured to, and how far beyond its last clearance
    min_reach_concave: float = 0.001  # m: the same against triangle meshes, but at least this beyond the
    # pair's margin (a lower bound within it would count as too near). A query there works out every
    # piece within reach: a torch 3 mm off a weldment costs 1.8x as much measured to 8 mm as to 4 mm,
    # and the longer reach buys no longer steps (due within 1 mm of motion)
    min_motion: float = 5e-5  # m: the least a pair is advanced by
    contact_step: float = 0.002  # m: a pair in contact is advanced by at least this
    near_step: float = 0.0005  # m: a pair nearer than the clearance is advanced by at most this
    min_step: float = 1e-4  # s: the least the sweep advances by
    bisection: float = 1e-4  # s: first contacts are located to this
    tcp_zone: float = 0.005  # m: a tool touching a process partner within this of its TCP is the process
    # bodies the zone exempts; None: the checks take the program's (olp.sim.partners), a bare sweep none
    process_partners: frozenset | None = None
    # (the zone is a polytope inscribed in this ball, olp.sim.zone: a contact a little nearer
    # than this may still count; one farther never is left out)
    rest_depth: float = 0.001  # m: how deep a part may sit on what it is picked from or placed on
    depth_tolerance: float = 2.5e-5  # m: a collision's reported depth is within this of its deepest


@dataclass(frozen=True)
class Phase:
    """A stretch of the path with the same parts gripped: `grip`/`release` happen at t0; `allowed`
    pairs are not checked, `resting` pairs may touch (part on the surface it is picked from or
    placed on) but not penetrate beyond `rest_depth`."""

    t0: float
    t1: float
    grip: tuple[str, ...] = ()
    release: tuple[str, ...] = ()
    allowed: frozenset = frozenset()
    resting: frozenset = frozenset()


@dataclass
class Episode:
    """A stretch of time a pair spent in contact (kind 'collision') or too near ('clearance')."""

    pair: Pair
    kind: str
    start: float
    end: float
    distance: float  # the worst seen: deepest penetration (negative) or smallest clearance
    time: float  # when the worst was seen
    point: np.ndarray = field(repr=False)  # world point on pair.a at the worst


@dataclass
class SweepResult:
    episodes: list[Episode]
    states: int  # joint positions evaluated
    queries: int  # pair distance queries


FRAME_CHUNK = 8192  # path samples whose moving frames are computed at once (a cancel is looked at between)


def _moving_frames(chain, q: np.ndarray, progress, t0: float):
    """`moving_frames` of the whole path, (N, 3, 3) rotations and (N, 3) origins per joint, in
    chunks with a progress report (time `t0`) before each."""
    if progress is None or len(q) <= FRAME_CHUNK:
        return moving_frames(chain, q)
    parts = []
    for start in range(0, len(q), FRAME_CHUNK):
        progress(t0)
        parts.append(moving_frames(chain, q[start:start + FRAME_CHUNK]))
    joints = range(len(parts[0][0]))
    return ([np.concatenate([part[0][j] for part in parts]) for j in joints],
            [np.concatenate([part[1][j] for part in parts]) for j in joints])


def sweep(world: World, path: JointPath, phases, options: SweepOptions = SweepOptions(),
          progress=None) -> SweepResult:
    """Run conservative advancement over `phases` (contiguous, in time order)."""
    return _Sweeper(world, path, options, progress).run(phases)


class _Sweeper:
    def __init__(self, world: World, path: JointPath, options: SweepOptions, progress):
        if len(path.t) < 2:  # a path that is one state: hold it
            path = JointPath(np.repeat(path.t, 2), np.repeat(path.q, 2, axis=0), np.repeat(path.instruction, 2))
        self.world, self.path, self.o, self.progress = world, path, options, progress
        self.bounds = arm_bounds(world.robot)
        self.link_points = self.bounds.link_points()
        self.steps = np.abs(np.diff(path.q, axis=0))  # |dq| per sample interval
        # what the path alone gives (moving frames, motion bounds), kept on the World (`_derived`)
        self.derived = _derived(world, path)
        self.home_frames = segment_frames(world.robot.chain, np.zeros((1, world.robot.dof)))  # q = 0
        self.times = path.t.tolist()
        self.t_array = path.t
        # per phase: bound key -> cumulative list, its id -> the same as an array
        self._cumulative: dict = {}
        self._arrays: dict = {}
        self._whole: dict = self.derived["whole"]  # bound key -> its cumulative array along the whole path
        self._turns: dict = self.derived["turns"]  # segment -> per-interval quantities of its frame (`_summed`)
        self._carried: dict = {}  # pair -> its state at the end of the last phase
        self.episodes: list[Episode] = []
        self.states = self.queries = 0
        self._tally = np.zeros(1, dtype=np.int64)  # distance queries of the compiled steps (`_kernel_phase`)
        self.kernel = None  # those of the phase being swept

    @property
    def frames(self):
        """`moving_frames` of the whole path, per joint (computed when a motion bound first needs them)."""
        if "frames" not in self.derived:
            path = self.path
            self.derived["frames"] = _moving_frames(self.world.robot.chain, path.q, self.progress, float(path.t[0]))
        return self.derived["frames"]

    def run(self, phases) -> SweepResult:
        self.world.reset()  # parts where the cell puts them, none gripped
        end = None
        for phase in phases:
            self._phase(phase)
            end = phase.t1
            if self.progress is not None:  # the phase's tail (closest passes, contacts) is done
                self.progress(end)
        for state in self._carried.values():
            if state[3] is not None:
                state[3].end = end
                self.episodes.append(state[3])
        return SweepResult(_merged(self.episodes), self.states, self.queries + int(self._tally[0]))

    # -- one phase ---------------------------------------------------------------------------

    def _phase(self, phase: Phase) -> None:
        world, o = self.world, self.o
        if self.progress is not None:  # a cancel is looked at in progress reports: one per setup step
            self.progress(phase.t0)
        self._set(phase.t0)
        for part in phase.release:
            world.release(part)
        for part in phase.grip:
            world.grip(part)
        pairs, rest = self._pairs_of(phase)
        if self.progress is not None:  # the pairs without process zones may take a moment, once per World
            self.progress(phase.t0)
        self.pairs = pairs
        times, last = self.times, len(self.times) - 1
        self.t0 = phase.t0
        self.i0 = max(min(bisect_right(times, phase.t0), last) - 1, 0)  # the samples _set uses
        self.i1 = max(min(bisect_right(times, phase.t1), last), self.i0 + 1)
        self.phase_times = times[self.i0:self.i1 + 1]
        # what the phase's pairs and the path give (margins, bounds and their stacked matrix, reaches,
        # the pairs' keys), kept with the path's derived quantities (`_derived`): a warm check reads them
        key = ("setup", phase.t0, phase.t1, o, tuple(sorted(world.gripped.items())),
               tuple(sorted(world.part_poses.items())))
        kept = self.derived["setups"].get(key)
        if kept is None or kept[0] is not pairs:
            kept = self.derived["setups"][key] = (pairs, self._setup(pairs, rest))
        self._setup_key, self._setup_kept = key, kept
        (self.margin, self.contact, self.cumulative, self._cumulative, self._arrays, self.max_reach, self.beyond,
         self.min_reach, keys, self.row, self.matrix, self.spacing, self.flat, self.margin_array) = kept[1]
        n = len(pairs)
        self.due = np.full(n, phase.t0)
        self.last = np.full(n, phase.t0)
        self.status, self.reach = np.full(n, CLEAR), np.array(self.max_reach, dtype=float)
        self.open: list[Episode | None] = [None] * n
        if self.progress is not None:
            self.progress(phase.t0)
        self.boxes = self._phase_boxes(pairs)
        if self.progress is not None:
            self.progress(phase.t0)
        fresh = []
        self.left = np.full(n, np.nan)  # budget (m) left at the phase's last sample, if due later
        self.kernel = self._kernel_phase() if n else None  # the compiled steps of this phase, if built
        kept, states = [], []
        for k, key in enumerate(keys):  # a pair that goes on unchanged keeps its state
            state = self._carried.pop(key, None)
            if state is None:
                fresh.append(k)
            else:
                kept.append(k)
                states.append(state)
        if kept:
            due, last, status, opened, reach, left = zip(*states)
            self.due[kept], self.last[kept], self.status[kept], self.reach[kept] = due, last, status, reach
            for k, episode in zip(kept, opened):
                self.open[k] = episode
            later = [(k, budget) for k, budget in zip(kept, left) if budget == budget]
            if later:  # due after the last phase: the budget left from here on
                ks, budgets = [k for k, _ in later], [budget for _, budget in later]
                if self.kernel is None or self.kernel.dues(ks, budgets, phase.t0, self._index) is None:
                    self.due[ks] = self._dues(ks, phase.t0, budgets)
        self._update_many(np.array(fresh, dtype=int), phase.t0, True)
        now = phase.t0
        least = np.minimum.reduce  # (the ufunc itself: no wrapper per state)
        step = None if self.kernel is None else self.kernel.step
        while n:
            nxt = float(least(self.due))
            if nxt >= phase.t1:
                break
            nxt = min(max(nxt, now + o.min_step), phase.t1)
            self._set(nxt)
            # measure now whatever is due, and what would fall due within its last half period,
            # so that one state serves several pairs
            slow = None if step is None else step(nxt, self._index, *self.world._flange)
            if slow is None:
                soon = ((1.0 - EARLY) * self.due + EARLY * self.last <= nxt) & np.isnan(self.left)
                self._update_many(soon.nonzero()[0], nxt, False)
            else:  # the compiled step did the few pairs due (`_update_few`) but these
                for k, distance, point in slow:
                    self._settle(k, nxt, False, distance, point)
            now = nxt
            if self.progress is not None:
                self.progress(now)
            if now >= phase.t1:
                break
        near = [k for k in range(n) if self.status[k] != CLEAR and self.last[k] < phase.t1]
        if near:  # the phase may end at a pair's closest pass
            self._set(phase.t1)
            for k in near:
                self._update(k, phase.t1, False)
        for k in range(n):  # contacts going on into the next phase: their deepest in this one
            if self.open[k] is not None and self.open[k].kind == "collision":
                self._set(phase.t1)
                self._deepen(k, self.open[k], phase.t1)
        for state in self._carried.values():  # pairs that ended with the last phase
            if state[3] is not None:
                state[3].end = phase.t0
                self.episodes.append(state[3])
        due, last, status, reach, left = (a.tolist() for a in (self.due, self.last, self.status, self.reach, self.left))
        self._carried = {key: (due[k], last[k], status[k], self.open[k], reach[k], left[k])
                         for k, key in enumerate(keys)}

    def _kernel_phase(self):
        """The compiled bookkeeping of this phase (`olp.sim.native`'s `Phase`), None without the
        kernel: `step(now, j, position, quaternion)` does a state's `_update_many` of the few pairs
        due (at most FEW), `settle(ks, gaps, now, j, BATCH)` that of many whose box gaps numpy
        found, `dues(ks, budgets, now, j)` is `_dues`; the pairs measured that come near or into
        contact, or were near or in contact, are given back for `_settle`. Each says None where the
        Python code is to do the work (more than FEW due; a state not between the phase's samples)."""
        kernel = native.kernel
        if kernel is None:
            return None
        *boxes, link_args = self.boxes.kernel_arrays()
        # the pairs' own arrays, kept with the phase's setup
        kept = self.derived["kernel"].get(self._setup_key)
        if kept is None or kept[0] is not self._setup_kept:
            ids = np.array([(p.a.uid, p.b.uid, p.a.index, p.b.index) for p in self.pairs],
                           dtype=np.int64).reshape(-1, 4)
            kept = self.derived["kernel"][self._setup_key] = (self._setup_kept, ids, *(
                np.array(values, dtype=float) for values in (self.contact, self.max_reach, self.beyond, self.min_reach)))
        world = self.world
        arrays = (*boxes, self.due, self.last, self.left, self.reach, self.status, self.margin_array, self.matrix,
                  self.row, self.t_array, *kept[1:], self._tally)
        return kernel.Phase(arrays, link_args, world.p.getAABB, world.p.getClosestPoints,
                            {"physicsClientId": world.client}, self.i0, self.i1, EARLY, self.o.min_motion, FEW,
                            MARGIN)

    def _setup(self, pairs: list[Pair], rest: list[bool]) -> tuple:
        """What the phase's pairs need from the path and the options (`_phase` unpacks it)."""
        o = self.o
        self.margin = [-o.rest_depth if r else o.clearance for r in rest]
        self.contact = [-o.rest_depth if r else -o.touch for r in rest]
        self._cumulative, self._arrays = {}, {}
        bound_keys = [self._bound_key(p) for p in pairs]
        self.cumulative = [self._pair_cumulative(p, key) for p, key in zip(pairs, bound_keys)]
        max_reach = [o.reach_concave if p.a.concave or p.b.concave else o.reach for p in pairs]
        beyond = [o.min_reach_concave if p.a.concave or p.b.concave else o.min_reach for p in pairs]
        min_reach = [min(max(b, m + o.min_reach_concave), r) for b, m, r in zip(beyond, self.margin, max_reach)]
        self._stack_cumulative()
        keys = [(_ids(p), self.margin[k], self.contact[k], bound_keys[k]) for k, p in enumerate(pairs)]
        return (self.margin, self.contact, self.cumulative, self._cumulative, self._arrays, max_reach, beyond,
                min_reach, keys, self.row, self.matrix, self.spacing, self.flat, self.margin_array)

    def _pairs_of(self, phase: Phase) -> tuple[list[Pair], list[bool]]:
        """The pairs to measure in `phase` and whether each may rest on the other; kept on the
        World (they depend only on what is gripped and on the options)."""
        world, o = self.world, self.o
        partners = o.process_partners or frozenset()
        key = ("pairs", frozenset(world.gripped), phase.allowed, phase.resting, o.tcp_zone, partners)
        known = world.memo.get(key)
        if known is None:
            # a tool against its process partners: without its process zone (olp.sim.zone)
            pairs = [q for p in world.pairs(phase.allowed) for q in world.zone_free(p, o.tcp_zone, partners)]
            resting = {frozenset(x) for x in phase.resting}
            known = world.memo[key] = (pairs, [frozenset(p.bodies) in resting for p in pairs])
        return known

    def _phase_boxes(self, pairs: list[Pair]) -> PhaseBoxes:
        """PhaseBoxes of `pairs`, kept on the World while the fixed bodies stay where they are
        and the gripped parts are held the same way (its moving boxes are refreshed per state)."""
        world = self.world
        key = ("boxes", tuple(map(_ids, pairs)), tuple(sorted(world.gripped.items())),
               tuple(sorted(world.part_poses.items())))
        boxes = world.memo.get(key)
        if boxes is None:
            if len(world.memo) > MEMO_SIZE:  # (an edited program may leave its parts elsewhere each time)
                world.memo.clear()
            boxes = world.memo[key] = PhaseBoxes(world, pairs)
        return boxes

    def _set(self, time: float, member=None) -> None:
        """The state at `time`; with `member`, only as far as measuring that member needs
        (World.set_joints_for: the next full _set puts everything else in place)."""
        t, j = self.times, min(max(bisect_right(self.times, time), 1), len(self.times) - 1)
        s = 0.0 if t[j] <= t[j - 1] else min(max((time - t[j - 1]) / (t[j] - t[j - 1]), 0.0), 1.0)
        q0, q1 = self.path.q[j - 1], self.path.q[j]
        q = q0 + s * (q1 - q0)  # joint-linear between samples
        if member is None:
            self.world.set_joints(q)
        else:
            self.world.set_joints_for(q, member)
        self.states += 1
        self._index = j

    # -- pairs -------------------------------------------------------------------------------

    def _update_many(self, ks: np.ndarray, time: float, first: bool) -> None:
        """`_update` of pairs `ks` at the current state. Pairs clear before and whose boxes are
        farther apart than their reach stay clear: those go in one batch, without PyBullet."""
        if len(ks) == 0:
            return
        if len(ks) <= FEW:  # the usual state: a few pairs due, in plain Python (the same arithmetic)
            self._update_few(ks.tolist(), time, first)
            return
        gaps = self.boxes.gaps_of(ks)
        settled = None if self.kernel is None else self.kernel.settle(ks, gaps, time, self._index, BATCH)
        if settled is not None:  # compiled: what follows, the pairs that need _settle given back
            slow, fast, budgets = settled
            for k, distance, point in slow:
                self._settle(k, time, first, distance, point)
            if fast is not None:  # many clear: numpy's search
                fast = np.array(fast, dtype=int)
                self.last[fast] = time
                self.due[fast] = self._due_many(fast, time, np.array(budgets))
            return
        fast = (self.status[ks] == CLEAR) & (gaps >= self.reach[ks]) & (gaps >= self.margin_array[ks])
        for k, gap in zip(ks[~fast].tolist(), gaps[~fast].tolist()):
            self._update(k, time, first, gap)
        ks = ks[fast]
        if len(ks):
            self.last[ks] = time
            budget = np.maximum(gaps[fast] - self.margin_array[ks], self.o.min_motion)
            if len(ks) >= BATCH:
                self.due[ks] = self._due_many(ks, time, budget)
            else:  # (numpy's overhead outweighs the loop)
                self.due[ks] = self._dues(ks.tolist(), time, budget.tolist())

    def _update_few(self, ks: list[int], time: float, first: bool) -> None:
        """`_update_many` of a few pairs, where numpy's per-call cost would be most of the work."""
        gaps = self.boxes.few_gaps(ks)
        status, reach, margin, min_motion = self.status, self.reach, self.margin, self.o.min_motion
        fast, budgets, slow = [], [], []
        for k, gap in zip(ks, gaps):
            if status[k] == CLEAR and gap >= reach[k] and gap >= margin[k]:
                fast.append(k)
                budgets.append(max(gap - margin[k], min_motion))
            else:
                slow.append((k, gap))
        for k, gap in slow:
            self._update(k, time, first, gap)
        if fast:
            self.last[fast] = time
            self.due[fast] = self._dues(fast, time, budgets)

    def _update(self, k: int, time: float, first: bool, gap: float | None = None) -> None:
        distance, point = self._measure(k, gap)
        self._settle(k, time, first, distance, point)

    def _settle(self, k: int, time: float, first: bool, distance: float, point) -> None:
        """Pair k measured at `time`: its status, episodes and next due time."""
        contact, margin = self.contact[k], self.margin[k]
        status = CONTACT if distance < contact else NEAR if distance < margin else CLEAR
        old = self.status[k]
        if status != old:
            episode = self.open[k]
            if episode is not None and not (old == NEAR and status == CONTACT):
                episode.end = time
                if episode.kind == "collision":
                    self._deepen(k, episode, time)
                self.episodes.append(episode)
                self.open[k] = None
            if status == CONTACT:
                start = time if first else self._first_contact(k, self.last[k], time)
                self.open[k] = Episode(self.pairs[k], "collision", start, time, distance, time, point)
            elif status == NEAR:
                self.open[k] = Episode(self.pairs[k], "clearance", time, time, distance, time, point)
            self.status[k] = status
        episode = self.open[k]
        if episode is not None and distance < episode.distance:
            episode.distance, episode.time, episode.point = distance, time, point
        self.last[k] = time
        # how far the pair may move before the next level that matters could be crossed: the
        # margin when clear, contact when near; in contact only its end is wanted, coarsely
        if status == CLEAR:
            budget = distance - margin
        elif status == NEAR:  # small steps find the closest pass to within near_step
            budget = min(distance - contact, self.o.near_step)
        else:
            budget = max(contact - distance, self.o.contact_step)
        budget = max(budget, self.o.min_motion)
        self.due[k] = self._due(k, time, budget)

    def _measure(self, k: int, gap: float | None = None) -> tuple[float, object]:
        """(clearance, point on a). Beyond the pair's reach the clearance is the reach (a lower
        bound), and the reach grows for next time. `gap`: the box gap if known."""
        reach = self.reach[k]
        if gap is None:
            gap = self.world.box_gap(self.pairs[k])
        if gap >= reach:  # their boxes say enough
            return gap, None
        rows = self.world.rows(self.pairs[k], reach)
        self.queries += 1
        if not rows:
            self.reach[k] = min(2.0 * reach, self.max_reach[k])
            return reach, None
        row = min(rows, key=_distance)  # (a C key: a row's distance, at index 8)
        distance = row[8] + 2 * MARGIN
        self.reach[k] = min(max(distance + self.beyond[k], self.min_reach[k]), self.max_reach[k])
        return distance, row[5]

    def _first_contact(self, k: int, clear: float, hit: float) -> float:
        """Bisect between a time without contact and one with it; the state is left at `hit`."""
        low, high = clear, hit
        while high - low > self.o.bisection:
            middle = 0.5 * (low + high)
            self._set(middle)
            self.reach[k] = self.max_reach[k]
            distance, _ = self._measure(k)
            if distance < self.contact[k]:
                high = middle
            else:
                low = middle
        self._set(hit)
        return high

    def _deepen(self, k: int, episode: Episode, now: float) -> None:
        """Make the episode's depth its deepest in this phase up to `now` (within
        `depth_tolerance`); the state is left at `now`. The search's answer is kept on the World
        (`_deepest_key`: a warm check of the same path finds it there)."""
        reach, member = self.reach[k], self.pairs[k].a
        start = max(episode.start, self.t0)
        known = (episode.time, episode.distance) if start <= episode.time <= now else None
        key = self._deepest_key(k, start, now, known)
        found = self.world.memo.get(key)
        if found is None:
            found = self.world.memo[key] = self._deepest(k, member, start, now, known)
        time, searched, distance, point = found
        if searched < episode.distance and point is not None:
            episode.distance, episode.time, episode.point = distance, time, point
        self.reach[k] = reach
        self._set(now)

    def _deepest(self, k: int, member, start: float, now: float, known) -> tuple:
        """(time, distance found by the search, distance measured there with the whole state in
        place, point on a (None: not measured, or the boxes said enough)) of the pair's deepest
        moment between `start` and `now`; not measured again if it is no deeper than `known`."""
        def measure(time: float) -> float:
            # the pair alone is measured: only its moving member is put in place, and no box gap
            # is asked for (within an episode the pair is never farther apart than a contact
            # step, well within its reach, so the boxes would never say enough)
            self._set(time, member)
            self.reach[k] = self.max_reach[k]
            return self._measure(k, 0.0)[0]

        def motion(a: float, b: float) -> float:
            return self._motion_at(k, b) - self._motion_at(k, a)

        time, searched, _ = deepest(measure, motion, start, now, self.o.depth_tolerance, known=known)
        if known is not None and searched >= known[1]:
            return time, searched, None, None  # nothing deeper than what the episode has
        self._set(time)
        self.reach[k] = self.max_reach[k]
        distance, point = self._measure(k)
        return time, searched, distance, point

    def _deepest_key(self, k: int, start: float, now: float, known) -> tuple:
        """Everything `_deepest` depends on: the pair, where the cell's parts are and what is
        gripped how, the interval, the path's samples and the pair's motion bounds over it, and
        the options; the same key gives the same answer."""
        times, i0 = self.times, self.i0
        last = len(times) - 1
        lo = max(min(bisect_right(times, start), last) - 1, 0)
        hi = max(min(bisect_right(times, now), last), lo + 1)
        cumulative = self._arrays[id(self.cumulative[k])]
        world = self.world
        if len(world.memo) > MEMO_SIZE:
            world.memo.clear()
        return ("deepest", _ids(self.pairs[k]), tuple(sorted(world.gripped.items())),
                tuple(sorted(world.part_poses.items())), start, now, known, self.max_reach[k],
                self.o.depth_tolerance, self.path.t[lo:hi + 1].tobytes(), self.path.q[lo:hi + 1].tobytes(),
                cumulative[max(lo - i0, 0):hi - i0 + 1].tobytes())

    def _motion_at(self, k: int, time: float) -> float:
        """Pair k's cumulative motion bound at `time` (joints linear between samples)."""
        cumulative, t, i0 = self.cumulative[k], self.times, self.i0
        j = min(max(bisect_right(t, time), i0 + 1), i0 + len(cumulative) - 1)
        t0, t1 = t[j - 1], t[j]
        s = 0.0 if t1 <= t0 else min(max((time - t0) / (t1 - t0), 0.0), 1.0)
        c0, c1 = cumulative[j - 1 - i0], cumulative[j - i0]
        return c0 + s * (c1 - c0)

    # -- motion bounds -----------------------------------------------------------------------

    def _bound_key(self, pair: Pair) -> tuple:
        """What the pair's motion bound depends on: its moving member, the joints it shares."""
        a = pair.a
        grip = self.world.gripped.get(a.body) if a.kind == "part" else None
        return (a.body, a.link, a.uid, pair.b.segment, grip)

    def _pair_cumulative(self, pair: Pair, key: tuple) -> list[float]:
        """Bound on the relative motion of the pair since a sample before the phase, at every
        sample from the phase's first `i0` to its last `i1`."""
        if key not in self._cumulative:
            i0, i1 = self.i0, self.i1
            kept = self.derived["phases"].get((key, i0, i1))
            if kept is None:
                if key[-1] is None:  # the same all along the path: summed once
                    if key not in self._whole:
                        self._whole[key] = self._summed(pair, key, 0, len(self.times) - 1)
                    array = self._whole[key][i0:i1 + 1]
                else:  # a gripped part's: only while it is held
                    array = self._summed(pair, key, i0, i1)
                kept = self.derived["phases"][(key, i0, i1)] = (array.tolist(), array)
            self._cumulative[key], array = kept
            self._arrays[id(kept[0])] = array
        return self._cumulative[key]

    def _summed(self, pair: Pair, key: tuple, i0: int, i1: int) -> np.ndarray:
        """The bound on the pair's relative motion summed from sample i0 to each up to i1."""
        a, b = pair.a, pair.b
        grip = key[-1]
        r = self._coefficients(a, grip).copy()
        r[: b.segment] = 0.0  # joints that move both bodies do not move them apart
        steps = self.steps[i0:i1] @ r
        if b.segment == 0:  # against a fixed body the frame's own motion may bound it tighter
            s = a.segment - 1
            if s not in self._turns:  # the frame; per interval its turn and squared joint motion
                rotations = self.frames[0][s]
                self._turns[s] = (rotations, self.frames[1][s],
                                  turn_angles(rotations), self.steps[:, : a.segment].sum(axis=1) ** 2)
            rotations, origins, angles, turned = self._turns[s]
            centre, radius = self._sphere(a, grip)
            rigid = rigid_steps(rotations[i0:i1 + 1], origins[i0:i1 + 1], radius, centre, angles[i0:i1])
            steps = np.minimum(steps, rigid + turned[i0:i1] * r.max())
        return np.concatenate([[0.0], np.cumsum(steps)])

    def _sphere(self, member, grip) -> tuple[np.ndarray, float]:
        """A ball around the member in the frame that carries it (kept on the World)."""
        if member.kind == "robot":
            return self.bounds.link_bounds(member.link, member.segment)[1:]
        key = ("sphere", member.body, member.link, member.uid, member.segment, grip)
        if key not in self.world.memo:
            s = member.segment - 1
            self.world.memo[key] = local_sphere(self.home_frames[0][0, s], self.home_frames[1][0, s],
                                                self._base_points(member, grip))
        return self.world.memo[key]

    def _coefficients(self, member, grip) -> np.ndarray:
        if member.kind == "robot":
            return self.bounds.link_bounds(member.link, member.segment)[0]
        key = ("coefficients", member.body, member.link, member.uid, member.segment, grip)
        if key not in self.world.memo:
            self.world.memo[key] = self.bounds.coefficients(self._base_points(member, grip), member.segment)
        return self.world.memo[key]

    def _base_points(self, member, grip) -> np.ndarray:
        """The member's collision vertices in the robot base frame at q = 0."""
        if member.kind == "robot":
            return self.link_points[member.link]
        points = self.world.body_vertices(member)
        if grip is not None:
            points = grip.transform_points(points)
        return self.bounds.flange_to_base(points)

    def _stack_cumulative(self) -> None:
        """The phase's cumulative bounds as one row each of a matrix, offset row by row so that
        one sorted search finds every row's crossing (`_due_many`)."""
        rows: dict = {}
        for cumulative in self.cumulative:
            rows.setdefault(id(cumulative), len(rows))
        self.row = np.array([rows[id(c)] for c in self.cumulative], dtype=int)
        matrix = np.array([self._arrays[i] for i in rows]).reshape(len(rows), self.i1 - self.i0 + 1)
        self.matrix, self.spacing = matrix, 2.0 * (float(matrix.max()) if matrix.size else 0.0) + 1.0
        self.flat = (matrix + self.spacing * np.arange(len(rows))[:, None]).ravel()  # rows apart
        self.margin_array = np.array(self.margin, dtype=float)

    def _due_many(self, ks: np.ndarray, time: float, budget: np.ndarray) -> np.ndarray:
        """`_due` of pairs `ks` with budgets `budget` (m), all at once."""
        t, j, i0 = self.t_array, self._index, self.i0
        t0, t1 = t[j - 1], t[j]
        s = 0.0 if t1 <= t0 else min(max((time - t0) / (t1 - t0), 0.0), 1.0)
        t, j, n = t[i0:self.i1 + 1], j - i0, self.i1 - i0 + 1  # the phase's samples
        rows, m = self.row[ks], self.matrix
        budget = np.minimum(budget, 0.5 * self.spacing)  # more: not within the phase anyway
        target = m[rows, j - 1] + s * (m[rows, j] - m[rows, j - 1]) + budget
        i = np.searchsorted(self.flat, target + self.spacing * rows, side="left") - rows * n
        i = np.maximum(i, j)  # (the target lies past sample j - 1)
        beyond = i >= n
        i = np.minimum(i, n - 1)
        i -= (m[rows, i - 1] >= target) & (i - 1 > j - 1)  # a rounding in the offset rows
        w0, w1 = m[rows, i - 1], m[rows, i]
        frac = np.where(w1 > w0, (target - w0) / np.where(w1 > w0, w1 - w0, 1.0), 0.0)
        due = np.maximum(time, t[i - 1] + np.clip(frac, 0.0, 1.0) * (t[i] - t[i - 1]))
        due[beyond] = t[-1]  # not within the phase: the next one goes on with what is left
        self.left[ks] = np.where(beyond, target - m[rows, -1], np.nan)
        return due

    def _dues(self, ks: list, time: float, budgets: list) -> list:
        """`_due` of pairs `ks` with `budgets` (m), at the current state, in a plain loop (the
        same arithmetic: few pairs at a time, where numpy's per-call cost outweighs the work)."""
        t, j, i0, i1, cumulatives = self.times, self._index, self.i0, self.i1, self.cumulative
        t0, t1 = t[j - 1], t[j]
        s = 0.0 if t1 <= t0 else min(max((time - t0) / (t1 - t0), 0.0), 1.0)
        j -= i0  # cumulative starts at the phase's first sample
        before, n, times, end = j - 1, i1 - i0 + 1, self.phase_times, t[i1]
        out, left, nan = [], [], np.nan
        for k, budget in zip(ks, budgets):
            cumulative = cumulatives[k]
            c0 = cumulative[before]
            target = c0 + s * (cumulative[j] - c0) + budget
            i = bisect_left(cumulative, target, before)
            if i >= n:  # not within the phase: the next one goes on with what is left
                left.append(target - cumulative[-1])
                out.append(end)
                continue
            left.append(nan)
            w0, w1 = cumulative[i - 1], cumulative[i]
            a = times[i - 1]
            due = a + ((target - w0) / (w1 - w0) if w1 > w0 else 0.0) * (times[i] - a)
            out.append(due if due > time else time)
        self.left[ks] = left
        return out

    def _due(self, k: int, time: float, budget: float) -> float:
        """The earliest time after `time` at which pair k may have moved `budget` (m) (at most
        the phase's last sample; then `left` says how much of the budget is left there)."""
        cumulative = self.cumulative[k]
        t, j, i0 = self.times, self._index, self.i0
        t0, t1 = t[j - 1], t[j]
        s = 0.0 if t1 <= t0 else min(max((time - t0) / (t1 - t0), 0.0), 1.0)
        j -= i0  # cumulative starts at the phase's first sample
        target = cumulative[j - 1] + s * (cumulative[j] - cumulative[j - 1]) + budget
        i = bisect_left(cumulative, target, j - 1)
        self.left[k] = np.nan
        if i >= len(cumulative):  # not within the phase: the next one goes on with what is left
            self.left[k] = target - cumulative[-1]
            return t[self.i1]
        w0, w1 = cumulative[i - 1], cumulative[i]
        s = 0.0 if w1 <= w0 else (target - w0) / (w1 - w0)
        return max(time, t[i0 + i - 1] + s * (t[i0 + i] - t[i0 + i - 1]))


def _derived(world: World, path: JointPath) -> dict:
    """What the sweep derives from the path alone, kept on the World for the path it swept last
    (a warm check of the same path, as a test suite or a re-check without edits makes, reads them):
    the moving frames, each bound key's cumulative motion bound along the whole path ("whole")
    and per phase ("phases", with the list the searches read), the frames' turns ("turns"). The
    key is the path's samples themselves (a digest of their bytes) and the World's robot; the
    World's own geometry is fixed."""
    key = path.digest()
    kept = world.memo.get(PATH_MEMO)
    if kept is None or kept[0] != key:
        kept = world.memo[PATH_MEMO] = (key, {"whole": {}, "turns": {}, "phases": {}, "setups": {}, "kernel": {}})
    return kept[1]


def _ids(pair: Pair) -> tuple:
    """The pair as PyBullet knows it (quick to hash): body, link and segment of each member."""
    a, b = pair.a, pair.b
    return (a.uid, a.index, a.segment, b.uid, b.index, b.segment)


_distance = itemgetter(8)  # a PyBullet closest-point row's distance


def _merged(episodes: list[Episode]) -> list[Episode]:
    """Join episodes of one pair that continue across a phase boundary; order by start."""
    out: list[Episode] = []
    for episode in sorted(episodes, key=lambda e: e.start):
        before = next((e for e in reversed(out) if e.pair.key == episode.pair.key and e.kind == episode.kind), None)
        if before is not None and before.end >= episode.start - 1e-9:
            before.end = max(before.end, episode.end)
            if episode.distance < before.distance:
                before.distance, before.time, before.point = episode.distance, episode.time, episode.point
            continue
        out.append(episode)
    return out
