"""Choosing a joint solution: the one rule of `Robot.ik` (one pose) and `olp.post.kinematics.ArmSolver`
(many poses at once).

A wanted configuration is a `Constraints`: per point a branch code (or ANY) and, per axis, a sign
(KUKA's Turn), a quadrant (ABB's cf1/cf4/cf6) or a turn number (FANUC's J1/J4/J6 turns), each judged
on the axis value as the controller shows it, with the one boundary tolerance of
olp.robot.configuration (an axis that close to a boundary satisfies both readings). `Constraints.of`
turns a Branch, KukaStatusTurn, AbbConfData or FanucConfig into one.

`allows` says which candidates have the wanted configuration (`allows_one`: the same for one
candidate in plain floats, as `Robot.ik` tests them); `nearest` picks per point the allowed
solution nearest the seed: per axis the allowed turn nearest the seed, then the branch with the
least squared distance (ties: the first in branch order). `Robot.ik` lists every allowed solution
in that order (its first is `nearest`'s pick).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from olp.robot.configuration import (
    ANY, BOUNDARY_TOL_DEG, AbbConfData, Branch, FanucConfig, KukaStatusTurn, abb_quadrant_wants, code_of_kuka_status,
    quadrant_allows, sign_allows, turn_allows, turn_signs,
)


@dataclass
class Constraints:
    """Per point: `branch` (N,) code or ANY; `sign` (N, dof): +1 axis >= 0, -1 axis < 0, 0 any;
    `quadrant` (N, dof): floor(axis deg / 90) or ANY; `turn` (N, dof): the turn number k of an axis
    in (360 k - 180, 360 k + 180] deg, or ANY. Axis values as the controller shows them."""

    branch: np.ndarray
    sign: np.ndarray | None = None
    quadrant: np.ndarray | None = None
    turn: np.ndarray | None = None

    @classmethod
    def none(cls, n: int) -> Constraints:
        return cls(np.full(n, ANY))

    @classmethod
    def of(cls, want, dof: int) -> Constraints:
        """One point's constraints from a Branch, KukaStatusTurn, AbbConfData or FanucConfig (None: any)."""
        if want is None:
            return cls.none(1)
        if isinstance(want, Branch):
            return cls(np.array([want.code]))
        if isinstance(want, KukaStatusTurn):
            return cls(np.array([code_of_kuka_status(want.s)]), sign=np.array([turn_signs(want.t, dof)]))
        if isinstance(want, AbbConfData):
            return cls(np.array([want.cfx]), quadrant=np.array([abb_quadrant_wants(want, dof)]))
        if isinstance(want, FanucConfig):
            turn = [ANY] * dof
            for axis, number in zip(FanucConfig.TURN_AXES, want.turns):
                if axis < dof:
                    turn[axis] = number
            return cls(np.array([want.code]), turn=np.array([turn]))
        raise TypeError(f"cannot match a configuration of type {type(want).__name__}")

    def row(self, i: int) -> Constraints:
        return self.take(slice(i, i + 1))

    def take(self, rows) -> Constraints:
        arrays = (self.branch, self.sign, self.quadrant, self.turn)
        return Constraints(*(None if a is None else a[rows] for a in arrays))

    def axes_allow(self, deg: np.ndarray, shape: str = "") -> np.ndarray | bool:
        """Where axis values (deg, as the controller shows them) satisfy the per-axis constraints.
        `deg` is (N, ..., dof) for `shape` "" or (N, ..., dof, K) (K turns per axis) for "turns"; the
        constraints' (N, dof) rows broadcast over the middle dimensions. True where none apply."""
        allowed = True
        for wants, test in ((self.sign, sign_allows), (self.quadrant, quadrant_allows), (self.turn, turn_allows)):
            if wants is not None:
                allowed = allowed & test(_spread(wants, deg.ndim, shape == "turns"), deg)
        return allowed

    def branch_allows(self, code: np.ndarray) -> np.ndarray:
        """Where branch codes (N, M) are the wanted ones."""
        wanted = self.branch.reshape(-1, *([1] * (np.ndim(code) - 1)))
        return (wanted == ANY) | (code == wanted)


def _spread(wants: np.ndarray, ndim: int, turns: bool) -> np.ndarray:
    """(N, dof) constraint rows shaped to broadcast against (N, ..., dof[, K])."""
    middle = ndim - 2 - turns
    shaped = wants.reshape(wants.shape[0], *([1] * middle), wants.shape[1])
    return shaped[..., None] if turns else shaped


@lru_cache(maxsize=256)
def rules_of(want, dof: int) -> tuple:
    """`Constraints.of(want, dof)` as plain numbers for `allows_one` (wanted configurations are frozen
    values: each is converted once): (branch code, per axis (sign, quadrant, turn))."""
    c = Constraints.of(want, dof)
    per_axis = [[0 if c.sign is None else int(c.sign[0, a]), ANY if c.quadrant is None else int(c.quadrant[0, a]),
                 ANY if c.turn is None else int(c.turn[0, a])] for a in range(dof)]
    return int(c.branch[0]), tuple((a, *rule) for a, rule in enumerate(per_axis) if rule != [0, ANY, ANY])


def allows_one(rules: tuple, code: int, deg) -> bool:
    """`allows` for one candidate, with `rules_of` a wanted configuration and the controller's axis
    values as plain floats (a list): the same rules, without numpy's per-call cost (Robot.ik tests
    every candidate of a pose)."""
    branch, axes = rules
    if branch != ANY and code != branch:
        return False
    tol = BOUNDARY_TOL_DEG
    for axis, sign, quadrant, turn in axes:
        value = deg[axis]
        if sign > 0 and not value >= -tol or sign < 0 and not value < tol:
            return False
        if quadrant != ANY and math.floor((value - tol) / 90.0) != quadrant \
                and math.floor((value + tol) / 90.0) != quadrant:
            return False
        if turn != ANY and not 360.0 * turn - 180.0 - tol <= value <= 360.0 * turn + 180.0 + tol:
            return False
    return True


def allows(constraints: Constraints, code, deg) -> np.ndarray:
    """Which candidates have the wanted configuration: branch codes (N, M) and the controller's axis
    values (N, M, dof) in deg; (N, M) booleans."""
    allowed = constraints.branch_allows(np.asarray(code))
    return allowed & np.all(constraints.axes_allow(np.asarray(deg, dtype=float)), axis=-1)


def nearest(q: np.ndarray, ok: np.ndarray, code: np.ndarray, deg, seeds: np.ndarray, constraints: Constraints):
    """Per point the allowed solution nearest its seed. q (N, B, dof, K): every branch's values with
    each whole turn, ok (N, B, dof, K): inside the limits, code (N, B): the branch codes, deg: the
    controller's axis values of q (an array or a function giving it, called only for flag
    constraints), seeds (N, dof). (q (N, dof), found (N,), code (N,)).

    The turns are compared one at a time (a later turn replaces the pick only if strictly nearer:
    the first of equal gaps, as argmin over them), on (N, B, dof) numbers instead of indexing the
    (N, B, dof, K) ones."""
    allowed = ok
    if constraints.sign is not None or constraints.quadrant is not None or constraints.turn is not None:
        allowed = ok & constraints.axes_allow(deg() if callable(deg) else deg, "turns")
    s = seeds[:, None, :]
    best_gap = np.abs(q[..., 0] - s)
    best_gap[~allowed[..., 0]] = np.inf
    picked = q[..., 0].copy()
    for k in range(1, q.shape[-1]):
        qk = q[..., k]
        gap = np.abs(qk - s)
        nearer = gap < best_gap
        nearer &= allowed[..., k]
        np.copyto(best_gap, gap, where=nearer)
        np.copyto(picked, qk, where=nearer)
    cost = np.sum(best_gap**2, axis=-1)  # inf if an axis has no allowed turn
    cost = np.where(constraints.branch_allows(code), cost, np.inf)
    best = np.argmin(cost, axis=-1)
    rows = np.arange(len(best))
    return picked[rows, best], np.isfinite(cost[rows, best]), code[rows, best]
