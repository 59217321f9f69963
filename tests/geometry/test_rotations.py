"""Rotations: hand-checked values, conventions, and round trips to 1e-12."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp import geometry as g
from .strategies import HALF_PI, PI, angles, betas, pitches, unit_quaternions, unit_vectors

TOL = 1e-12
SETTINGS = settings(max_examples=300, deadline=None)


def close(a, b, tol=TOL):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) <= tol


def same_angle(a, b, tol=TOL):
    return abs(g.angle_wrap(a - b)) <= tol


# -- hand-checked values -----------------------------------------------------------------------


def test_rz_90_maps_x_to_y():
    assert close(g.rot_z(np.radians(90)) @ [1, 0, 0], [0, 1, 0], 0)


def test_elementary_rotations_are_right_handed():
    a = 0.3
    assert close(g.rot_x(a) @ [0, 1, 0], [0, np.cos(a), np.sin(a)])
    assert close(g.rot_y(a) @ [0, 0, 1], [np.sin(a), 0, np.cos(a)])
    assert close(g.rot_z(a) @ [1, 0, 0], [np.cos(a), np.sin(a), 0])


def test_rpy_is_rz_ry_rx():
    expected = g.rot_z(0.3) @ g.rot_y(0.2) @ g.rot_x(0.1)
    assert close(g.rpy_to_matrix(0.1, 0.2, 0.3), expected, 1e-15)


def test_rpy_matrix_matches_lecture_formula_with_corrected_r23():
    # Lecture 3.3.2 with yaw alpha, pitch beta, roll gamma; r23 corrected to SaSbCg - CaSg.
    ya, pb, rg = 0.7, -0.4, 1.9
    Ca, Sa, Cb, Sb, Cg, Sg = np.cos(ya), np.sin(ya), np.cos(pb), np.sin(pb), np.cos(rg), np.sin(rg)
    lecture = np.array(
        [
            [Ca * Cb, Ca * Sb * Sg - Sa * Cg, Ca * Sb * Cg + Sa * Sg],
            [Sa * Cb, Sa * Sb * Sg + Ca * Cg, Sa * Sb * Cg - Ca * Sg],
            [-Sb, Cb * Sg, Cb * Cg],
        ]
    )
    R = g.rpy_to_matrix(rg, pb, ya)
    assert close(R, lecture, 1e-15)
    assert abs(R[1, 2] - (Sa * Sb * Cg - Ca * Sg)) <= 1e-15


def test_kuka_a90_b0_c180():
    R = g.abc_to_matrix(np.radians(90), 0.0, np.radians(180))
    # x_tool = y_base, y_tool = x_base, z_tool = -z_base (tool pointing down)
    assert close(R, [[0, 1, 0], [1, 0, 0], [0, 0, -1]], 0)


def test_quaternion_of_90_deg_about_z():
    q = g.matrix_to_quat(g.rot_z(HALF_PI))
    assert close(q, [np.cos(PI / 4), 0, 0, np.sin(PI / 4)], 1e-15)
    assert close(g.quat_to_matrix(q), g.rot_z(HALF_PI), 1e-15)


def test_quarter_turns_are_exact():
    # Taught values such as 90 and 180 deg give exact zeros, not 6e-17.
    assert np.array_equal(g.rot_x(PI), np.diag([1.0, -1.0, -1.0]))
    assert np.array_equal(g.rot_x(-PI), g.rot_x(PI))
    assert np.array_equal(g.rot_y(-HALF_PI), [[0, 0, -1], [0, 1, 0], [1, 0, 0]])


def test_rotations_accept_batches():
    a = np.linspace(-3, 3, 12).reshape(3, 4)
    for f in (g.rot_x, g.rot_y, g.rot_z):
        R = f(a)
        assert R.shape == (3, 4, 3, 3)
        assert close(R[2, 1], f(a[2, 1]), 0)
    R = g.rpy_to_matrix(a, 0.2, a[::-1])
    assert R.shape == (3, 4, 3, 3)
    roll, pitch, yaw = g.matrix_to_rpy(R)
    assert roll.shape == (3, 4) and close(roll, a) and close(yaw, a[::-1])


@pytest.mark.parametrize(
    ("a", "expected"),
    [(0.0, 0.0), (PI, PI), (-PI, PI), (3 * PI, PI), (-3 * PI, PI), (2 * PI, 0.0), (1e-300, 1e-300),
     (PI + 0.5, -PI + 0.5), (-PI - 0.5, PI - 0.5)],
)  # fmt: skip
def test_angle_wrap(a, expected):
    assert abs(g.angle_wrap(a) - expected) <= 1e-15
    assert -PI < g.angle_wrap(a) <= PI


def test_angle_wrap_arrays_and_inside_values_unchanged():
    a = np.array([-PI, -1.0, 0.3, PI, 7.0])
    w = g.angle_wrap(a)
    assert w[0] == PI and w[1] == -1.0 and w[2] == 0.3 and w[3] == PI
    assert abs(w[4] - (7.0 - 2 * PI)) <= 1e-15


# -- gimbal lock and the half-turn sign ----------------------------------------------------------


@pytest.mark.parametrize("b", [HALF_PI, -HALF_PI])
def test_abc_lock_puts_everything_into_a(b):
    R = g.abc_to_matrix(0.4, b, 0.9)
    a2, b2, c2 = g.matrix_to_abc(R)
    assert c2 == 0.0
    assert b2 == b
    # only a - c (b = +90) or a + c (b = -90) is defined
    assert same_angle(a2, 0.4 - 0.9 if b > 0 else 0.4 + 0.9, 1e-15)
    assert close(g.abc_to_matrix(a2, b2, c2), R)


@pytest.mark.parametrize("beta", [0.0, PI])
def test_zyz_lock_puts_everything_into_alpha(beta):
    R = g.zyz_to_matrix(0.4, beta, 0.9)
    a2, b2, c2 = g.matrix_to_zyz(R)
    assert c2 == 0.0 and b2 == beta
    assert same_angle(a2, 0.4 + 0.9 if beta == 0 else 0.4 - 0.9, 1e-15)
    assert close(g.zyz_to_matrix(a2, b2, c2), R)


def test_plus_and_minus_180_give_plus_pi():
    for c in (PI, -PI):
        a, b, c2 = g.matrix_to_abc(g.abc_to_matrix(0.5, 0.3, c))
        assert c2 == PI
        roll, _, yaw = g.matrix_to_rpy(g.rpy_to_matrix(c, 0.0, c))
        assert roll == PI and yaw == PI
    assert g.matrix_to_zyz(g.zyz_to_matrix(-PI, 0.5, -PI))[0] == PI


def test_rpy_is_abc_reversed():
    R = g.rpy_to_matrix(0.1, 0.2, 0.3)
    assert close(R, g.abc_to_matrix(0.3, 0.2, 0.1), 0)
    assert g.matrix_to_rpy(R) == g.matrix_to_abc(R)[::-1]


# -- round trips: matrix -> representation -> matrix ---------------------------------------------


@SETTINGS
@given(unit_quaternions)
def test_matrix_round_trips_from_random_rotations(q):
    R = g.quat_to_matrix(q)
    assert close(g.rpy_to_matrix(*g.matrix_to_rpy(R)), R)
    assert close(g.abc_to_matrix(*g.matrix_to_abc(R)), R)
    assert close(g.zyz_to_matrix(*g.matrix_to_zyz(R)), R)
    assert close(g.quat_to_matrix(g.matrix_to_quat(R)), R)
    assert close(g.axis_angle_to_matrix(*g.matrix_to_axis_angle(R)), R)
    assert close(g.rotvec_to_matrix(g.matrix_to_rotvec(R)), R)


@SETTINGS
@given(angles, pitches, angles)
def test_abc_round_trip_including_lock(a, b, c):
    R = g.abc_to_matrix(a, b, c)
    a2, b2, c2 = g.matrix_to_abc(R)
    assert close(g.abc_to_matrix(a2, b2, c2), R)
    for angle in (a2, b2, c2):
        assert -PI < angle <= PI
    assert -HALF_PI <= b2 <= HALF_PI
    if abs(np.cos(b)) > 1e-3:  # away from lock the angles themselves come back
        assert same_angle(a2, a) and same_angle(b2, b) and same_angle(c2, c)


@SETTINGS
@given(angles, pitches, angles)
def test_rpy_round_trip_including_lock(roll, pitch, yaw):
    R = g.rpy_to_matrix(roll, pitch, yaw)
    r2, p2, y2 = g.matrix_to_rpy(R)
    assert close(g.rpy_to_matrix(r2, p2, y2), R)
    if abs(np.cos(pitch)) > 1e-3:
        assert same_angle(r2, roll) and same_angle(p2, pitch) and same_angle(y2, yaw)


@SETTINGS
@given(angles, betas, angles)
def test_zyz_round_trip_including_lock(alpha, beta, gamma):
    R = g.zyz_to_matrix(alpha, beta, gamma)
    a2, b2, c2 = g.matrix_to_zyz(R)
    assert close(g.zyz_to_matrix(a2, b2, c2), R)
    assert 0.0 <= b2 <= PI
    if abs(np.sin(beta)) > 1e-3:
        assert same_angle(a2, alpha) and same_angle(b2, beta) and same_angle(c2, gamma)


@SETTINGS
@given(angles, st.floats(HALF_PI + 1e-3, PI), angles)
def test_pitch_beyond_90_comes_back_as_the_equivalent_triple(a, b, c):
    R = g.abc_to_matrix(a, b, c)
    a2, b2, c2 = g.matrix_to_abc(R)
    assert close(g.abc_to_matrix(a2, b2, c2), R)
    # (a, b, c) and (a + pi, pi - b, c + pi) are the same rotation
    assert same_angle(a2, a + PI) and same_angle(b2, PI - b) and same_angle(c2, c + PI)


@SETTINGS
@given(angles, st.sampled_from([HALF_PI, -HALF_PI]), angles)
def test_lock_convention_holds_for_any_outer_angles(a, b, c):
    R = g.abc_to_matrix(a, b, c)
    a2, b2, c2 = g.matrix_to_abc(R)
    assert c2 == 0.0 and b2 == b
    assert close(g.abc_to_matrix(a2, b2, c2), R)
    roll, pitch, yaw = g.matrix_to_rpy(R)
    assert roll == 0.0 and pitch == b and yaw == a2


# -- quaternions ---------------------------------------------------------------------------------


@SETTINGS
@given(unit_quaternions)
def test_quat_round_trip_and_canonical_sign(q):
    q2 = g.matrix_to_quat(g.quat_to_matrix(q))
    assert abs(np.linalg.norm(q2) - 1) <= 1e-15
    assert q2[0] >= 0
    if q2[0] == 0:
        assert q2[np.flatnonzero(q2)[0]] > 0
    assert close(q2, q) or close(q2, -q)
    assert close(g.quat_to_matrix(-q), g.quat_to_matrix(q), 1e-15)


@pytest.mark.parametrize("axis", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, -1, 0]])
def test_half_turn_quaternions_use_the_sign_rule(axis):
    R = g.axis_angle_to_matrix(axis, PI)
    q = g.matrix_to_quat(R)
    expected = np.concatenate([[0.0], np.array(axis) / np.linalg.norm(axis)])
    assert close(q, expected, 1e-15)


def test_quaternion_batches_are_vectorised():
    rng = np.random.default_rng(1)
    q = rng.normal(size=(5, 7, 4))
    R = g.quat_to_matrix(q)
    assert R.shape == (5, 7, 3, 3)
    assert close(R[3, 2], g.quat_to_matrix(q[3, 2]), 0)
    q2 = g.matrix_to_quat(R)
    assert q2.shape == (5, 7, 4)
    for i, j in [(0, 0), (4, 6), (2, 3)]:
        assert close(q2[i, j], g.matrix_to_quat(R[i, j]), 0)
    assert close(g.quat_to_matrix(q2), R)


def test_quaternion_multiply_composes_like_matrices():
    rng = np.random.default_rng(2)
    q1, q2 = g.quat_normalize(rng.normal(size=(2, 10, 4)))
    R12 = g.quat_to_matrix(q1) @ g.quat_to_matrix(q2)
    assert close(g.quat_to_matrix(g.quat_multiply(q1, q2)), R12)
    ident = g.quat_multiply(q1, g.quat_conjugate(q1))
    assert close(ident, np.broadcast_to([1.0, 0, 0, 0], ident.shape), 1e-15)


def test_zero_quaternion_rejected():
    with pytest.raises(ValueError):
        g.quat_normalize([0, 0, 0, 0])
    with pytest.raises(ValueError):
        g.quat_to_matrix([0, 0, 0, 0])


@SETTINGS
@given(unit_vectors, st.floats(0.0, PI))
def test_quat_angle(axis, angle):
    q0 = g.matrix_to_quat(g.rot_z(0.3))
    q1 = g.quat_multiply(q0, g.matrix_to_quat(g.axis_angle_to_matrix(axis, angle)))
    assert abs(g.quat_angle(q0, q1) - angle) <= 1e-12
    assert abs(g.quat_angle(q0, -q1) - angle) <= 1e-12  # sign does not matter


def test_quat_angle_small_angles_keep_their_digits():
    q1 = g.matrix_to_quat(g.rot_x(1e-9))
    assert abs(g.quat_angle([1, 0, 0, 0], q1) - 1e-9) <= 1e-24


# -- axis-angle ------------------------------------------------------------------------------


# Subnormal angles are excluded: their sine has too few significant bits to give a unit axis.
_aa_angles = st.one_of(
    st.floats(0.0, PI, allow_subnormal=False),
    st.sampled_from([0.0, 1e-300, 1e-12, 1e-8, PI, PI - 1e-8, PI - 1e-12]),
)


@SETTINGS
@given(unit_vectors, _aa_angles)
def test_axis_angle_round_trip_near_zero_and_pi(axis, angle):
    R = g.axis_angle_to_matrix(axis, angle)
    axis2, angle2 = g.matrix_to_axis_angle(R)
    assert 0.0 <= angle2 <= PI
    assert abs(np.linalg.norm(axis2) - 1) <= 1e-15
    assert close(g.axis_angle_to_matrix(axis2, angle2), R)
    assert abs(angle2 - angle) <= 1e-12
    if 1e-6 < angle < PI - 1e-6:
        assert close(axis2, axis, 1e-9)
    if angle > 1e-6:
        assert abs(abs(axis2 @ axis) - 1) <= 1e-9  # at pi, +-axis are the same rotation


def test_axis_angle_identity_and_batches():
    axis, angle = g.matrix_to_axis_angle(np.eye(3))
    assert angle == 0.0 and close(axis, [1, 0, 0], 0)
    assert close(g.rotvec_to_matrix([0, 0, 0]), np.eye(3), 0)
    rv = np.array([[0.1, 0.2, 0.3], [0.0, 0.0, 0.0], [3.0, 0.0, 0.0]])
    R = g.rotvec_to_matrix(rv)
    assert R.shape == (3, 3, 3)
    assert close(g.matrix_to_rotvec(R), rv)
    with pytest.raises(ValueError):
        g.axis_angle_to_matrix([0, 0, 0], 1.0)


# -- nearest rotation ------------------------------------------------------------------------


def test_nearest_rotation_cleans_rounding_and_rejects_non_rotations():
    R = g.rpy_to_matrix(0.1, 0.2, 0.3)
    noisy = np.round(R, 6)
    clean = g.nearest_rotation(noisy)
    assert close(clean.T @ clean, np.eye(3), 1e-15) and np.linalg.det(clean) > 0
    assert close(clean, R, 1e-6)
    assert g.nearest_rotation(R) is not None and close(g.nearest_rotation(R), R, 0)
    with pytest.raises(ValueError):
        g.nearest_rotation(np.diag([1.0, 1.0, -1.0]))  # reflection
    with pytest.raises(ValueError):
        g.nearest_rotation(2 * R)  # scaled
    with pytest.raises(ValueError):
        g.nearest_rotation(np.full((3, 3), np.nan))
