"""Box gaps of every pair of a sweep phase at once: a lower bound on each pair's distance.

Most pairs of a cell are far apart most of the time, and the gap between their axis-aligned boxes
says so without asking PyBullet. Asking it pair by pair from Python costs more than the answer;
here the boxes of the phase's moving members are fetched once per state (`World.box`) and every
pair's gap is one numpy expression. A fixed body of several pieces counts with a box per piece
(the smallest gap to any of them), as in `World.box_gap`.
"""

from __future__ import annotations

import numpy as np

from olp.sim.world import ALL_LINKS, World

FEW = 32  # pairs up to which `gaps_of` works in plain Python (a cell of 60 pairs and 200 boxes: it costs
# less than the numpy expression up to about 35)


class PhaseBoxes:
    """Boxes of the members of `pairs` (fixed ones once, moving ones per state) and, per pair,
    the rows (box of a, box of b) whose least gap is the pair's."""

    def __init__(self, world: World, pairs):
        self.world = world
        index: dict = {}
        moving, boxes_lo, boxes_hi = [], [], []

        def box_rows(member, pieces: bool) -> list[int]:
            key = (member.uid, member.index, member.segment, pieces)
            if key not in index:
                start = len(boxes_lo)
                if member.segment > 0:
                    moving.append((start, member))
                    boxes_lo.append((0.0, 0.0, 0.0))
                    boxes_hi.append((0.0, 0.0, 0.0))
                else:
                    split = world._piece_boxes(member) if pieces else None
                    lo, hi = split if split is not None else (np.array([world.box(member)[0]]),
                                                              np.array([world.box(member)[1]]))
                    boxes_lo.extend(lo.tolist())
                    boxes_hi.extend(hi.tolist())
                index[key] = list(range(start, len(boxes_lo)))
            return index[key]

        rows_a, rows_b, owner = [], [], []
        for k, pair in enumerate(pairs):
            a = box_rows(pair.a, False)
            b = box_rows(pair.b, pair.b.segment == 0 and pair.b.index == ALL_LINKS)
            rows_a += a * len(b)
            rows_b += b
            owner += [k] * len(b)
        # moving boxes: robot links as PyBullet has them, bodies the flange carries around a ball
        self.links = [(row, m.uid, m.index) for row, m in moving if m.kind == "robot"]
        carried = [(row, *world.flange_sphere(m)) for row, m in moving if m.kind != "robot"]
        self.carried_rows = np.array([c[0] for c in carried], dtype=int)
        self.centres = np.array([c[1] for c in carried], dtype=float).reshape(-1, 3)
        self.radii = np.array([c[2] for c in carried], dtype=float)[:, None]
        self.lo = np.array(boxes_lo, dtype=float).reshape(-1, 3)
        self.hi = np.array(boxes_hi, dtype=float).reshape(-1, 3)
        self.rows_a, self.rows_b = np.array(rows_a, dtype=int), np.array(rows_b, dtype=int)
        order = np.asarray(owner, dtype=int)
        self.starts = np.flatnonzero(np.r_[True, order[1:] != order[:-1]]) if len(order) else np.zeros(0, int)
        self.single = len(order) == len(pairs)  # one row per pair: no reduction needed
        # for a few pairs at a time (the usual case: a state serves the pairs due then), the same
        # gaps in plain Python: numpy's per-call overhead is most of the cost of small arrays
        ends = np.append(self.starts[1:], len(order)).tolist()
        self.pair_rows = [list(zip(rows_a[a:b], rows_b[a:b])) for a, b in zip(self.starts.tolist(), ends)]
        kinds = {row: ("link", m.uid, m.index) for row, m in moving if m.kind == "robot"}
        kinds.update({int(row): ("carried", centre.tolist(), float(radius[0]))
                      for row, centre, radius in zip(self.carried_rows, self.centres, self.radii)})
        self.kinds = kinds
        self.fixed = {row: (*lo, *hi) for row, (lo, hi) in
                      enumerate(zip(self.lo.tolist(), self.hi.tolist())) if row not in kinds}
        # per pair, per row of a: its moving rows of b, and its fixed boxes of b as (lo..., hi...)
        self.plans = []
        for rows in self.pair_rows:
            plan: dict = {}
            for row_a, row_b in rows:
                moving_b, fixed_b = plan.setdefault(row_a, ([], []))
                if row_b in self.fixed:
                    fixed_b.append(self.fixed[row_b])
                else:
                    moving_b.append(row_b)
            self.plans.append([(row_a, *b) for row_a, b in plan.items()])
        self._kernel_arrays = None

    def kernel_arrays(self) -> tuple:
        """The boxes and plans as the compiled state step takes them (`olp.sim.native`; its
        `Phase`): the boxes (rows, 6) with the fixed ones filled in, each row's kind (0 fixed,
        1 robot link, 2 carried), the links' getAABB arguments, the carried balls' centres and
        radii, and per pair the entries of `plans` (row of a; its rows of b, the fixed first)."""
        if self._kernel_arrays is None:
            rows = len(self.lo)
            boxes = np.zeros((rows, 6))
            kinds = np.zeros(rows, dtype=np.int64)
            link_args: list = [None] * rows
            centres, radii = np.zeros((rows, 3)), np.zeros(rows)
            for row, values in self.fixed.items():
                boxes[row] = values
            for row, kind in self.kinds.items():
                if kind[0] == "link":
                    kinds[row], link_args[row] = 1, (kind[1], kind[2])
                else:
                    kinds[row], centres[row], radii[row] = 2, kind[1], kind[2]
            pstart, erow, estart, brows = [0], [], [0], []
            for pair_rows in self.pair_rows:
                plan: dict = {}
                for row_a, row_b in pair_rows:
                    moving_b, fixed_b = plan.setdefault(row_a, ([], []))
                    (fixed_b if row_b in self.fixed else moving_b).append(row_b)
                for row_a, (moving_b, fixed_b) in plan.items():
                    erow.append(row_a)
                    brows += fixed_b + moving_b
                    estart.append(len(brows))
                pstart.append(len(erow))
            as_int = lambda values: np.array(values, dtype=np.int64)  # noqa: E731
            self._kernel_arrays = (boxes, kinds, centres, radii, as_int(pstart), as_int(erow), as_int(estart),
                                   as_int(brows), link_args)
        return self._kernel_arrays

    def gaps_of(self, ks: np.ndarray) -> np.ndarray:
        """The box gaps (m) of pairs `ks` where the world is now (`gaps()[ks]`, the same numbers)."""
        if len(ks) > FEW:
            return self.gaps()[ks]
        return np.array(self.few_gaps(ks.tolist()), dtype=float)

    def few_gaps(self, ks: list[int]) -> list[float]:
        """`gaps_of` of a few pairs `ks` (up to FEW) as a list, in plain Python."""
        world, fixed, kinds = self.world, self.fixed, self.kinds
        aabb, client = world.p.getAABB, world.client
        found: dict = {}
        rotation = None

        def box(row: int) -> tuple:  # (lo x, y, z, hi x, y, z)
            nonlocal rotation
            if row in fixed:
                return fixed[row]
            kind = kinds[row]
            if kind[0] == "link":
                lo, hi = aabb(kind[1], kind[2], physicsClientId=client)
                found[row] = (*lo, *hi)
                return found[row]
            (px, py, pz), (x, y, z, w) = world._flange
            if rotation is None:
                rotation = (
                    (1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
                    (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
                    (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))
            (cx, cy, cz), r = kind[1], kind[2]
            (r0, r1, r2) = rotation
            x = r0[0] * cx + r0[1] * cy + r0[2] * cz + px
            y = r1[0] * cx + r1[1] * cy + r1[2] * cz + py
            z = r2[0] * cx + r2[1] * cy + r2[2] * cz + pz
            found[row] = (x - r, y - r, z - r, x + r, y + r, z + r)
            return found[row]

        out = []
        for k in ks:
            least = None
            for row_a, moving_b, fixed_b in self.plans[k]:
                ax, ay, az, bx, by, bz = found[row_a] if row_a in found else box(row_a)
                for row_b in moving_b:
                    fixed_b = [*fixed_b, found[row_b] if row_b in found else box(row_b)]
                for cx, cy, cz, dx, dy, dz in fixed_b:  # max(c - b, a - d, 0) per axis, without calls
                    gx, gy, gz = cx - bx, cy - by, cz - bz
                    if ax - dx > gx:
                        gx = ax - dx
                    if ay - dy > gy:
                        gy = ay - dy
                    if az - dz > gz:
                        gz = az - dz
                    squared = (gx * gx if gx > 0.0 else 0.0) + (gy * gy if gy > 0.0 else 0.0) + (
                        gz * gz if gz > 0.0 else 0.0)
                    least = squared if least is None or squared < least else least
            out.append(least ** 0.5)
        return out

    def gaps(self) -> np.ndarray:
        """Each pair's box gap (m) where the world is now."""
        if len(self.rows_a) == 0:
            return np.zeros(0)
        world, lo, hi = self.world, self.lo, self.hi
        aabb, client = world.p.getAABB, world.client
        for row, uid, index in self.links:
            lo[row], hi[row] = aabb(uid, index, physicsClientId=client)
        if len(self.radii):
            position, (x, y, z, w) = world._flange
            rotation = np.array([
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
            centres = self.centres @ rotation.T + position
            lo[self.carried_rows] = centres - self.radii
            hi[self.carried_rows] = centres + self.radii
        lo_a, hi_a = self.lo[self.rows_a], self.hi[self.rows_a]
        lo_b, hi_b = self.lo[self.rows_b], self.hi[self.rows_b]
        gap = np.maximum(np.maximum(lo_b - hi_a, lo_a - hi_b), 0.0)
        squared = np.einsum("ij,ij->i", gap, gap)
        if not self.single:
            squared = np.minimum.reduceat(squared, self.starts)
        return np.sqrt(squared)
