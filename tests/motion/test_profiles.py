"""PTP profiles against the lecture's formulas (chapter 10.2, corrected as in the seed notes)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.motion.profiles import (
    JerkLimitedPtp,
    JointProfilePtp,
    axis_profiles,
    sine,
    synchronous_velocity,
    trapezoid,
    trapezoids_at,
)

DEG = math.pi / 180


def test_trapezoid_times_are_the_lectures():
    # s_e = 90 deg, v_max = 60 deg/s, a_max = 120 deg/s^2
    p = trapezoid(90 * DEG, 60 * DEG, 120 * DEG)
    assert p.t_a == pytest.approx(0.5)  # v / a
    assert p.t_e == pytest.approx(2.0)  # s / v + t_a
    assert p.t_v == pytest.approx(1.5)  # t_e - t_a
    assert not p.triangular
    s, v, a = p.at(np.array([0.25, 1.0, 1.75, 2.0]))
    # 1/2 a t^2; v t - v^2 / (2 a); v (t_e - t_a) - a/2 (t_e - t)^2
    assert s[0] == pytest.approx(0.5 * 120 * DEG * 0.25**2)
    assert s[1] == pytest.approx(60 * DEG * 1.0 - (60 * DEG) ** 2 / (2 * 120 * DEG))
    assert s[2] == pytest.approx(60 * DEG * 1.5 - 60 * DEG * 0.25**2)
    assert s[3] == pytest.approx(90 * DEG)
    assert v[1] == pytest.approx(60 * DEG) and a[0] == pytest.approx(120 * DEG) and a[2] == pytest.approx(-120 * DEG)


def test_trapezoid_turns_triangular_when_v_is_out_of_reach():
    # sqrt(a s_e) = sqrt(120 * 30) = 60 deg/s <= 100 deg/s
    p = trapezoid(30 * DEG, 100 * DEG, 120 * DEG)
    assert p.triangular
    assert p.velocity == pytest.approx(60 * DEG)
    assert p.t_a == pytest.approx(0.5) and p.t_e == pytest.approx(1.0)
    assert p.at(1.0)[0] == pytest.approx(30 * DEG)


def test_sine_profile_times_and_corrected_formulas():
    v, a = 60 * DEG, 120 * DEG
    p = sine(90 * DEG, v, a)
    assert p.t_a == pytest.approx(1.0)  # 2 v / a
    assert p.t_e == pytest.approx(2.5)  # s / v + t_a
    assert p.t_v == pytest.approx(1.5)
    t_a, t_e, t_v = p.t_a, p.t_e, p.t_v
    # acceleration a sin^2(pi t / t_a) (corrected 3773), position with t_a^2 / (8 pi^2) (3785)
    t = np.array([0.3, 0.7])
    s, sd, sdd = p.at(t)
    assert sdd == pytest.approx(a * np.sin(np.pi * t / t_a) ** 2)
    assert sd == pytest.approx(a * (t / 2 - t_a / (4 * np.pi) * np.sin(2 * np.pi * t / t_a)))
    assert s == pytest.approx(a * (t**2 / 4 + t_a**2 / (8 * np.pi**2) * (np.cos(2 * np.pi * t / t_a) - 1)))
    assert p.at(t_a)[0] == pytest.approx(v**2 / a)  # (10.5)
    assert p.at(1.2)[0] == pytest.approx(v * (1.2 - t_a / 2))  # (10.6)
    # deceleration (10.7), integrated from t_v with the bracket t_e (t + t_a): s(t_e) = s_e
    t = np.array([1.7, 2.1, 2.5])
    expected = a / 2 * (t_e * (t + t_a) - (t**2 + t_e**2 + 2 * t_a**2) / 2
                        + t_a**2 / (4 * np.pi**2) * (1 - np.cos(2 * np.pi / t_a * (t - t_v))))
    assert p.at(t)[0] == pytest.approx(expected)
    assert p.at(t_e)[0] == pytest.approx(90 * DEG)


def test_sine_triangular_case():
    p = sine(30 * DEG, 100 * DEG, 120 * DEG)  # sqrt(a s / 2) = 42.4 deg/s
    assert p.triangular and p.velocity == pytest.approx(math.sqrt(120 * 30 / 2) * DEG)
    assert p.at(p.t_e)[0] == pytest.approx(30 * DEG)


def test_synchronous_ptp_uses_the_smaller_root():
    s = np.array([90, 30, 45]) * DEG
    v, a = 60 * DEG, 120 * DEG
    profiles = axis_profiles(s, v, a, "trapezoid", "synchronous")
    assert [p.t_e for p in profiles] == pytest.approx([2.0, 2.0, 2.0])  # axis 1 leads
    # v = a t_e / 2 - sqrt(a^2 t_e^2 / 4 - s a): axis 2: 120 - sqrt(14400 - 3600) = 16.077 deg/s
    assert profiles[1].velocity == pytest.approx((120 - math.sqrt(120**2 - 30 * 120)) * DEG)
    assert profiles[2].velocity == pytest.approx((120 - math.sqrt(120**2 - 45 * 120)) * DEG)
    for p in profiles:  # the root solves v^2 - v a t_e + s a = 0 and keeps 2 t_a <= t_e
        assert p.velocity**2 - p.velocity * a * 2.0 + p.distance * a == pytest.approx(0, abs=1e-12)
        assert 2 * p.t_a <= p.t_e + 1e-12
        assert p.at(p.t_e)[0] == pytest.approx(p.distance)


def test_synchronous_sine_velocity():
    a, t_e, s = 120 * DEG, 2.5, 30 * DEG
    v = synchronous_velocity("sine", s, a, t_e)
    assert v == pytest.approx(a * t_e / 4 - math.sqrt((a**2 * t_e**2 - 8 * s * a) / 16))
    assert s / v + 2 * v / a == pytest.approx(t_e)


def test_fully_synchronous_shares_t_a_and_t_v():
    s = np.array([90, 30, 45]) * DEG
    profiles = axis_profiles(s, 60 * DEG, 120 * DEG, "trapezoid", "full")
    lead = trapezoid(90 * DEG, 60 * DEG, 120 * DEG)
    for p in profiles:
        assert p.t_a == pytest.approx(lead.t_a) and p.t_v == pytest.approx(lead.t_v)
        assert p.velocity == pytest.approx(p.distance / lead.t_v)  # v_i = s_i / t_v
        assert p.acceleration == pytest.approx(p.velocity / lead.t_a)  # a_i = v_i / t_a
    sine_profiles = axis_profiles(s, 60 * DEG, 120 * DEG, "sine", "full")
    for p in sine_profiles:
        assert p.acceleration == pytest.approx(2 * p.velocity / p.t_a)  # a_i = 2 v_i / t_a


def test_fully_synchronous_respects_every_axis_when_another_leads_the_velocity():
    # axis 1 leads the velocity, axis 2 the acceleration: the lecture's rule would overload axis 2
    s, v, a = np.array([1.0, 0.5]), np.array([0.5, 10.0]), np.array([10.0, 0.2])
    for shape in ("trapezoid", "sine"):
        for p, vi, ai in zip(axis_profiles(s, v, a, shape, "full"), v, a):
            assert p.velocity <= vi * (1 + 1e-12) and p.acceleration <= ai * (1 + 1e-12)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=6, max_size=6), st.sampled_from(["trapezoid", "sine"]),
       st.sampled_from(["asynchronous", "synchronous", "full"]))
def test_profile_ptp_never_exceeds_limits(delta, shape, sync):
    q0 = np.zeros(6)
    v, a = np.array([3, 2.5, 3, 5, 5, 7.0]), np.array([10, 8, 10, 20, 20, 30.0])
    ptp = JointProfilePtp(q0, q0 + np.array(delta), v, a, shape, sync)
    t = np.linspace(0, ptp.duration, 400)
    q, qd, qdd = ptp.sample(t)
    assert np.all(np.abs(qd) <= v * (1 + 1e-9)) and np.all(np.abs(qdd) <= a * (1 + 1e-9))
    assert q[-1] == pytest.approx(q0 + np.array(delta), abs=1e-12)
    assert np.allclose(qd[[0, -1]], 0, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.one_of(st.just(0.0), st.floats(-3, 3)), min_size=1, max_size=7),
       st.sampled_from(["asynchronous", "synchronous", "full"]))
def test_trapezoids_at_once_are_each_profiles_own(delta, sync):
    """The trapezoid PTP's axes sampled at once (trapezoids_at) give Profile.at's numbers, in the
    same process to the bit: before, on and after the phases' ends, an axis at rest included."""
    n = len(delta)
    v, a = np.linspace(1.0, 3.0, n), np.linspace(4.0, 12.0, n)
    profiles = JointProfilePtp(np.zeros(n), np.array(delta), v, a, "trapezoid", sync).profiles
    t_end = max(p.t_e for p in profiles)
    t = np.concatenate([np.linspace(-0.1, t_end + 0.1, 101), [p.t_a for p in profiles], [p.t_v for p in profiles]])
    at_once = trapezoids_at(profiles, t)
    for k, p in enumerate(profiles):
        for mine, own in zip(at_once, p.at(t)):
            np.testing.assert_array_equal(mine[:, k], own)


def test_jerk_limited_ptp_is_time_optimal_and_within_limits():
    q0, q1 = np.zeros(3), np.array([1.0, -0.5, 0.2])
    v, a, j = np.array([2.0, 2, 2]), np.array([5.0, 5, 5]), np.array([50.0, 50, 50])
    ptp = JerkLimitedPtp(q0, q1, v, a, j)
    t = np.linspace(0, ptp.duration, 500)
    q, qd, qdd = ptp.sample(t)
    assert q[-1] == pytest.approx(q1, abs=1e-9)
    assert np.all(np.abs(qd) <= v + 1e-9) and np.all(np.abs(qdd) <= a + 1e-9)
    jerk = np.diff(qdd, axis=0) / np.diff(t)[:, None]
    assert np.abs(jerk).max() <= 50 * 1.01
    # no faster than the acceleration-limited trapezoid, not much slower either
    assert trapezoid(1.0, 2.0, 5.0).t_e <= ptp.duration <= trapezoid(1.0, 2.0, 5.0).t_e + 5.0 / 50 + 1e-9
    # phase synchronisation: the motion stays on the joint-space line
    direction = (q1 - q0) / np.linalg.norm(q1 - q0)
    off = q - np.outer(q @ direction, direction)
    assert np.abs(off).max() < 1e-9
