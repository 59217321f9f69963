"""olp.robot.choice: the one rule that picks a joint solution, for Robot.ik and the batch solver."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.post.kinematics import ArmSolver
from olp.robot import choice
from olp.robot.configuration import ANY, AbbConfData, Branch, FanucConfig, KukaStatusTurn, encode_flags
from olp.robot.library import load_robot


@pytest.mark.parametrize("name", ["kuka_kr6_r900_sixx", "abb_irb2600", "fanuc_lrmate200id"])
def test_robot_ik_and_the_batch_solver_pick_the_same_solution(name):
    # the nearest allowed solution of Robot.ik (one pose) is what choice.nearest picks for many
    robot = load_robot(name)
    solver = ArmSolver(robot)
    rng = np.random.default_rng(5)
    qs = rng.uniform(robot.lower, robot.upper, (4, robot.dof))
    seeds = rng.uniform(robot.lower, robot.upper, (4, robot.dof))
    mats = robot.fk_batch(qs)
    for q, seed, matrix in zip(qs, seeds, mats):
        flags = encode_flags(robot.branch(q), robot.to_controller_deg(q))
        for want in (None, flags.branch, flags.kuka, flags.abb, flags.fanuc):
            best = robot.ik(matrix, near=seed, flags=None if isinstance(want, Branch) else want,
                            branch=want if isinstance(want, Branch) else None)
            picked, found, code = solver.solve(matrix[None], seed[None], choice.Constraints.of(want, robot.dof))
            assert bool(found[0]) == bool(best)
            if best:
                np.testing.assert_allclose(picked[0], best.best, atol=1e-12)
                assert code[0] == best.branches[0].code


def test_constraints_of_each_vendor_configuration():
    kuka = choice.Constraints.of(KukaStatusTurn(2, 0b010011), 6)
    assert kuka.branch.tolist() == [0] and kuka.sign.tolist() == [[-1, -1, 1, 1, -1, 1]]
    abb = choice.Constraints.of(AbbConfData(-1, 0, 2, 5), 6)
    assert abb.branch.tolist() == [5] and abb.quadrant.tolist() == [[-1, ANY, ANY, 0, ANY, 2]]
    fanuc = choice.Constraints.of(FanucConfig(flip=True, up=True, front=False, turns=(0, -1, 1)), 6)
    assert fanuc.branch.tolist() == [4] and fanuc.turn.tolist() == [[0, ANY, ANY, -1, ANY, 1]]
    assert choice.Constraints.of(None, 6).branch.tolist() == [ANY]
    with pytest.raises(TypeError):
        choice.Constraints.of("front", 6)


def test_allows_takes_an_axis_within_the_tolerance_of_a_boundary_for_both_sides():
    deg = np.array([[[10.0, 0.0, 0.0, -5e-4, 0.0, 180.0005]]])  # A4 just below 0, A6 just past 180
    code = np.array([[0]])
    assert choice.allows(choice.Constraints.of(KukaStatusTurn(2, 0), 6), code, deg)[0, 0]
    assert choice.allows(choice.Constraints.of(KukaStatusTurn(2, 0b1000), 6), code, deg)[0, 0]
    assert not choice.allows(choice.Constraints.of(KukaStatusTurn(2, 0b1), 6), code, deg)[0, 0]
    for turn in (0, 1):
        want = FanucConfig(flip=True, up=True, front=True, turns=(0, 0, turn))
        assert choice.allows(choice.Constraints.of(want, 6), code, deg)[0, 0]
    assert not choice.allows(choice.Constraints.of(Branch("back"), 6), code, deg)[0, 0]


def test_nearest_takes_per_axis_the_allowed_turn_nearest_the_seed_then_the_nearest_branch():
    two_pi = 2 * np.pi
    q = np.array([[[[0.5, 0.5 + two_pi], [0.0, 0.0]], [[-3.0, -3.0 + two_pi], [0.1, 0.1]]]])  # (1, 2, 2, 2)
    ok = np.ones_like(q, dtype=bool)
    code = np.array([[0, 4]])
    seed = np.array([[3.0, 0.0]])
    picked, found, codes = choice.nearest(q, ok, code, None, seed, choice.Constraints.none(1))
    np.testing.assert_allclose(picked[0], [-3.0 + two_pi, 0.1])  # branch 4 with its turn: 0.28 rad away
    assert found[0] and codes[0] == 4
    picked, found, codes = choice.nearest(q, ok, code, None, seed, choice.Constraints(np.array([0])))
    np.testing.assert_allclose(picked[0], [0.5, 0.0])
    ok[0, 0, 1] = False  # branch 0 has no allowed value on axis 2
    _, found, _ = choice.nearest(q, ok, code, None, seed, choice.Constraints(np.array([0])))
    assert not found[0]


def _turns_by_definition(q, lower, upper, tol=1e-10):
    """Every q + 2 pi k per axis within the limits widened by tol, clamped to them; all combinations."""
    import itertools

    options = []
    for value, lo, hi in zip(q, lower, upper):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            options.append([value])
            continue
        found = [min(max(value + 2 * np.pi * k, lo), hi) for k in range(-4, 5)
                 if lo - tol <= value + 2 * np.pi * k <= hi + tol]
        options.append(found)
    return [tuple(t) for t in itertools.product(*options)]


@pytest.mark.parametrize("name", ["kuka_kr6_r900_sixx", "abb_irb2600", "ur5e"])
def test_the_turn_table_gives_every_turn_within_the_limits(name):
    from olp.robot import ik_opw

    robot = load_robot(name)
    axes = ik_opw.turn_axes(robot.lower, robot.upper)
    rng = np.random.default_rng(11)
    edges = [robot.lower + 2 * np.pi * k + d for k in (-1, 0, 1) for d in (0.0, -5e-11, 5e-11, -3e-10, 2e-9)]
    edges += [robot.upper + 2 * np.pi * k + d for k in (-1, 0, 1) for d in (0.0, -5e-11, 5e-11, 3e-10, -2e-9)]
    values = [np.clip(e, -np.pi, np.pi) for e in edges] + list(rng.uniform(-np.pi, np.pi, (40, robot.dof)))
    for q in values:
        q = tuple(float(x) for x in q)
        assert ik_opw.turns_of(q, axes) == _turns_by_definition(q, robot.lower, robot.upper)
    rows, labels = ik_opw.turns_of_each([tuple(v) for v in values[:6]], list(range(6)), axes)
    assert rows == [t for i, v in enumerate(values[:6]) for t in _turns_by_definition(tuple(v), robot.lower,
                                                                                        robot.upper)]
    assert labels == [i for i, v in enumerate(values[:6]) for _ in _turns_by_definition(tuple(v), robot.lower,
                                                                                          robot.upper)]


def test_allows_one_gives_the_answers_of_allows():
    from olp.robot.configuration import FanucConfig as Fc

    rng = np.random.default_rng(2)
    tol = 1e-3
    for _ in range(300):
        deg = rng.choice([0.0, 90.0, -90.0, 180.0, -180.0, 540.0], 6) + rng.choice([0.0, tol / 2, -tol / 2, 2 * tol,
                                                                                     -2 * tol, 37.0], 6)
        code = int(rng.integers(0, 8))
        for want in (KukaStatusTurn(int(rng.integers(0, 8)), int(rng.integers(0, 64))),
                     AbbConfData(*[int(x) for x in rng.integers(-2, 2, 3)], int(rng.integers(0, 8))),
                     Fc(*[bool(x) for x in rng.integers(0, 2, 3)], tuple(int(x) for x in rng.integers(-1, 2, 3))),
                     Branch.of_code(int(rng.integers(0, 8))), None):
            one = choice.allows_one(choice.rules_of(want, 6), code, deg.tolist())
            assert one == bool(choice.allows(choice.Constraints.of(want, 6), [[code]], deg[None, None])[0, 0])


def _nearest_by_argmin(q, ok, code, seeds, constraints):
    """choice.nearest as one argmin over the turns (what it was written as): the reference."""
    gap = np.where(ok, np.abs(q - seeds[:, None, :, None]), np.inf)
    turn = np.argmin(gap, axis=-1)
    best_gap = np.take_along_axis(gap, turn[..., None], axis=-1)[..., 0]
    picked = np.take_along_axis(q, turn[..., None], axis=-1)[..., 0]
    cost = np.where(constraints.branch_allows(code), np.sum(best_gap**2, axis=-1), np.inf)
    best = np.argmin(cost, axis=-1)
    rows = np.arange(len(best))
    return picked[rows, best], np.isfinite(cost[rows, best]), code[rows, best]


@given(st.integers(0, 2**32 - 1), st.booleans())
@settings(max_examples=60, deadline=None)
def test_nearest_turn_by_turn_is_the_argmin_over_the_turns(seed, grid):
    # values on a coarse grid make equal gaps (ties go to the first turn, then the first branch)
    rng = np.random.default_rng(seed)
    n, b, dof, k = 7, 8, 6, 3
    q = rng.uniform(-7, 7, (n, b, dof, k))
    seeds = rng.uniform(-4, 4, (n, dof))
    if grid:
        q, seeds = np.round(q), np.round(seeds)
    ok = rng.random((n, b, dof, k)) < 0.8
    code = rng.integers(0, 8, (n, b))
    constraints = choice.Constraints(rng.choice([ANY, 0, 3], n))
    got = choice.nearest(q, ok, code, None, seeds, constraints)
    want = _nearest_by_argmin(q, ok, code, seeds, constraints)
    for a, w in zip(got, want):
        assert np.array_equal(a, w)
