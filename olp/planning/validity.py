"""Which joint positions and joint-linear motions are free: the checks' own PyBullet world.

A `Validity` wraps an `olp.sim.world.World` of the cell (robot, its tools, parts, fixtures, the
other robots at home) in the state the program has at the planned move: the parts gripped then
are carried, the pairs the checks skip are skipped (adjacent links, the cell's allowed pairs,
overlaps built into the models), and a tool is measured against its process partners without
its process zone (`olp.sim.partners`, `World.zone_free`), exactly as `check_program` measures.

A position is valid when it is within the joint limits (less a margin) and every pair is at
least `clearance` apart. A joint-linear motion between two positions is valid when every pair
stays at least half the clearance apart all along: conservative advancement with the arm's
motion bound (`olp.sim.bounds`: no point moves more than sum_i r_i |dq_i|), so nothing is
stepped over, however fast the step.
"""

from __future__ import annotations

import numpy as np

from olp.sim.bounds import pair_rates
from olp.sim.world import World

REACH = 0.15  # m: distances are measured exactly up to this; beyond, the boxes' gap bounds them


class Validity:
    def __init__(self, world: World, pairs, lower, upper, clearance: float, *, thresholds=None):
        """`pairs`: the world's pairs to measure (as the sweep measures them); `lower`, `upper`
        (rad) the joint range the planner may use; `clearance` (m) the margin. `thresholds`:
        per pair, a smaller margin where the move starts or ends nearer than `clearance`."""
        self.world = world
        self.pairs = list(pairs)
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.clearance = float(clearance)
        self.thresholds = np.full(len(self.pairs), self.clearance) if thresholds is None \
            else np.minimum(np.asarray(thresholds, float), self.clearance)
        # per pair: no point of pair.a moves relative to pair.b more than r . |dq|
        self.coefficients = np.array([pair_rates(world, p) for p in self.pairs]).reshape(
            len(self.pairs), world.robot.dof)
        self.states = 0  # positions measured (for the report)

    # -- positions -------------------------------------------------------------------------------

    def distances(self, q, reach: float = REACH) -> np.ndarray:
        """Per pair its clearance at q (m; negative: penetration), capped at `reach`."""
        world = self.world
        world.set_joints(q)
        self.states += 1
        out = np.empty(len(self.pairs))
        for k, pair in enumerate(self.pairs):
            gap = world.box_gap(pair)
            if gap >= reach:
                out[k] = reach
                continue
            near = world.closest_points(pair, reach)
            out[k] = reach if near is None else near.distance
        return out

    def within_limits(self, q) -> bool:
        q = np.asarray(q, float)
        return bool(np.all(q >= self.lower) and np.all(q <= self.upper))

    def is_valid(self, q) -> bool:
        """Within the limits and every pair at least its margin apart."""
        if not self.within_limits(q):
            return False
        world = self.world
        world.set_joints(q)
        self.states += 1
        for pair, threshold in zip(self.pairs, self.thresholds.tolist()):
            if world.box_gap(pair) >= threshold:
                continue
            if world.closest_points(pair, threshold) is not None:
                return False
        return True

    def nearest(self, q) -> tuple[float, str]:
        """The smallest clearance at q (m) and the pair it is between (for messages)."""
        d = self.distances(q)
        k = int(np.argmin(d)) if len(d) else -1
        if k < 0:
            return REACH, ""
        pair = self.pairs[k]
        return float(d[k]), f"{pair.a.label} and {pair.b.label}"

    # -- motions ---------------------------------------------------------------------------------

    def motion_valid(self, qa, qb) -> bool:
        """The joint-linear motion qa -> qb keeps every pair at least half its margin apart.

        Pair by pair: measured at s with spare distance d over half its margin, a pair cannot
        reach that floor before s + d / L (L: the most its bodies close in over the whole
        motion), so it is measured again only then; a state serves every pair due near it."""
        qa, qb = np.asarray(qa, float), np.asarray(qb, float)
        lengths = self.coefficients @ np.abs(qb - qa)  # per pair: the most it closes in over the motion
        floor = 0.5 * self.thresholds
        due = np.zeros(len(self.pairs))
        world = self.world
        while True:
            waiting = due < 1.0
            if not np.any(waiting):
                return True
            s = float(np.min(due[waiting]))
            q = qa + s * (qb - qa)
            world.set_joints(q)
            self.states += 1
            soon = np.flatnonzero(waiting & (due <= s + 0.02))  # (a little early: one state for several)
            for k in soon.tolist():
                pair = self.pairs[k]
                gap = world.box_gap(pair)
                if gap < REACH:
                    near = world.closest_points(pair, REACH)
                    gap = REACH if near is None else near.distance
                spare = gap - floor[k]
                if spare <= 0.0:
                    return False
                due[k] = np.inf if lengths[k] <= 0.0 else s + max(spare / lengths[k], 1e-6)
                if s >= 1.0:
                    due[k] = np.inf
