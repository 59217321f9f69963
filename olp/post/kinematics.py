"""Batch inverse kinematics with configuration constraints, for post-processing many points.

A controller picks the joint solution of a Cartesian point from its configuration flags: KUKA's
S (branch) and T (sign of each axis), ABB's cfx (branch) and cf1/cf4/cf6 (quadrant of axes 1,
4, 6). `ArmSolver.select` does the same over all solutions and extra turns at once, by the one
rule of olp.robot.choice (`Constraints`, `nearest`: the order `Robot.ik` sorts by). OPW arms are
solved in one vectorised call; other arms fall back to `Robot.ik`.

Branch codes, flag encodings, the wrist rule and the boundary tolerance come from
olp.robot.configuration.
"""

from __future__ import annotations

import numpy as np

from olp.robot import choice, ik_opw
from olp.robot.choice import Constraints
from olp.robot.configuration import ANY, ConfigFlags, branch_code, encode_flags_batch, wrist_flipped

__all__ = ["ANY", "ArmSolver", "Candidates", "Constraints", "branch_code"]

LIMIT_TOL = 1e-10


# (shoulder, elbow) bits of the 8 closed-form solutions, in ik_opw.BRANCH_SIGNS order
_ARM_BITS = np.array([4 * (s < 0) + 2 * (e > 0) for s, e, _ in ik_opw.BRANCH_SIGNS])


class Candidates:
    """Every solution (8 branches x per-axis turns) of N flange poses."""

    def __init__(self, solver: ArmSolver, matrices: np.ndarray, q4_hint=None) -> None:
        robot = solver.robot
        q, _ = ik_opw.solve_batch(robot.opw, matrices, q4_hint)  # (N, 8, 6), NaN = unreachable
        turned = q[..., None] + solver.turns  # (N, 8, 6, K)
        lower = solver.lower[None, None, :, None]
        upper = solver.upper[None, None, :, None]
        self.ok = (turned >= lower - LIMIT_TOL) & (turned <= upper + LIMIT_TOL)  # NaN compares False
        self.q = np.clip(turned, lower, upper)
        self._solver = solver
        self._deg = None
        flip = wrist_flipped(solver.sign[4] * np.degrees(q[..., 4]) + np.degrees(solver.offset[4]))  # (N, 8)
        self.code = _ARM_BITS[None, :] + flip.astype(int)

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
        part.ok, part.q, part.code, part._solver = self.ok[rows], self.q[rows], self.code[rows], self._solver
        part._deg = None if self._deg is None else self._deg[rows]
        return part


class ArmSolver:
    def __init__(self, robot) -> None:
        self.robot = robot
        self.lower = np.asarray(robot.lower, dtype=float)
        self.upper = np.asarray(robot.upper, dtype=float)
        self.sign = np.asarray(robot.controller.axis_sign or [1.0] * robot.dof, dtype=float)
        self.offset = np.asarray(robot.controller.axis_offset or [0.0] * robot.dof, dtype=float)
        self.coupling = tuple(getattr(robot.controller, "axis_coupling", ()))
        self.closed_form = robot.opw is not None and robot.dof == 6
        # the whole turns that can bring a value in (-pi, pi] inside the limits
        low = int(np.ceil((self.lower.min() - np.pi) / (2 * np.pi) - 1e-9))
        high = int(np.floor((self.upper.max() + np.pi) / (2 * np.pi) + 1e-9))
        self.turns = 2.0 * np.pi * np.arange(min(low, 0), max(high, 0) + 1)

    def candidates(self, matrices: np.ndarray, q4_hint=None) -> Candidates:
        return Candidates(self, np.asarray(matrices, dtype=float), q4_hint)

    def select(self, cands: Candidates, seeds: np.ndarray, constraints: Constraints):
        """(q (N, dof), found (N,), branch code (N,)): per point the allowed solution nearest the seed."""
        return choice.nearest(cands.q, cands.ok, cands.code, lambda: cands.deg, seeds, constraints)

    def solve(self, matrices, seeds, constraints: Constraints | None = None):
        """All points at once, each nearest its own seed."""
        matrices = np.asarray(matrices, dtype=float).reshape(-1, 4, 4)
        seeds = np.asarray(seeds, dtype=float).reshape(len(matrices), -1)
        constraints = constraints or Constraints.none(len(matrices))
        if not len(matrices):
            return np.zeros((0, self.robot.dof)), np.zeros(0, bool), np.zeros(0, int)
        if self.closed_form:
            return self.select(self.candidates(matrices, seeds[:, 3]), seeds, constraints)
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
