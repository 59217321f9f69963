"""The batch solver of a UR arm (olp.post.kinematics.ArmSolver over ik_ur.solve_batch) picks what
Robot.ik picks one pose at a time: the nearest solution with the wanted configuration, its wrist
bit that of A5 as turned (UR's A5 turns through +-360 deg), duplicates dropped, poses at the wrist
singularity solved near their own seed."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.post.kinematics import ANY, ArmSolver, Constraints
from olp.robot import native
from olp.robot.library import load_robot


@pytest.fixture(scope="module")
def ur5e():
    return load_robot("ur5e")


def one_by_one(solver, mats, seeds, wanted):
    """The answer of Robot.ik pose by pose (the solver's path for arms without a batch)."""
    return solver._solve_numeric(mats, seeds, Constraints(np.asarray(wanted)))


def assert_same(batch, single, seeds, ties: int = 0):
    """The same answers, but for at most `ties` points where two solutions are equally near the
    seed (to rounding: Robot.ik sorts by the squared distance, the batch takes per axis the nearest
    turn; both are the nearest). Without the compiled kernel the numpy batch and the Python closed
    form differ by ~1e-12, which can change which of two solutions equal to 8 decimals (a stretched
    elbow) is kept: such twins are the same solution."""
    q, found, code = batch
    q1, found1, code1 = single
    np.testing.assert_array_equal(found, found1)
    differ = (code != code1) | np.any(np.abs(q - q1) > 1e-12, axis=1)
    twins = np.all(np.abs(q - q1) <= 1e-7, axis=1)
    tie = differ & ~twins
    distance = np.sum((q - seeds) ** 2, axis=1), np.sum((q1 - seeds) ** 2, axis=1)
    np.testing.assert_allclose(distance[0][tie], distance[1][tie], rtol=1e-12, atol=1e-12)
    assert tie.sum() <= ties
    if native.kernel is not None:  # compiled: the same closed form pose by pose, no twin changes
        assert (differ & twins).sum() == 0


def edge_joints(robot, rng, n):
    """Random joints, and joints at the edges: A5 at 0 (the wrist singularity) and just beside it,
    A3 at or next to 0 (stretched: two solutions equal to 8 decimals), A5 near +-180 deg, axes near
    their limits."""
    q = rng.uniform(robot.lower, robot.upper, (n, robot.dof))
    q[0::7, 4] = 0.0
    q[1::7, 4] = rng.choice([1e-7, -1e-7, 1e-5, -3e-4], len(q[1::7]))
    q[2::7, 2] = rng.choice([0.0, 1e-9, -1e-9], len(q[2::7]))
    q[3::7, 4] = np.pi - rng.uniform(0.0, 1e-6, len(q[3::7]))
    q[4::7] = np.clip(q[4::7], robot.lower + 1e-9, robot.upper - 1e-9)
    q[5::7, 0] = robot.upper[0] * rng.choice([1.0, -1.0], len(q[5::7]))
    return q


def test_the_batch_picks_what_robot_ik_picks_for_every_wanted_branch(ur5e):
    solver = ArmSolver(ur5e)
    assert solver.batched and not solver.closed_form  # a batch, but no OPW arm (reach maps need one)
    rng = np.random.default_rng(3)
    q = edge_joints(ur5e, rng, 70)
    mats = ur5e.fk_batch(q)
    seeds = rng.uniform(ur5e.lower, ur5e.upper, q.shape)
    seeds[::3] = q[::3] + rng.normal(0.0, 0.05, q[::3].shape)  # seeds near the solution, as a program's
    seeds[2::7] = q[2::7]  # at the stretched elbow Robot.ik keeps the first of the two equal solutions
    codes = ur5e.branch_codes(q)
    for wanted in (np.full(len(q), ANY), codes, (codes + 1) % 8, rng.integers(0, 8, len(q))):
        # (a seed at another branch's solution is pi from its flipped twin on A6: ties)
        assert_same(solver.solve(mats, seeds, Constraints(wanted)), one_by_one(solver, mats, seeds, wanted), seeds,
                    ties=2)


def test_a_whole_turn_of_a5_changes_the_wrist_bit(ur5e):
    solver = ArmSolver(ur5e)
    q = np.array([[0.3, -1.2, 1.1, -1.4, 0.8, 0.2]])
    mats = ur5e.fk_batch(q)
    turned = q.copy()
    turned[0, 4] -= 2 * np.pi  # the same pose with A5 at 0.8 - 360 deg: the wrist flipped
    flip = int(ur5e.branch_codes(turned)[0])
    assert flip == int(ur5e.branch_codes(q)[0]) + 1
    for seed, want in ((q, ANY), (turned, ANY), (q, flip), (turned, flip - 1)):
        found_q, found, code = solver.solve(mats, seed, Constraints(np.array([want])))
        assert found[0]
        expected = turned if want == flip or want == ANY and seed is turned else q
        np.testing.assert_allclose(found_q, expected, atol=1e-9)
        assert code[0] == int(ur5e.branch_codes(expected)[0])


def test_poses_at_the_wrist_singularity_take_q6_from_their_own_seed(ur5e):
    # the candidates are made once (solve_program: with q6 = 0 at the singularity for the targets
    # chained along the program), then chosen near seeds that change from round to round
    solver = ArmSolver(ur5e)
    q = np.array([[0.3, -1.2, 1.1, -1.4, 0.0, 0.2]] * 3 + [[0.3, -1.2, 1.1, -1.4, 0.5, 0.2]])
    mats = ur5e.fk_batch(q)
    seeds = q.copy()
    seeds[:, 5] = [0.2, 1.0, -2.0, 1.0]
    cands = solver.candidates(mats, np.zeros(len(q)))
    assert cands.singular.tolist() == [True, True, True, False]
    batch = solver.select(cands, seeds, Constraints(np.full(len(q), ANY)))
    assert_same(batch, one_by_one(solver, mats, seeds, np.full(len(q), ANY)), seeds)
    assert len(set(np.round(batch[0][:3, 5], 6))) == 3  # each its own q6


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_the_batch_and_robot_ik_agree_on_random_poses_and_seeds(seed):
    robot = load_robot("ur5e")
    solver = ArmSolver(robot)
    rng = np.random.default_rng(seed)
    q = edge_joints(robot, rng, 8)
    mats = robot.fk_batch(q)
    seeds = rng.uniform(robot.lower, robot.upper, q.shape)
    wanted = np.where(rng.random(len(q)) < 0.5, ANY, robot.branch_codes(q))
    assert_same(solver.solve(mats, seeds, Constraints(wanted)), one_by_one(solver, mats, seeds, wanted), seeds)


def test_solutions_equal_to_8_decimals_are_dropped_as_robot_ik_drops_them():
    from olp.post.kinematics import _first_of_equals
    from olp.robot.robot import _unique

    rng = np.random.default_rng(8)
    q = rng.uniform(-np.pi, np.pi, (200, 8, 6))
    for n in range(200):  # near twins: some round alike, some do not
        i, j = sorted(rng.choice(8, 2, replace=False))
        q[n, j] = q[n, i] + rng.choice([0.0, 1e-12, -3e-10, 2e-9], 6) * (1.0 if n % 2 else 7.0)
        if n % 3 == 0:
            q[n, j, 2] = np.round(q[n, i, 2], 8) + 4.9999999e-9 * rng.choice([1, -1])
        if n % 5 == 0:
            q[n, int(rng.integers(8))] = np.nan  # unreachable
    keep = _first_of_equals(q)
    for n in range(200):
        rows = [(tuple(q[n, b]), b) for b in range(8) if not np.isnan(q[n, b, 0])]
        kept = {b for _, b in _unique(rows)}
        assert {b for b in range(8) if keep[n, b] and not np.isnan(q[n, b, 0])} == kept
    assert 30 < (~keep).sum() < 170


def test_an_imported_point_without_joints_used_twice_is_solved_once(tmp_path):
    # the import solves the flange poses, the written joints' TCP and the points' branches in batches;
    # a point whose joints the first move's solution gave is checked at the second move as well
    from olp.cell import load_cell
    from olp.geometry import rotations as rot
    from olp.post import load_post
    from tests.post.conftest import CELLS

    cell = load_cell(CELLS / "ur_pick")
    robot = load_robot(cell.robot().model)
    flange = robot.fk_batch(np.array([[0.3, -1.4, 1.2, -1.3, -1.5, 0.4]]))[0]
    pose = ", ".join(repr(float(v)) for v in [*flange[:3, 3], *rot.matrix_to_rotvec(flange[:3, :3])])
    path = tmp_path / "twice.script"
    path.write_text(f"def twice():\n  global p_A = p[{pose}]\n  movel(p_A, v=0.1)\n  movel(p_A, v=0.2)\n"
                    "  movej([0.3, -1.4, 1.2, -1.3, -1.5, 0.4], v=0.5)\nend\n", encoding="utf-8")
    back = load_post("ur_script").import_(path, cell=cell)
    assert [i.kind for i in back.issues if i.severity != "info"] == []
    point = back.program.points["A"]
    hint = np.asarray(point.joints_hint)
    np.testing.assert_allclose(robot.fk_batch(hint[None])[0], flange, atol=1e-9)
    assert point.branch == robot.branch(hint)
    assert [back.program.resolve(ins.target) for ins in back.program.instructions[:2]] == [point, point]


def test_a_horizontal_tool_axis_away_from_the_singularity_is_solved_in_the_batch(ur5e):
    # axis 6 normal to axis 1 is needed for the wrist singularity, not enough: such poses stay in the batch
    from olp.robot.kinematics import axis_rotation

    solver = ArmSolver(ur5e)
    q = np.array([[0.4, -1.3, 1.4, -0.6, 0.9, 0.3], [-0.8, -1.9, 1.0, 0.4, -1.2, 2.0]])
    mats = ur5e.fk_batch(q)
    for m in mats:  # the orientation turned until axis 6 is horizontal (in the plane normal to axis 1)
        axis6 = m[:3, :3] @ ur5e.ur.axis6_in_flange
        vertical = ur5e.ur.a[0]
        level = axis6 - (axis6 @ vertical) * vertical
        level /= np.linalg.norm(level)
        turn = np.cross(axis6, level)
        m[:3, :3] = axis_rotation(turn / np.linalg.norm(turn), np.arcsin(np.linalg.norm(turn))) @ m[:3, :3]
        assert abs((m[:3, :3] @ ur5e.ur.axis6_in_flange) @ vertical) < 1e-12
    seeds = q + 0.01
    cands = solver.candidates(mats, np.zeros(len(q)))
    assert not cands.singular.any()
    batch = solver.select(cands, seeds, Constraints(np.full(len(q), ANY)))
    assert batch[1].all()
    assert_same(batch, one_by_one(solver, mats, seeds, np.full(len(q), ANY)), seeds)
