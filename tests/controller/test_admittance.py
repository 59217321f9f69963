"""The lead-through's law and step on plain arrays (olp.controller.admittance, guided_step): the
mode's projection, the hold of the other directions, the damped velocity, braking, the gains'
checks and the limit cut of a step."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.controller import admittance, guided_step
from olp.geometry import rotvec_to_matrix

vectors = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 1e-3)
modes = st.sampled_from(admittance.MODES)


@settings(max_examples=60, deadline=None)
@given(modes, vectors, vectors, vectors, st.lists(st.floats(-0.5, 0.5), min_size=6, max_size=6))
def test_the_projection_keeps_the_modes_directions_and_the_hold_the_others(mode, axis, normal, turn, offset):
    rotation = rotvec_to_matrix(np.asarray(turn))
    axis, normal = admittance.unit(axis, "axis"), admittance.unit(normal, "normal")
    p = admittance.projection(mode, lambda: rotation, axis, normal)
    assert np.allclose(p, p.T, atol=1e-12) and np.allclose(p @ p, p, atol=1e-12)  # an orthogonal projection
    if mode == "axis":  # the axis (given in the frame) moves, nothing across it
        assert np.allclose(p[:3, :3] @ (rotation @ axis), rotation @ axis) and np.trace(p) == pytest.approx(1.0)
    if mode == "plane":
        assert np.allclose(p[:3, :3] @ (rotation @ normal), 0.0, atol=1e-12) and np.trace(p) == pytest.approx(2.0)
    pull = admittance.hold(p, np.asarray(offset))
    assert np.allclose(p @ pull, 0.0, atol=1e-9)  # the hold never pushes along a free direction
    held = (np.eye(6) - p) @ np.asarray(offset)
    assert np.allclose((np.eye(6) - p) @ pull, -admittance.HOLD_GAIN * held, atol=1e-7)  # it pulls the rest back


def test_a_held_wrench_settles_at_wrench_over_damping_and_a_released_arm_stands():
    mass, damping = np.array(admittance.DEFAULT_MASS), np.array(admittance.DEFAULT_DAMPING)
    p = admittance.projection("translation", None, None, None)
    wrench = p @ np.array([20.0, -10.0, 5.0, 1.0, 1.0, 1.0])
    v = np.zeros(6)
    for _ in range(500):  # 6 s: many times M / D = 0.1 s
        v = admittance.velocity(v, wrench, np.zeros(6), p, mass, damping, 0.012)
    assert v == pytest.approx(wrench / damping, abs=1e-9)  # the steady state of M dv/dt + D v = w
    for _ in range(500):
        v = admittance.velocity(v, np.zeros(6), np.zeros(6), p, mass, damping, 0.012)
    assert not np.any(v)  # exactly zero, not a creeping remainder


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6), st.floats(0.5, 20.0), st.floats(0.5, 20.0))
def test_braking_brings_speed_and_turn_rate_down_by_their_rates_along_their_directions(twist, linear, angular):
    t = np.asarray(twist, dtype=float)
    before = t.copy()
    admittance.decelerate(t, linear, angular, 0.012)
    for part, rate in ((slice(0, 3), linear), (slice(3, 6), angular)):
        size = np.linalg.norm(before[part])
        assert np.linalg.norm(t[part]) == pytest.approx(max(size - rate * 0.012, 0.0), abs=1e-12)
        assert np.allclose(np.cross(t[part], before[part]), 0.0, atol=1e-12)  # the same direction


def test_the_gains_say_what_is_wrong():
    with pytest.raises(ValueError, match="mass must be positive"):
        admittance.gains(0.0, 1.0, None, "free")
    with pytest.raises(ValueError, match="damping must be six non-negative numbers"):
        admittance.gains(1.0, -1.0, None, "free")
    with pytest.raises(ValueError, match="axis must be a non-zero 3-vector"):
        admittance.unit((0, 0, 0), "axis")
    _, _, k = admittance.gains(1.0, 1.0, None, "floating")
    assert tuple(k) == admittance.DEFAULT_FLOATING_STIFFNESS
    assert not np.any(admittance.gains(1.0, 1.0, None, "free")[2])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6), st.lists(st.floats(-0.5, 0.5), min_size=6, max_size=6))
def test_the_limit_cut_keeps_every_joint_inside_and_names_the_first_to_cross(q, step):
    robot = SimpleNamespace(lower=np.full(6, -3.0), upper=np.full(6, 3.0))
    margin = math.radians(0.1)
    q, step = np.clip(np.asarray(q), -3.0 + margin, 3.0 - margin), np.asarray(step)
    scale, axis = guided_step.limit_scale(robot, margin, q, step)
    after = q + step * scale
    assert 0.0 <= scale <= 1.0
    assert np.all(after <= 3.0 - margin + 1e-12) and np.all(after >= -3.0 + margin - 1e-12)
    if axis is None:
        assert scale == 1.0
    else:
        i, upper = axis
        assert after[i] == pytest.approx(3.0 - margin if upper else -3.0 + margin, abs=1e-12)
