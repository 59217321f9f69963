"""The collision slack of a joint vector, for `olp.controller.guard.MotionGuard`: the smallest
distance less the required clearance over the world's checked pairs, the tool's process zone
allowed to touch its partners (`olp.sim.zone`), and which pair it is.

Most pairs are not measured at all: a lower bound on every pair's distance (`PairBounds`: the
distance measured at some joints, less how far the joints since can have brought the bodies
together, `olp.sim.bounds`) keeps a pair out while it shows the pair beyond the query reach or
above the smallest slack measured already. What is left out can never be the smallest, so the
answer is the one measuring every pair gives.
"""

from __future__ import annotations

import math

import numpy as np

from olp.sim.bounds import pair_rates

BOUND_SLACK = 1e-3  # m: a pair is measured again once its distance bound comes this near the query reach
LOOK_FURTHER = (0.05, 0.05)  # m: pairs are measured this far beyond the reach, so that they can be left alone
# a while (convex pairs, pairs with a triangle mesh: their queries get dearer with distance)


class Clearance:
    """The collision checks of one `MotionGuard` (it gets it as `guard`: the world, the options,
    the tool and its process partners), owning the pair bounds of the guard's world."""

    def __init__(self, guard) -> None:
        self.guard = guard
        self.bounds: PairBounds | None = None  # of the world's checked pairs

    def slack(self, q) -> tuple[float, object]:
        """The smallest (distance - required clearance) over the checked pairs, and its pair.

        Pairs are measured only where that can change the answer: a pair measured before is at
        least its distance then less how far the joints moved since can bring its bodies together
        (`PairBounds`), so a pair is left out while that bound keeps it beyond the query reach,
        or keeps its slack above the smallest one measured already (nearest bounds first). Pairs
        of two arm links whose distance the joints since cannot have changed keep their last
        measure. What is left out can never be the smallest, so the answer is the one measuring
        every pair gives."""
        guard = self.guard
        o, world = guard.options, guard.world
        best, pair = o.reach - o.clearance, None
        pairs = world.pairs()
        far = self.bounds
        if far is None or not far.fits(world, pairs):
            far = self.bounds = PairBounds(world, pairs)
        near, floor, still = far.near(q, o.reach + BOUND_SLACK)
        if not len(near):
            return best, pair
        partners = guard.partners
        placed = False
        found = []
        for k in near[np.argsort(floor[near], kind="stable")].tolist():
            whole = pairs[k]
            zone = whole.a.kind == "tool" and whole.b.body in partners
            if floor[k] - o.clearance > best:
                continue  # its slack cannot be the smallest
            prox = far.proximity[k] if still[k] and not zone else None
            if prox is None:
                if not placed:
                    world.set_joints(q)
                    placed = True
                look = o.reach + far.further[k]
                prox = world.closest_points(whole, look)
                far.measured(k, q, look if prox is None else prox.distance, prox)
            if prox is not None and prox.distance < o.reach:
                found.append(prox)
                best = min(best, prox.distance - (0.0 if zone else o.clearance))  # (its slack at most)
        found.sort(key=lambda x: x.distance)
        best, pair = o.reach - o.clearance, None
        tcp = None
        for prox in found:
            need = o.clearance
            if prox.pair.a.kind == "tool" and prox.pair.b.body in partners:
                if tcp is None:
                    tcp = np.asarray(world.tcp_position(guard.tool)) if guard.tool != "tool0" else None
                if tcp is not None and np.linalg.norm(prox.point_a - tcp) <= o.tcp_zone:
                    need = 0.0
            slack = prox.distance - need
            if slack < best:
                best, pair = slack, prox.pair
        if guard.tool != "tool0":
            zoned = [k for k in near.tolist() if floor[k] - o.clearance <= best
                     and pairs[k].a.kind == "tool" and pairs[k].b.body in partners]
            if zoned and not placed:
                world.set_joints(q)
            best, pair = self._outside_zone(best, pair, [pairs[k] for k in zoned])
        return best, pair

    def prepare(self) -> None:
        """Cut the tool's process zone out and bound the pairs' motion now (once per world), not
        in the first motion step."""
        world, guard = self.guard.world, self.guard
        if world is not None and guard.tool != "tool0":
            for whole in world.pairs():
                world.zone_free(whole, guard.options.tcp_zone, guard.partners)
        if world is not None:
            self.bounds = PairBounds(world, world.pairs())

    def forget(self) -> None:
        """The world's mechanisms moved (not the arm's joints): every pair is measured again."""
        if self.bounds is not None:
            self.bounds.forget(self.guard.world)

    def _outside_zone(self, best, pair, near):
        """The tool without its process zone (olp.sim.zone) keeps the full clearance: the nearest
        point of a tool piece may be in the zone (allowed to touch) and hide a point of the same
        piece just outside it that is nearer than the clearance. Only the `near` pairs (a tool and
        a process partner whose bound leaves room for a smaller slack): the cut tool is a part of
        the whole one, never nearer than it."""
        o, world = self.guard.options, self.guard.world
        for whole in near:
            for cut in world.zone_free(whole, o.tcp_zone, self.guard.partners):
                if cut is whole:
                    continue  # no zone cut for this pair: measured as a whole already
                prox = world.closest_points(cut, o.reach)
                if prox is not None and prox.distance - o.clearance < best:
                    best, pair = prox.distance - o.clearance, whole
        return best, pair


class PairBounds:
    """A lower bound on the distance of every checked pair of a world: the distance measured at
    some joints q_k, less sum_i |q_i - q_k,i| r_i with r (`olp.sim.bounds`) bounding how fast
    each axis can bring the pair's bodies together (as the planner's validity checker bounds
    it). Valid while the world's pairs, parts and grips stay as they were."""

    def __init__(self, world, pairs: list) -> None:
        self.world, self.pairs = world, pairs
        self._key = _world_key(world)
        dof = world.robot.dof
        self.rates = np.array([pair_rates(world, pr) for pr in pairs]).reshape(len(pairs), dof)
        self.gap = np.full(len(pairs), -math.inf)  # m, distance measured (or a lower bound of it)
        self.at = np.zeros((len(pairs), dof))  # joints it was measured at
        self.further = [LOOK_FURTHER[pr.a.concave or pr.b.concave] for pr in pairs]
        self.proximity: list = [None] * len(pairs)  # the last measure (None: beyond its reach)
        # two bodies both moved by the arm: their distance depends only on the joints between them
        self.arm = np.array([pr.a.kind in ("robot", "tool") and pr.b.kind == "robot" and pr.b.segment > 0
                             for pr in pairs], dtype=bool).reshape(len(pairs))

    def forget(self, world) -> None:
        """Bodies moved other than by the arm's joints (mechanisms): every pair is measured again."""
        self.gap[:] = -math.inf
        self.proximity = [None] * len(self.pairs)
        self._key = _world_key(world)

    def fits(self, world, pairs) -> bool:
        return world is self.world and pairs is self.pairs and _world_key(world) == self._key

    def near(self, q, reach: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(indices of the pairs whose bound does not keep them beyond `reach`, every pair's
        bound, whether the pair of arm links stands as it was measured)."""
        moved = np.einsum("kj,kj->k", np.abs(self.at - q), self.rates)
        floor = self.gap - moved
        return np.flatnonzero(floor < reach), floor, (moved == 0.0) & self.arm

    def measured(self, k: int, q, distance: float, proximity) -> None:
        self.gap[k], self.at[k], self.proximity[k] = distance, q, proximity


def _world_key(world) -> tuple:
    """What moves the world's bodies other than the joints: parts gripped, and where parts are."""
    return (tuple((name, id(pose)) for name, pose in world.gripped.items()),
            tuple(id(pose) for pose in world.part_poses.values()))


def _member_text(member) -> str:
    if member.kind == "robot":
        return f"robot {member.body} {member.link}"
    return f"{member.kind} {member.body}"


def pair_text(pair) -> str:
    if pair is None:
        return "unknown"
    return f"{_member_text(pair.a)} - {_member_text(pair.b)}"
