"""The compiled IK kernel (olp/robot/_ikkernel.c) against the Python code, which is the reference:
the same solutions (joints within 1e-12), the same branch codes, in the same order, as many; for
one pose (Robot.ik, ik_opw.solve) and for batches (ik_opw.solve_batch), on every closed-form robot
of robots/, on random poses and on the singular and boundary ones."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from contextlib import contextmanager
from functools import lru_cache

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from olp.robot import ik_opw, ik_ur, native
from olp.robot.configuration import Branch
from olp.robot.library import load_robot

COMPILED = native.kernel
TOL = 1e-12
OPW = ["abb_irb120", "abb_irb2600", "fanuc_cr35ia", "fanuc_lrmate200id", "fanuc_r2000ib_165f",
       "kuka_kr16_2", "kuka_kr6_r900_sixx"]

needs_kernel = pytest.mark.skipif(COMPILED is None, reason="the IK kernel is not built (or OLP_PURE_PYTHON=1)")


def test_the_kernel_is_built_in_this_checkout():
    if os.environ.get("OLP_PURE_PYTHON", "").strip() not in ("", "0"):
        pytest.skip("OLP_PURE_PYTHON is set")
    assert COMPILED is not None, "olp/robot/_ikkernel.c is not built: run scripts/bootstrap (pip install -e .)"


def test_every_opw_robot_of_the_library_is_tested():
    from olp.robot.library import robot_names

    assert sorted(n for n in robot_names() if load_robot(n).solver == "opw") == OPW


@contextmanager
def python_only():
    native.kernel = None
    try:
        yield
    finally:
        native.kernel = COMPILED


@lru_cache(maxsize=None)
def robot(name):
    return load_robot(name)


def same_answer(compiled, python, what):
    assert compiled.branches == python.branches, what
    assert compiled.joints.shape == python.joints.shape, what
    if len(python):
        assert np.max(np.abs(compiled.joints - python.joints)) <= TOL, what
        assert compiled.joints.flags.writeable


def same_rows(compiled, python, what):
    (rows_c, labels_c), (rows_p, labels_p) = compiled, python
    assert list(labels_c) == list(labels_p), what
    assert len(rows_c) == len(rows_p), what
    if rows_p:
        assert np.max(np.abs(np.array(rows_c) - np.array(rows_p))) <= TOL, what


def special_joints(r, draw):
    """Joints in the limits, often on the cases the kernel must get right: a wrist singularity
    (q5 at or near 0), the elbow stretched, an axis on or next to a limit, q4/q6 next to +-pi."""
    q = np.array([draw(st.floats(float(lo), float(hi))) for lo, hi in zip(r.lower, r.upper)])
    kind = draw(st.sampled_from(["random", "wrist", "near_wrist", "elbow", "limit", "pi"]))
    if kind == "wrist":
        q[4] = 0.0
    elif kind == "near_wrist":
        q[4] = draw(st.sampled_from([1e-13, -1e-12, 1e-11, 3e-9, -1e-7]))
    elif kind == "elbow":
        q[2] = -r.opw.s3 * (r.opw.elbow_stretched + draw(st.sampled_from([0.0, 1e-9, -1e-7, math.pi])))
    elif kind == "limit":
        axis = draw(st.integers(0, 5))
        q[axis] = (r.lower if draw(st.booleans()) else r.upper)[axis] + draw(st.sampled_from([0.0, 1e-11, -1e-11, 1e-9]))
    elif kind == "pi":
        axis = draw(st.sampled_from([3, 5]))
        q[axis] = draw(st.sampled_from([math.pi, -math.pi, math.pi - 1e-12, math.pi + 1e-12]))
    return q


def special_pose(r, q, draw):
    """The flange pose of q; sometimes moved so that the wrist centre is on axis 1 (the shoulder
    singularity: both shoulder roots alike) or far out of reach."""
    m = r.fk_matrix(q)
    kind = draw(st.sampled_from(["fk", "fk", "fk", "shoulder", "away"]))
    if kind == "shoulder":
        centre = m[:3, :3] @ r.opw.wrist_in_flange + m[:3, 3]
        xy = centre[:2]
        norm = np.linalg.norm(xy)
        goal = xy / norm * abs(r.opw.lateral) if norm > 0 and r.opw.lateral else np.zeros(2)
        m[:2, 3] += goal - xy
    elif kind == "away":
        m[:3, 3] *= 10.0
    return m


@needs_kernel
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_robot_ik_compiled_is_the_python_answer(data):
    name = data.draw(st.sampled_from(OPW))
    r = robot(name)
    q = special_joints(r, data.draw)
    m = special_pose(r, q, data.draw)
    near = data.draw(st.sampled_from(["home", "q", "random"]))
    near = None if near == "home" else q if near == "q" else special_joints(r, data.draw)
    within = data.draw(st.booleans())
    compiled = r.ik(m, near=near, within_limits=within)
    with python_only():
        python = r.ik(m, near=near, within_limits=within)
    same_answer(compiled, python, (name, q.tolist(), m.tolist()))
    # the unsorted rows the branch and flag filters read
    at = r.home if near is None else np.asarray(near, float)
    rows = r._ik_opw(m, at, within)
    with python_only():
        same_rows(rows, r._ik_opw(m, at, within), (name, q.tolist()))
    # the closed form alone
    hint = data.draw(st.sampled_from([0.0, float(q[3]), 4.0]))
    found = ik_opw.solve(r.opw, m, q4_hint=hint)
    with python_only():
        expected = ik_opw.solve(r.opw, m, q4_hint=hint)
    assert [i for i, _ in found] == [i for i, _ in expected]
    for (_, a), (_, b) in zip(found, expected):
        assert max(abs(x - y) for x, y in zip(a, b)) <= TOL


@needs_kernel
def test_filters_and_other_inputs_give_the_python_answer():
    r = robot("kuka_kr6_r900_sixx")
    q = np.radians([20, -70, 100, 30, 40, 50])
    m = r.fk_matrix(q)
    flags = r.config_flags(q)
    calls = [dict(), dict(branch=Branch("front", "up", "noflip")), dict(flags=flags.kuka), dict(flags=flags.abb),
             dict(near=[0, 0, 0, 0, 0, 0]), dict(near=(q * 1.1).tolist()), dict(near=np.stack([q, q], axis=1)[:, 0]),
             dict(near=np.repeat(q, 2)[::2])]
    inputs = [m, m.tolist(), np.asfortranarray(m), m.astype(np.float32), m.astype(int), r.fk(q), m[:3],
              np.tile(m, (1, 2))[:, ::2]]
    for call in calls:
        for pose in inputs:
            compiled = r.ik(pose, **call)
            with python_only():
                python = r.ik(pose, **call)
            same_answer(compiled, python, (call, type(pose)))
    with pytest.raises((TypeError, ValueError, IndexError)):
        ik_opw.solve(r.opw, "not a matrix")


@needs_kernel
@pytest.mark.parametrize("name", OPW)
def test_batch_compiled_is_the_numpy_answer(name):
    r = robot(name)
    rng = np.random.default_rng(len(name))
    qs = rng.uniform(r.lower, r.upper, (600, 6))
    qs[:50, 4] = 0.0  # wrist singular: q4 takes the hint
    qs[50:100, 4] = rng.choice([1e-13, 1e-11, -1e-9], 50)
    mats = r.fk_batch(qs)
    mats[100:150, :3, 3] *= 5.0  # out of reach
    hints = rng.uniform(-4, 4, len(qs))
    for hint in (None, hints):
        compiled, ok = ik_opw.solve_batch(r.opw, mats, hint)
        with python_only():
            python, ok_python = ik_opw.solve_batch(r.opw, mats, hint)
        assert np.array_equal(ok, ok_python)
        assert np.array_equal(np.isnan(compiled), np.isnan(python))
        assert np.nanmax(np.abs(compiled - python)) <= TOL
    q_ik, ok_ik = r.ik_batch(mats[:10])
    with python_only():
        q_py, ok_py = r.ik_batch(mats[:10])
    assert np.array_equal(ok_ik, ok_py) and np.allclose(q_ik, q_py, atol=TOL, equal_nan=True)


@needs_kernel
def test_the_batch_atan2_is_within_two_ulps_of_libm():
    rng = np.random.default_rng(3)
    n = 200_000
    y = rng.standard_normal(n) * np.exp(rng.uniform(-40, 40, n))
    x = rng.standard_normal(n) * np.exp(rng.uniform(-40, 40, n))
    special = np.array([0.0, -0.0, 1.0, -1.0, np.inf, -np.inf, np.nan, 5e-324, -5e-324, 1e308])
    y = np.concatenate([y, np.repeat(special, len(special)), x[:1000], -x[:1000]])
    x = np.concatenate([x, np.tile(special, len(special)), x[:1000], x[:1000]])
    out = np.empty_like(y)
    COMPILED.atan2_batch(y, x, out)
    expected = np.arctan2(y, x)
    assert np.array_equal(np.isnan(out), np.isnan(expected))
    fine = ~np.isnan(expected)
    assert np.array_equal(np.signbit(out[fine]), np.signbit(expected[fine]))
    ulps = np.abs(out[fine] - expected[fine]) / np.spacing(np.abs(expected[fine])).clip(5e-324)
    assert ulps.max() <= 2.0


@needs_kernel
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_ur_ik_compiled_is_the_python_answer(data):
    """UR-type: ik_ur.solve, the branch labels (the kernel's FK, Robot.branch where it is unsure) and
    the turns of +-360 deg axes, sorted; on random joints and on the wrist and elbow singularities."""
    r = robot("ur5e")
    q = np.array([data.draw(st.floats(float(lo), float(hi))) for lo, hi in zip(r.lower, r.upper)])
    kind = data.draw(st.sampled_from(["random", "wrist", "elbow", "shoulder"]))
    if kind == "wrist":
        q[4] = data.draw(st.sampled_from([0.0, math.pi, 1e-10, -1e-8]))
    elif kind == "elbow":
        q[2] = data.draw(st.sampled_from([0.0, math.pi, 1e-10]))
    m = r.fk_matrix(q)
    if kind == "shoulder":  # the wrist centre over the base: q1 is free
        m[:2, 3] -= (m[:3, :3] @ r.ur.wrist_in_flange + m[:3, 3])[:2] * data.draw(st.sampled_from([1.0, 0.999999]))
    near = data.draw(st.sampled_from([None, q]))
    compiled = r.ik(m, near=near)
    with python_only():
        python = r.ik(m, near=near)
    same_answer(compiled, python, (kind, q.tolist()))
    at = r.home if near is None else near
    rows = r._ik_ur(m, at, True)
    with python_only():
        same_rows(rows, r._ik_ur(m, at, True), (kind, q.tolist()))
    found = ik_ur.solve(r.ur, m, q6_hint=float(at[5]))
    with python_only():
        expected = ik_ur.solve(r.ur, m, q6_hint=float(at[5]))
    assert [i for i, _ in found] == [i for i, _ in expected]
    for (_, a), (_, b) in zip(found, expected):
        assert max(abs(x - y) for x, y in zip(a, b)) <= TOL
    branch = data.draw(st.sampled_from([None, Branch("front", "up", "noflip"), Branch("back", "down", "flip")]))
    if branch is not None:
        compiled = r.ik(m, branch=branch)
        with python_only():
            same_answer(compiled, r.ik(m, branch=branch), (kind, q.tolist()))


@needs_kernel
def test_the_ur_labels_are_those_of_robot_branch():
    r = robot("ur5e")
    rng = np.random.default_rng(11)
    for q in rng.uniform(r.lower, r.upper, (100, 6)):
        for solution, code in COMPILED.ur_base(r._native_kernel, r.fk_matrix(q), 0.0):
            assert code == -1 or code == r.branch(np.array(solution)).code & 6


def test_olp_pure_python_switches_the_kernel_off():
    code = "from olp.robot import native; print(native.kernel is None)"
    env = {**os.environ, "OLP_PURE_PYTHON": "1"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True"


def test_robots_pickle_and_copy_after_a_compiled_ik():
    import copy
    import pickle

    for name in ("abb_irb120", "ur5e"):
        r = copy.copy(robot(name))
        m = r.fk_matrix(np.radians([20, -70, 100, 30, 40, 50]))
        first = r.ik(m)
        r.ik_batch(m[None])
        for again in (pickle.loads(pickle.dumps(r)), copy.deepcopy(r), copy.copy(r)):
            same_answer(again.ik(m), first, name)
