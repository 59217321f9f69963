"""Batch inverse kinematics with configuration constraints, for post-processing many points.

A controller picks the joint solution of a Cartesian point from its configuration flags: KUKA's
S (branch) and T (sign of each axis), ABB's cfx (branch) and cf1/cf4/cf6 (quadrant of axes 1,
4, 6). `ArmSolver.select` does the same over all solutions and extra turns at once: per axis the
allowed turn nearest the seed, then the allowed branch nearest the seed (the order `Robot.ik`
sorts by). OPW arms are solved in one vectorised call; other arms fall back to `Robot.ik`.

Branch codes: 4 * (shoulder back) + 2 * (elbow down) + (wrist flip), the same bits as ABB's cfx.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.robot import ik_opw
from olp.robot.configuration import AbbConfData, Branch, ConfigFlags, KukaStatusTurn, encode_flags

ANY = -99  # "no constraint" in the sign, quadrant and branch arrays
LIMIT_TOL = 1e-10
# Within this many degrees of 0 (sign) or of a multiple of 90 (quadrant) an axis satisfies either
# reading: the pose's last decimal moves it that much, and both readings are the same solution.
BOUNDARY_TOL = 1e-3


def branch_code(branch: Branch) -> int:
    return 4 * (branch.shoulder == "back") + 2 * (branch.elbow == "down") + (branch.wrist == "flip")


def code_branch(code: int) -> Branch:
    return Branch("back" if code & 4 else "front", "down" if code & 2 else "up", "flip" if code & 1 else "noflip")


# (shoulder, elbow) bits of the 8 closed-form solutions, in ik_opw.BRANCH_SIGNS order
_ARM_BITS = np.array([4 * (s < 0) + 2 * (e > 0) for s, e, _ in ik_opw.BRANCH_SIGNS])


@dataclass
class Constraints:
    """Per point: `branch` (N,) code or ANY; `sign` (N, dof): +1 axis >= 0, -1 axis < 0, 0 any;
    `quadrant` (N, dof): floor(axis deg / 90) or ANY. Axis values as the controller shows them."""

    branch: np.ndarray
    sign: np.ndarray | None = None
    quadrant: np.ndarray | None = None

    @classmethod
    def none(cls, n: int) -> Constraints:
        return cls(np.full(n, ANY))

    def row(self, i: int) -> Constraints:
        return Constraints(
            self.branch[i : i + 1],
            None if self.sign is None else self.sign[i : i + 1],
            None if self.quadrant is None else self.quadrant[i : i + 1],
        )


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
        flip = (solver.sign[4] * q[..., 4] + solver.offset[4]) < 0.0  # (N, 8), as Robot.ik decides it
        self.code = _ARM_BITS[None, :] + flip.astype(int)

    @property
    def deg(self) -> np.ndarray:
        """Axis values as the controller shows them (only flag constraints need them)."""
        if self._deg is None:
            s = self._solver
            self._deg = np.degrees(s.sign[None, None, :, None] * self.q + s.offset[None, None, :, None])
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
        self.closed_form = robot.opw is not None and robot.dof == 6
        # the whole turns that can bring a value in (-pi, pi] inside the limits
        low = int(np.ceil((self.lower.min() - np.pi) / (2 * np.pi) - 1e-9))
        high = int(np.floor((self.upper.max() + np.pi) / (2 * np.pi) + 1e-9))
        self.turns = 2.0 * np.pi * np.arange(min(low, 0), max(high, 0) + 1)

    def candidates(self, matrices: np.ndarray, q4_hint=None) -> Candidates:
        return Candidates(self, np.asarray(matrices, dtype=float), q4_hint)

    def select(self, cands: Candidates, seeds: np.ndarray, constraints: Constraints):
        """(q (N, dof), found (N,), branch code (N,)): per point the allowed solution nearest the seed."""
        allowed = cands.ok.copy()
        if constraints.sign is not None:
            s = constraints.sign[:, None, :, None]
            allowed &= (s == 0) | ((s > 0) & (cands.deg >= -BOUNDARY_TOL)) | ((s < 0) & (cands.deg < BOUNDARY_TOL))
        if constraints.quadrant is not None:
            quad = constraints.quadrant[:, None, :, None]
            low = np.floor((cands.deg - BOUNDARY_TOL) / 90.0)
            high = np.floor((cands.deg + BOUNDARY_TOL) / 90.0)
            allowed &= (quad == ANY) | (low == quad) | (high == quad)
        gap = np.where(allowed, np.abs(cands.q - seeds[:, None, :, None]), np.inf)
        turn = np.argmin(gap, axis=-1)  # (N, 8, dof)
        best_gap = np.take_along_axis(gap, turn[..., None], axis=-1)[..., 0]
        q = np.take_along_axis(cands.q, turn[..., None], axis=-1)[..., 0]
        cost = np.sum(best_gap**2, axis=-1)  # inf if an axis has no allowed turn
        wanted = constraints.branch[:, None]
        cost = np.where((wanted == ANY) | (cands.code == wanted), cost, np.inf)
        best = np.argmin(cost, axis=-1)
        rows = np.arange(len(best))
        return q[rows, best], np.isfinite(cost[rows, best]), cands.code[rows, best]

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
        for i, (matrix, seed) in enumerate(zip(matrices, seeds)):
            result = self.robot.ik(matrix, near=seed)
            for q, branch in zip(result.solutions, result.branches):
                if self._allowed(q, branch_code(branch), constraints.row(i)):
                    out[i], found[i], codes[i] = q, True, branch_code(branch)
                    break
        return out, found, codes

    def _allowed(self, q, code: int, c: Constraints) -> bool:
        if c.branch[0] != ANY and c.branch[0] != code:
            return False
        deg = np.degrees(self.sign * q + self.offset)
        if c.sign is not None:
            for s, value in zip(c.sign[0], deg):
                if (s > 0 and value < -BOUNDARY_TOL) or (s < 0 and value >= BOUNDARY_TOL):
                    return False
        if c.quadrant is not None:
            for quad, value in zip(c.quadrant[0], deg):
                readings = (math.floor((value - BOUNDARY_TOL) / 90.0), math.floor((value + BOUNDARY_TOL) / 90.0))
                if quad != ANY and quad not in readings:
                    return False
        return True

    def flags_batch(self, q: np.ndarray, codes: np.ndarray) -> list[ConfigFlags]:
        """flags() for many solutions at once (N, dof) and (N,)."""
        deg = np.degrees(self.sign * np.asarray(q, dtype=float) + self.offset)
        nearest = 90.0 * np.round(deg / 90.0)
        deg = np.where(np.abs(deg - nearest) < BOUNDARY_TOL, nearest, deg)
        t = np.sum((deg[:, :6] < 0.0) * (1 << np.arange(min(6, deg.shape[1]))), axis=1)
        quadrant = np.floor(deg / 90.0).astype(int)
        out = []
        for row, code in enumerate(np.asarray(codes).tolist()):
            branch = _BRANCH_OF[code]
            s = (code >> 2 & 1) | ((0 if code & 2 else 1) << 1) | ((code & 1) << 2)
            abb = AbbConfData(int(quadrant[row, 0]), int(quadrant[row, 3]), int(quadrant[row, 5]), code)
            out.append(ConfigFlags(branch, KukaStatusTurn(s, int(t[row])), abb))
        return out

    def flags(self, q, code: int) -> ConfigFlags:
        """S/T and cf of a solution; an axis on a boundary (within BOUNDARY_TOL) counts as exactly
        on it, as a programmer would write it (A4 = -1e-7 deg is 0: T bit clear, cf4 = 0)."""
        return encode_flags(code_branch(int(code)), [_snap(v) for v in self.controller_deg(q)])

    def controller_deg(self, q) -> list[float]:
        return [math.degrees(s * v + o) for s, v, o in zip(self.sign, q, self.offset)]


def _snap(degrees: float) -> float:
    nearest = 90.0 * round(degrees / 90.0)
    return nearest if abs(degrees - nearest) < BOUNDARY_TOL else degrees


_BRANCH_OF = {code: code_branch(code) for code in range(8)}
