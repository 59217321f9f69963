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
# |axis 6 . axis 1| under which a UR pose may be at the wrist singularity (axis 6 parallel to axes
# 2-4, which are normal to axis 1): |sin| of the closed form's wrist angle is at least this, so
# elsewhere it is far above ik_ur.SINGULAR and q6 does not depend on the hint
_UR_NEAR_SINGULAR = 1e-6


class Candidates:
    """Every solution (8 branches x per-axis turns) of N flange poses: `q` and `ok` (N, 8, dof, K);
    `code` (N, 8) the branch codes (OPW arms); for UR arms `arm` (N, 8) the shoulder and elbow bits,
    `wrist` (N, 8, K) the wrist bit of each A5 turn and `singular` (N,) the poses left to `Robot.ik`."""

    def __init__(self, solver: ArmSolver, matrices: np.ndarray, hint=None) -> None:
        robot = solver.robot
        if robot.opw is not None:
            q, _ = ik_opw.solve_batch(robot.opw, matrices, hint)  # (N, 8, 6), NaN = unreachable
        else:
            q, _ = ik_ur.solve_batch(robot.ur, matrices, hint)
        turned = q[..., None] + solver.turns  # (N, 8, 6, K)
        lower = solver.lower[None, None, :, None]
        upper = solver.upper[None, None, :, None]
        self.ok = (turned >= lower - LIMIT_TOL) & (turned <= upper + LIMIT_TOL)  # NaN compares False
        self.q = np.clip(turned, lower, upper)
        self._solver = solver
        self._deg = None
        if robot.opw is not None:
            flip = wrist_flipped(solver.sign[4] * np.degrees(q[..., 4]) + np.degrees(solver.offset[4]))  # (N, 8)
            self.code = _ARM_BITS[None, :] + flip.astype(int)
            return
        self.code = None
        self.matrices = matrices
        self.ok &= _first_of_equals(q)[:, :, None, None]
        self.arm = _ur_arm_bits(robot, q)
        self.wrist = solver.sign[4] * self.q[:, :, 4] + solver.offset[4] < 0.0  # (N, 8, K), as Robot.ik labels
        axis6 = matrices[:, :3, :3] @ robot.ur.axis6_in_flange
        self.singular = np.abs(axis6 @ robot.ur.a[0]) < _UR_NEAR_SINGULAR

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
            part.matrices, part.arm, part.wrist = self.matrices[rows], self.arm[rows], self.wrist[rows]
            part.singular = self.singular[rows]
        return part


def _first_of_equals(q: np.ndarray) -> np.ndarray:
    """(N, 8): False for a solution equal to an earlier one of its pose to 8 decimals (`Robot.ik`
    keeps the first of them). Values that round alike differ by at most 1e-8: only such pairs are
    rounded."""
    keep = np.ones(q.shape[:2], bool)
    for i in range(q.shape[1] - 1):
        close = np.all(np.abs(q[:, i + 1:] - q[:, i:i + 1]) <= 2e-8, axis=-1)  # (N, 7 - i); NaN: False
        for n, j in zip(*np.nonzero(close)):
            if keep[n, i] and _rounded(q[n, i]) == _rounded(q[n, i + 1 + j]):
                keep[n, i + 1 + j] = False
    return keep


def _rounded(q) -> tuple:
    return tuple(round(float(x), 8) for x in q)


def _ur_arm_bits(robot, q: np.ndarray) -> np.ndarray:
    """(N, 8) shoulder and elbow bits of a UR arm's base solutions (N, 8, 6), as `Robot.branch` gives
    them (0 where unreachable)."""
    arm = np.zeros(q.shape[:2], int)
    reached = ~np.isnan(q[..., 0])
    if reached.any():
        arm[reached] = robot.branch_codes(q[reached]) & 6
    return arm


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

    def candidates(self, matrices: np.ndarray, hint=None) -> Candidates:
        """Every solution of (N, 4, 4) flange poses; `hint` (N,): the value of axis `hint_axis` the
        closed form takes at a singularity."""
        return Candidates(self, np.asarray(matrices, dtype=float), hint)

    def select(self, cands: Candidates, seeds: np.ndarray, constraints: Constraints):
        """(q (N, dof), found (N,), branch code (N,)): per point the allowed solution nearest the seed."""
        if cands.code is not None:
            return choice.nearest(cands.q, cands.ok, cands.code, lambda: cands.deg, seeds, constraints)
        # UR: a wanted wrist bit keeps the A5 turns with that bit; the branch test is then the arm bits'
        want = np.asarray(constraints.branch)
        wants = want != ANY
        ok = cands.ok
        if wants.any():
            ok = ok.copy()
            wrist_ok = cands.wrist[wants] == (want[wants] & 1).astype(bool)[:, None, None]
            ok[wants, :, 4] &= wrist_ok
        code = cands.arm + np.where(wants, want & 1, 0)[:, None]
        q, found, code = choice.nearest(cands.q, ok, code, lambda: cands.deg, seeds, constraints)
        code = (code & 6) + (self.sign[4] * q[:, 4] + self.offset[4] < 0.0)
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
