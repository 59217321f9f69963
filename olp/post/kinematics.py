"""Batch inverse kinematics with configuration constraints, for post-processing many points.

A controller picks the joint solution of a Cartesian point from its configuration flags: KUKA's
S (branch) and T (sign of each axis), ABB's cfx (branch) and cf1/cf4/cf6 (quadrant of axes 1,
4, 6). `ArmSolver.select` does the same over all solutions and extra turns at once, by the one
rule of olp.robot.choice (`Constraints`, `nearest`: the order `Robot.ik` sorts by). OPW and UR-type
arms are solved in one batch (the closed forms' `solve_batch`); other arms fall back to `Robot.ik`.

A UR arm's wrist bit is A5 below 0 as the controller shows it, and A5 turns through +-360 deg: a
whole turn of A5 changes the bit, so its code is not one per closed-form branch as an OPW arm's is.
`Candidates` keeps per branch the shoulder and elbow bits (turn-invariant, those `Robot.branch` gives
the branch's base solution) and per A5 turn the wrist bit; a wanted wrist bit keeps the A5 turns
that have it (as `Robot.ik` lists every turn with its own label and the filter keeps the matching
ones). The base solutions `Robot.ik` drops as duplicates (equal to 8 decimals) are dropped here too.
At the wrist singularity the closed form takes q6 from the seed: poses near it are solved by
`Robot.ik` near their own seed, as before.

Branch codes, flag encodings, the wrist rule and the boundary tolerance come from
olp.robot.configuration.
"""

from __future__ import annotations

import numpy as np

from olp.robot import choice, ik_opw, ik_ur
from olp.robot.choice import Constraints
from olp.robot.configuration import ANY, ConfigFlags, branch_code, encode_flags_batch, wrist_flipped

__all__ = ["ANY", "ArmSolver", "Candidates", "Constraints", "branch_code"]

LIMIT_TOL = 1e-10


# (shoulder, elbow) bits of the 8 closed-form solutions, in ik_opw.BRANCH_SIGNS order
_ARM_BITS = np.array([4 * (s < 0) + 2 * (e > 0) for s, e, _ in ik_opw.BRANCH_SIGNS])
# A UR pose at the wrist singularity has axis 6 parallel to the turned axes 2-4 (normal to axis 1,
# the wrist centre W at the chain's offset along them): |axis 6 . axis 1| and |(W - o1) . axis 6| -
# |offset| (m) are at most |sin| of the closed form's wrist angle (times W's distance), so a pose
# with either above this is far from ik_ur.SINGULAR and its q6 does not depend on the hint
_UR_NEAR_SINGULAR = 1e-6


class Candidates:
    """Every solution (8 branches x per-axis turns) of N flange poses: `q` and `ok` (N, 8, dof, K);
    `code` (N, 8) the branch codes (OPW arms); for UR arms `arm()` the shoulder and elbow bits of a
    branch, `wrist` (N, 8, K) the wrist bit of each A5 turn and `singular` (N,) the poses left to
    `Robot.ik`."""

    def __init__(self, solver: ArmSolver, matrices: np.ndarray, hint=None) -> None:
        robot = solver.robot
        if robot.opw is not None:
            q, _ = ik_opw.solve_batch(robot.opw, matrices, hint)  # (N, 8, 6), NaN = unreachable
        else:
            q, _ = ik_ur.solve_batch(robot.ur, matrices, hint)
        # (N, 8, 6, K) views of turn-major arrays: a turn's (N, 8, 6) values are contiguous (choice.nearest
        # takes the turns one at a time)
        turned = np.add(q[None], solver.turns[:, None, None, None])  # (K, N, 8, 6)
        lower, upper, low, high = solver._bounds_by_turn
        ok = turned >= low  # within the limits widened by LIMIT_TOL (NaN compares False)
        ok &= turned <= high
        self.ok = ok.transpose(1, 2, 3, 0)
        self.q = np.clip(turned, lower, upper, out=turned).transpose(1, 2, 3, 0)
        self._solver = solver
        self._deg = None
        if robot.opw is not None:
            flip = wrist_flipped(solver.sign[4] * np.degrees(q[..., 4]) + np.degrees(solver.offset[4]))  # (N, 8)
            self.code = _ARM_BITS[None, :] + flip.astype(int)
            return
        self.code = None
        self.matrices, self.base = matrices, q
        self.ok &= _first_of_equals(q)[:, :, None, None]
        self._arm = _ArmBits(robot, q)
        self._rows = np.arange(len(q))  # these poses' rows in _arm (a part shares its whole's)
        self.wrist = solver.sign[4] * self.q[:, :, 4] + solver.offset[4] < 0.0  # (N, 8, K), as Robot.ik labels
        self.singular = _ur_near_singular(robot.ur, matrices)

    def arm(self, rows, branches) -> np.ndarray:
        """UR: the shoulder and elbow bits of branch `branches[i]` of pose `rows[i]` (made when first asked)."""
        return self._arm.of(self._rows[rows], branches)

    @property
    def deg(self) -> np.ndarray:
        """Axis values as the controller shows them (only flag constraints need them)."""
        if self._deg is None:
            s = self._solver
            self._deg = np.degrees(s.sign[None, None, :, None] * self.q + s.offset[None, None, :, None])
            for axis, source, factor in s.coupling:  # FANUC's J3 against the horizon
                self._deg[:, :, axis] += np.degrees(factor * self.q[:, :, source])
        return self._deg

    def take(self, rows) -> Candidates:
        part = object.__new__(Candidates)
        part.ok, part.q, part._solver = self.ok[rows], self.q[rows], self._solver
        part._deg = None if self._deg is None else self._deg[rows]
        part.code = None if self.code is None else self.code[rows]
        if self.code is None:
            part.matrices, part.base, part.wrist = self.matrices[rows], self.base[rows], self.wrist[rows]
            part.singular, part._arm, part._rows = self.singular[rows], self._arm, self._rows[rows]
        return part


_WEIGHTS = np.array([1.0, 0.7071, 0.5773, 0.4472, 0.3779, 0.3015, 0.2773, 0.2425])


def _first_of_equals(q: np.ndarray) -> np.ndarray:
    """(N, 8): False for a solution equal to an earlier one of its pose to 8 decimals (`Robot.ik`
    keeps the first of them). Values that round alike differ by at most 1e-8, so a weighted sum
    over the axes by at most 1e-8 times the weights' sum (a test of (N, 8, 8) numbers finds the few
    pairs to look at: the weights are not those of a sum the branches share, as q2 + q3 + q4 of
    the two elbow roots); only pairs within 2e-8 on every axis are rounded."""
    keep = np.ones(q.shape[:2], bool)
    total = q @ _WEIGHTS[:q.shape[-1]]  # NaN where unreachable: compares False
    first, second = np.triu_indices(q.shape[1], 1)  # every pair once, in order
    near = np.abs(total[:, first] - total[:, second]) <= 2e-8 * _WEIGHTS.sum() + 1e-12
    for n, pair in zip(*np.nonzero(near)):
        i, j = first[pair], second[pair]
        if keep[n, i] and np.all(np.abs(q[n, j] - q[n, i]) <= 2e-8) and _rounded(q[n, i]) == _rounded(q[n, j]):
            keep[n, j] = False
    return keep


def _rounded(q) -> tuple:
    return tuple(round(float(x), 8) for x in q)


def _ur_near_singular(ur, matrices: np.ndarray) -> np.ndarray:
    """(N,) the UR poses that may be at the wrist singularity (see _UR_NEAR_SINGULAR)."""
    rot = matrices[:, :3, :3]
    axis6 = rot @ ur.axis6_in_flange
    centre = rot @ ur.wrist_in_flange + matrices[:, :3, 3] - ur.o[0]
    along = np.abs(np.einsum("ij,ij->i", centre, axis6)) - abs(ur.offset)
    return (np.abs(axis6 @ ur.a[0]) < _UR_NEAR_SINGULAR) & (np.abs(along) < _UR_NEAR_SINGULAR)


class _ArmBits:
    """The shoulder and elbow bits of a UR arm's base solutions (N, 8, 6), as `Robot.branch` gives
    them (an FK each: made only for the solutions a choice reaches, and kept)."""

    def __init__(self, robot, q: np.ndarray) -> None:
        self.robot, self.q = robot, q
        self.bits = np.full(q.shape[:2], -1)

    def of(self, rows, branches) -> np.ndarray:
        bits = self.bits[rows, branches]
        new = bits < 0
        if new.any():
            rows, branches = rows[new], branches[new]
            bits[new] = self.bits[rows, branches] = self.robot.branch_codes(self.q[rows, branches]) & 6
        return bits


class ArmSolver:
    def __init__(self, robot) -> None:
        self.robot = robot
        self.lower = np.asarray(robot.lower, dtype=float)
        self.upper = np.asarray(robot.upper, dtype=float)
        self.sign = np.asarray(robot.controller.axis_sign or [1.0] * robot.dof, dtype=float)
        self.offset = np.asarray(robot.controller.axis_offset or [0.0] * robot.dof, dtype=float)
        self.coupling = tuple(getattr(robot.controller, "axis_coupling", ()))
        self.closed_form = robot.opw is not None and robot.dof == 6
        # solved in one batch: OPW arms and UR-type arms (their closed forms' solve_batch)
        self.batched = self.closed_form or robot.ur is not None and robot.dof == 6
        self.hint_axis = 3 if robot.opw is not None else 5  # the axis the closed form takes at a singularity
        # the whole turns that can bring a value in (-pi, pi] inside the limits
        low = int(np.ceil((self.lower.min() - np.pi) / (2 * np.pi) - 1e-9))
        high = int(np.floor((self.upper.max() + np.pi) / (2 * np.pi) + 1e-9))
        self.turns = 2.0 * np.pi * np.arange(min(low, 0), max(high, 0) + 1)
        limits = self.lower[None, None, None, :], self.upper[None, None, None, :]
        self._bounds_by_turn = (*limits, limits[0] - LIMIT_TOL, limits[1] + LIMIT_TOL)  # shaped for (K, N, 8, dof)

    def candidates(self, matrices: np.ndarray, hint=None) -> Candidates:
        """Every solution of (N, 4, 4) flange poses; `hint` (N,): the value of axis `hint_axis` the
        closed form takes at a singularity."""
        return Candidates(self, np.asarray(matrices, dtype=float), hint)

    def select(self, cands: Candidates, seeds: np.ndarray, constraints: Constraints):
        """(q (N, dof), found (N,), branch code (N,)): per point the allowed solution nearest the seed."""
        if cands.code is not None:
            return choice.nearest(cands.q, cands.ok, cands.code, lambda: cands.deg, seeds, constraints)
        return self._select_ur(cands, seeds, constraints)

    def _select_ur(self, cands: Candidates, seeds: np.ndarray, constraints: Constraints):
        """`select` for a UR arm. A wanted wrist bit keeps the A5 turns with that bit; the nearest
        branch is then taken, and where its shoulder and elbow bits are not the wanted ones the next
        nearest (the nearest allowed one, ties to the first, as `choice.nearest` decides), so the
        bits are made for few solutions."""
        want = np.asarray(constraints.branch)
        wants = want != ANY
        ok = cands.ok
        if wants.any():
            ok = ok.copy()
            ok[:, :, 4] &= (cands.wrist == (want & 1).astype(bool)[:, None, None]) | ~wants[:, None, None]
        axes = Constraints(np.full(len(want), ANY), constraints.sign, constraints.quadrant, constraints.turn)
        index = np.broadcast_to(np.arange(ok.shape[1]), ok.shape[:2])  # the branch index as the "code"
        q, found, best = choice.nearest(cands.q, ok, index, lambda: cands.deg, seeds, axes)
        everywhere = np.arange(len(want))
        arm = np.zeros(len(want), int)
        arm[found] = cands.arm(everywhere[found], best[found])
        wrong = found & wants & (arm != want & 6)
        while wrong.any():
            rows = np.flatnonzero(wrong)
            if ok is cands.ok:
                ok = ok.copy()
            ok[rows, best[rows]] = False
            q[rows], found[rows], best[rows] = choice.nearest(cands.q[rows], ok[rows], index[rows],
                                                              lambda: cands.deg[rows], seeds[rows], axes.take(rows))
            again = rows[found[rows]]
            arm[again] = cands.arm(again, best[again])
            wrong[rows] = found[rows] & (arm[rows] != want[rows] & 6)
        code = arm + (self.sign[4] * q[:, 4] + self.offset[4] < 0.0)
        q[~found], code[~found] = 0.0, ANY  # as Robot.ik's one by one
        rows = np.flatnonzero(cands.singular)
        if len(rows):
            q[rows], found[rows], code[rows] = self._solve_numeric(cands.matrices[rows], seeds[rows],
                                                                   constraints.take(rows))
        return q, found, code

    def solve(self, matrices, seeds, constraints: Constraints | None = None):
        """All points at once, each nearest its own seed."""
        matrices = np.asarray(matrices, dtype=float).reshape(-1, 4, 4)
        seeds = np.asarray(seeds, dtype=float).reshape(len(matrices), -1)
        constraints = constraints or Constraints.none(len(matrices))
        if not len(matrices):
            return np.zeros((0, self.robot.dof)), np.zeros(0, bool), np.zeros(0, int)
        if self.batched:
            return self.select(self.candidates(matrices, seeds[:, self.hint_axis]), seeds, constraints)
        return self._solve_numeric(matrices, seeds, constraints)

    def _solve_numeric(self, matrices, seeds, constraints):
        out = np.zeros((len(matrices), self.robot.dof))
        found = np.zeros(len(matrices), bool)
        codes = np.full(len(matrices), ANY)
        flagged = constraints.sign is not None or constraints.quadrant is not None or constraints.turn is not None
        for i, (matrix, seed) in enumerate(zip(matrices, seeds)):
            result = self.robot.ik(matrix, near=seed)
            want, row = int(constraints.branch[i]), constraints.row(i) if flagged else None
            for q, branch in zip(result.joints, result.branches):  # nearest first
                code = branch_code(branch)
                # without flag constraints `allows` is the branch test alone
                if self._allowed(q, code, row) if flagged else want == ANY or code == want:
                    out[i], found[i], codes[i] = q, True, code
                    break
        return out, found, codes

    def _allowed(self, q, code: int, c: Constraints) -> bool:
        return bool(choice.allows(c, [[code]], self.controller_deg(q)[None, None])[0, 0])

    def flags_batch(self, q: np.ndarray, codes: np.ndarray) -> list[ConfigFlags]:
        """flags() for many solutions at once (N, dof) and (N,)."""
        return encode_flags_batch(codes, self.controller_deg(q))

    def flags(self, q, code: int) -> ConfigFlags:
        """S/T and cf of a solution; an axis on a boundary (within the tolerance) counts as exactly
        on it, as a programmer would write it (A4 = -1e-7 deg is 0: T bit clear, cf4 = 0)."""
        return encode_flags_batch([int(code)], self.controller_deg(np.asarray(q, dtype=float)[None]))[0]

    def controller_deg(self, q) -> np.ndarray:
        """Axis values as the controller shows them (deg), for (dof,) or (N, dof) joints (rad)."""
        q = np.asarray(q, dtype=float)
        rad = self.sign * q + self.offset
        for axis, source, factor in self.coupling:
            rad[..., axis] += factor * q[..., source]
        return np.degrees(rad)
