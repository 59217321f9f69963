"""The compiled chain walk (native.kernel.chain_frames, tcp_jacobian, tcp_jacobian_one), the compiled UR batch and
the batched branch code against their Python references: batch.joint_frames' and tcp_jacobian's
numpy code (within 1e-12), ik_ur.solve_batch's numpy code and Robot.branch sample by sample (the
same codes), on every robot of the library and on chains with prismatic joints."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from olp.robot import batch, native
from olp.robot.kinematics import Chain
from olp.robot.library import load_robot, robot_names
from olp.robot.model import Joint

COMPILED = native.kernel
needs_kernel = pytest.mark.skipif(COMPILED is None, reason="the IK kernel is not built (or OLP_PURE_PYTHON=1)")
NAMES = robot_names()


@lru_cache(maxsize=None)
def robot(name):
    return load_robot(name)


def _rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.diag(r))


def mixed_chain(seed: int) -> Chain:
    """A chain of revolute and prismatic joints (a prismatic first), random fixed frames and axes."""
    rng = np.random.default_rng(seed)
    joints, fixed = [], []
    for i, kind in enumerate(["prismatic", "revolute", "revolute", "prismatic", "revolute"]):
        axis = rng.normal(size=3)
        frame = np.eye(4)
        frame[:3, :3], frame[:3, 3] = _rotation(rng), rng.uniform(-0.5, 0.5, 3)
        joints.append(Joint(f"j{i}", kind, f"l{i}", f"l{i + 1}", frame, axis / np.linalg.norm(axis)))
        fixed.append(frame)
    end = np.eye(4)
    end[:3, :3], end[:3, 3] = _rotation(rng), rng.uniform(-0.2, 0.2, 3)
    return Chain(tuple(joints), tuple(fixed), end, "l0", "tool0")


def both(chain, q):
    compiled = batch.joint_frames(chain, q)
    python = batch._joint_frames(batch._prepared(chain), chain, np.asarray(q, dtype=float))
    return compiled, python


@needs_kernel
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_chain_frames_compiled_is_the_numpy_walk(data):
    name = data.draw(st.sampled_from(NAMES + ["mixed"]))
    chain = mixed_chain(data.draw(st.integers(0, 50))) if name == "mixed" else robot(name).chain
    n = data.draw(st.integers(1, 30))
    q = np.array(data.draw(st.lists(st.floats(-7.0, 7.0), min_size=n * chain.dof, max_size=n * chain.dof)))
    q = q.reshape(n, chain.dof)
    for got, want in zip(*both(chain, q)):
        assert got.shape == want.shape
        np.testing.assert_allclose(got, want, rtol=0.0, atol=1e-12)


def python_too(call):
    """call() compiled and with the kernel switched off."""
    got = call()
    native.kernel = None
    try:
        return got, call()
    finally:
        native.kernel = COMPILED


def drawn_chain_and_tool(data):
    name = data.draw(st.sampled_from(NAMES + ["mixed"]))
    chain = mixed_chain(data.draw(st.integers(0, 50))) if name == "mixed" else robot(name).chain
    rng = np.random.default_rng(data.draw(st.integers(0, 10_000)))
    tool = np.eye(4)
    if data.draw(st.booleans()):
        tool[:3, :3], tool[:3, 3] = _rotation(rng), rng.uniform(-0.3, 0.3, 3)
    return chain, tool, rng


@needs_kernel
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_tcp_jacobian_compiled_is_the_numpy_answer(data):
    chain, tool, rng = drawn_chain_and_tool(data)
    q = rng.uniform(-4.0, 4.0, (data.draw(st.integers(1, 30)), chain.dof))
    for g, w in zip(*python_too(lambda: batch.tcp_jacobian(chain, q, tool))):
        assert g.shape == w.shape and g.strides == w.strides  # the Jacobian laid out as numpy's
        np.testing.assert_allclose(g, w, rtol=0.0, atol=1e-12)


@needs_kernel
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_tcp_jacobian_one_compiled_is_the_python_answer(data):
    chain, tool, rng = drawn_chain_and_tool(data)
    q = rng.uniform(-4.0, 4.0, chain.dof)
    for g, w in zip(*python_too(lambda: batch.tcp_jacobian_one(chain, q, tool))):
        assert g.shape == w.shape
        np.testing.assert_allclose(g, w, rtol=0.0, atol=1e-12)


@needs_kernel
def test_library_robots_bit_for_bit_here():
    """Where numpy's products run through OpenBLAS's fused kernels (this machine), the compiled walk
    gives numpy's numbers exactly, signs of zero included, for the library's robots."""
    rng = np.random.default_rng(7)
    tool = np.eye(4)
    tool[:3, :3], tool[:3, 3] = _rotation(rng), rng.uniform(-0.3, 0.3, 3)
    chain = robot("fanuc_lrmate200id").chain
    q = rng.uniform(-3.0, 3.0, (50, 6))
    got, want = python_too(lambda: batch.joint_frames(chain, q) + batch.tcp_jacobian(chain, q, tool))
    if not all(np.array_equal(g, w) for g, w in zip(got, want)):
        pytest.skip("numpy's products here are not OpenBLAS's fused ones (compiled within 1e-12 holds)")
    for g, w in zip(got, want):
        assert np.array_equal(np.signbit(g), np.signbit(w))


@needs_kernel
def test_chain_frames_of_odd_inputs():
    chain = robot("abb_irb120").chain
    empty = np.zeros((0, 6))
    for got, want in zip(*both(chain, empty)):
        assert got.shape == want.shape
    strided = np.random.default_rng(3).uniform(-3, 3, (20, 12))[:, ::2]  # not C-contiguous
    for got, want in zip(*both(chain, strided)):
        np.testing.assert_allclose(got, want, rtol=0.0, atol=1e-12)
    with pytest.raises(ValueError):
        COMPILED.chain_frames(batch._prepared(chain).packed, np.zeros((2, 6)), np.empty((2, 5, 3)),
                              np.empty((2, 6, 3)), np.empty((2, 4, 4)))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_branch_codes_are_robot_branch_one_by_one(data):
    arm = robot(data.draw(st.sampled_from(NAMES)))
    seed = data.draw(st.integers(0, 10_000))
    q = np.random.default_rng(seed).uniform(arm.lower, arm.upper, (25, arm.dof))
    codes = arm.branch_codes(q)
    assert codes.tolist() == [arm.branch(row).code for row in q]
    assert arm.branch_codes(np.zeros((0, arm.dof))).tolist() == []


@needs_kernel
@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), hint=st.floats(-7.0, 7.0))
def test_ur_batch_compiled_is_the_numpy_batch(seed, hint):
    """Pose by pose with ik_ur.solve's operations: the numpy batch's joints within 1e-9 (angles
    compared around the circle), the same branches reachable; at the wrist singularity q6 the hint."""
    from olp.robot import ik_ur

    arm = robot("ur5e")
    rng = np.random.default_rng(seed)
    q = rng.uniform(arm.lower, arm.upper, (40, arm.dof))
    q[:5, 4] = 0.0  # wrist singular: axes 4 and 6 aligned
    poses = arm.fk_batch(q)
    poses[-1, :3, 3] += 10.0  # out of reach
    (got, got_ok), (want, want_ok) = python_too(lambda: ik_ur.solve_batch(arm.ur, poses, hint))
    assert (got_ok == want_ok).all() and not got_ok[-1].any()
    assert (np.isnan(got) == ~got_ok[:, :, None]).all()
    diff = np.remainder(got[got_ok] - want[want_ok] + np.pi, 2 * np.pi) - np.pi
    assert np.abs(diff).max() < 1e-9


@needs_kernel
@pytest.mark.parametrize("name", ["abb_irb120", "kuka_kr6_r900_sixx", "ur5e"])
def test_ik_batch_limit_test_compiled_is_numpy(name):
    """Robot.ik_batch's turns-within-limits test, compiled, on the answers of poses in and out of
    reach, and on joints exactly at a limit, a whole turn beyond it, just outside and NaN."""
    arm = robot(name)
    rng = np.random.default_rng(5)
    poses = arm.fk_batch(rng.uniform(-4.0, 4.0, (60, arm.dof)))
    poses[::7, :3, 3] += 5.0
    (q, ok), (q_py, ok_py) = python_too(lambda: arm.ik_batch(poses))
    assert ok.tolist() == ok_py.tolist()
    lower, upper = arm.lower, arm.upper
    edge = np.stack([lower, upper, lower - 2 * np.pi, upper + 2 * np.pi, np.nextafter(lower, -9.0),
                     np.nextafter(upper, 9.0), lower + 2 * np.pi, np.full(arm.dof, np.nan)])  # (8, dof)
    q = np.repeat(edge[None], arm.dof, 0)
    for j in range(arm.dof):  # sample j: only axis j at the edge values, the others mid-range
        others = [k for k in range(arm.dof) if k != j]
        q[j][:, others] = 0.5 * (lower[others] + upper[others])
    ok = np.ones(q.shape[:2], dtype=bool)
    COMPILED.within_turns(q, lower, upper, ok)
    span = upper - lower >= 2 * np.pi
    want = np.all(span | ((q >= lower) & (q <= upper)) | ((q + 2 * np.pi >= lower) & (q + 2 * np.pi <= upper))
                  | ((q - 2 * np.pi >= lower) & (q - 2 * np.pi <= upper)), axis=-1)
    assert ok.tolist() == want.tolist()
