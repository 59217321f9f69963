"""Rotations as pure functions on numpy arrays.

Conventions (from the lecture script, used everywhere in olp):

* Right-handed frames, active rotations: ``p' = R @ p``.
* RPY: roll about fixed x, then pitch about fixed y, then yaw about fixed z,
  ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``.
* KUKA A, B, C: the same product, ``R = Rz(A) @ Ry(B) @ Rx(C)`` (A about Z, then B about the
  new Y, then C about the new X). Radians here; degrees only in ``Pose.from_kuka_abc``.
* Euler z-y'-z'': ``R = Rz(alpha) @ Ry(beta) @ Rz(gamma)``, beta in [0, pi].
* Quaternions are scalar first, ``(w, x, y, z)``; the canonical sign has ``w >= 0`` and, when
  ``w == 0``, the first nonzero of x, y, z positive.
* Angles come back in (-pi, pi]; a half turn is always ``+pi``, never ``-pi``.

Gimbal lock: when pitch (or B) is +-pi/2, or beta is 0 or pi, only the sum or difference of the
outer angles is defined. The convention here is that the rightmost factor's angle (roll, C,
gamma) is 0 and the leftmost (yaw, A, alpha) carries the whole rotation. The matrix rebuilt
from the returned angles equals the input to about 1e-14.

Every function accepts leading batch dimensions: angles of shape (...) give matrices of shape
(..., 3, 3), quaternions are (..., 4), vectors (..., 3). Scalars in give 0-d results out
(numpy floats, which are Python floats).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "rot_x",
    "rot_y",
    "rot_z",
    "rpy_to_matrix",
    "matrix_to_rpy",
    "abc_to_matrix",
    "matrix_to_abc",
    "zyz_to_matrix",
    "matrix_to_zyz",
    "quat_to_matrix",
    "matrix_to_quat",
    "quat_canonical",
    "quat_multiply",
    "quat_conjugate",
    "quat_normalize",
    "quat_angle",
    "quat_slerp",
    "axis_angle_to_matrix",
    "matrix_to_axis_angle",
    "rotvec_to_matrix",
    "matrix_to_rotvec",
    "nearest_rotation",
    "angle_wrap",
]

_PI = np.pi
_HALF_PI = np.pi / 2

# Below this |cos(pitch)| (or |sin(beta)|) the outer angles are taken as locked. The rebuilt
# matrix then differs from the input by at most about twice this value.
_LOCK_TOL = 1e-14

# Angles this close above -pi are numerical noise around a half turn; they are reported as +pi
# so that C = 180 deg does not flip between +180 and -180. The matrix changes by < 1e-14.
_HALF_TURN_SNAP = 1e-14


def _out(a: np.ndarray):
    """Return 0-d arrays as numpy scalars, others unchanged."""
    return a[()] if a.ndim == 0 else a


def _cos_sin(angle) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin, exact for multiples of 90 deg up to one turn either way.

    np.cos(pi/2) is 6e-17, not 0; snapping keeps taught values such as A = 90, C = 180 exact,
    so that +180 and -180 give the identical matrix and exact gimbal lock is detected as such.
    """
    a = np.asarray(angle, dtype=float)
    c = np.cos(a)
    s = np.sin(a)
    n = np.rint(a / _HALF_PI)
    exact = (n * _HALF_PI == a) & (np.abs(n) <= 4)
    if np.any(exact):
        k = np.mod(np.where(exact, n, 0), 4).astype(int)  # masked first: NaN cannot be cast
        c = np.where(exact, np.array([1.0, 0.0, -1.0, 0.0])[k], c)
        s = np.where(exact, np.array([0.0, 1.0, 0.0, -1.0])[k], s)
    return c, s


def _norm3(v) -> np.ndarray:
    """Length of 3-vectors over the last axis; hypot does not underflow for tiny rotations."""
    return np.hypot(np.hypot(v[..., 0], v[..., 1]), v[..., 2])


def _atan2(y, x) -> np.ndarray:
    """atan2 with range (-pi, pi], no negative zero, and noise next to -pi reported as +pi."""
    a = np.arctan2(y, x)
    a = np.where(a <= -_PI + _HALF_TURN_SNAP, _PI, a)
    return a + 0.0  # turns -0.0 into 0.0


def angle_wrap(a):
    """Wrap angles (rad) to (-pi, pi]. Angles already inside are returned unchanged (bit exact)."""
    a = np.asarray(a, dtype=float)
    outside = (a > _PI) | (a <= -_PI)
    wrapped = np.remainder(a + _PI, 2 * _PI) - _PI  # in [-pi, pi]
    wrapped = np.where(wrapped <= -_PI, wrapped + 2 * _PI, wrapped)
    return _out(np.where(outside, wrapped, a))


# ---------------------------------------------------------------------------------------------
# Elementary rotations and angle triples


def rot_x(a) -> np.ndarray:
    """Rotation about x by ``a`` rad; shape (...) -> (..., 3, 3)."""
    c, s = _cos_sin(a)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([o, z, z, z, c, -s, z, s, c], axis=-1).reshape(c.shape + (3, 3))


def rot_y(a) -> np.ndarray:
    """Rotation about y by ``a`` rad; shape (...) -> (..., 3, 3)."""
    c, s = _cos_sin(a)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([c, z, s, z, o, z, -s, z, c], axis=-1).reshape(c.shape + (3, 3))


def rot_z(a) -> np.ndarray:
    """Rotation about z by ``a`` rad; shape (...) -> (..., 3, 3)."""
    c, s = _cos_sin(a)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([c, -s, z, s, c, z, z, z, o], axis=-1).reshape(c.shape + (3, 3))


def _as_matrices(R) -> np.ndarray:
    R = np.asarray(R, dtype=float)
    if R.shape[-2:] != (3, 3):
        raise ValueError(f"expected rotation matrices of shape (..., 3, 3), got {R.shape}")
    return R


def _zyx_from_matrix(R) -> tuple:
    """Angles (a, b, c) with R = Rz(a) Ry(b) Rx(c); c = 0 at lock (b = +-pi/2)."""
    R = _as_matrices(R)
    r11, r21, r31 = R[..., 0, 0], R[..., 1, 0], R[..., 2, 0]
    cos_b = np.hypot(r11, r21)  # >= 0 picks the solution with b in [-pi/2, pi/2]
    lock = cos_b < _LOCK_TOL
    # At lock only a - c (b = +pi/2) or a + c (b = -pi/2) is defined; with c = 0 both cases
    # give a from the second column, which then reads (-sin a, cos a, 0).
    a = np.where(lock, _atan2(-R[..., 0, 1], R[..., 1, 1]), _atan2(r21, r11))
    b = _atan2(-r31, cos_b)
    # Undo Rz(a) and read c from Ry(b) Rx(c), whose second row is (0, cos c, -sin c). Being a
    # unit vector, it gives c accurately right up to the lock, where atan2(r32, r33) on two
    # tiny numbers would not; so the rebuilt matrix matches the input to rounding.
    ca, sa = np.cos(a)[..., None], np.sin(a)[..., None]
    row1 = -sa * R[..., 0, :] + ca * R[..., 1, :]
    c = np.where(lock, 0.0, _atan2(-row1[..., 2], row1[..., 1]))
    return _out(a), _out(b), _out(c)


def rpy_to_matrix(roll, pitch, yaw) -> np.ndarray:
    """R = Rz(yaw) @ Ry(pitch) @ Rx(roll) (rotations about fixed x, y, z), radians."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def matrix_to_rpy(R) -> tuple:
    """(roll, pitch, yaw) with pitch in [-pi/2, pi/2]; at lock roll = 0."""
    yaw, pitch, roll = _zyx_from_matrix(R)
    return roll, pitch, yaw


def abc_to_matrix(a, b, c) -> np.ndarray:
    """KUKA order, radians: R = Rz(a) @ Ry(b) @ Rx(c)."""
    return rot_z(a) @ rot_y(b) @ rot_x(c)


def matrix_to_abc(R) -> tuple:
    """KUKA (a, b, c) in radians, b in [-pi/2, pi/2]; at lock c = 0."""
    return _zyx_from_matrix(R)


def zyz_to_matrix(alpha, beta, gamma) -> np.ndarray:
    """Euler z-y'-z'': R = Rz(alpha) @ Ry(beta) @ Rz(gamma), radians."""
    return rot_z(alpha) @ rot_y(beta) @ rot_z(gamma)


def matrix_to_zyz(R) -> tuple:
    """(alpha, beta, gamma) with beta in [0, pi]; at lock (beta = 0 or pi) gamma = 0."""
    R = _as_matrices(R)
    r13, r23, r33 = R[..., 0, 2], R[..., 1, 2], R[..., 2, 2]
    sb = np.hypot(r13, r23)
    lock = sb < _LOCK_TOL
    # At lock, R = Rz(alpha) Ry(0 or pi) with gamma = 0 has second column (-sin a, cos a, 0).
    alpha = np.where(lock, _atan2(-R[..., 0, 1], R[..., 1, 1]), _atan2(r23, r13))
    beta = _atan2(sb, r33)
    # Second row of Rz(-alpha) R = Ry(beta) Rz(gamma) is (sin g, cos g, 0): a unit vector.
    ca, sa = np.cos(alpha)[..., None], np.sin(alpha)[..., None]
    row1 = -sa * R[..., 0, :] + ca * R[..., 1, :]
    gamma = np.where(lock, 0.0, _atan2(row1[..., 0], row1[..., 1]))
    return _out(alpha), _out(beta), _out(gamma)


# ---------------------------------------------------------------------------------------------
# Quaternions (w, x, y, z)


def _as_quats(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (4,):
        raise ValueError(f"expected quaternions of shape (..., 4), got {q.shape}")
    return q


def quat_normalize(q) -> np.ndarray:
    """Scale to unit length; raises ValueError for a zero (or non-finite) quaternion."""
    q = _as_quats(q)
    n = np.sqrt(np.add.reduce(q * q, axis=-1, keepdims=True))  # np.linalg.norm's sum, without its wrapper
    if not np.all((n > 0) & (n < np.inf)):
        raise ValueError("cannot normalise a zero or non-finite quaternion")
    return q / n


def quat_canonical(q) -> np.ndarray:
    """Pick the sign of q (same rotation): w >= 0; if w == 0, first nonzero of x, y, z > 0."""
    q = _as_quats(q)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    lead = np.where(w != 0, w, np.where(x != 0, x, np.where(y != 0, y, z)))  # the first nonzero
    return np.where((lead < 0)[..., None], -q, q) + 0.0


def quat_conjugate(q) -> np.ndarray:
    """(w, -x, -y, -z): the inverse rotation for a unit quaternion."""
    q = _as_quats(q)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_multiply(q1, q2) -> np.ndarray:
    """Hamilton product q1 * q2 (apply q2 first, then q1), broadcasting over batch dims."""
    q1, q2 = _as_quats(q1), _as_quats(q2)
    w1, x1, y1, z1 = q1[..., 0], q1[..., 1], q1[..., 2], q1[..., 3]
    w2, x2, y2, z2 = q2[..., 0], q2[..., 1], q2[..., 2], q2[..., 3]
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def quat_to_matrix(q) -> np.ndarray:
    """Rotation matrix of q, shape (..., 4) -> (..., 3, 3). q need not be unit length."""
    q = _as_quats(q)
    if q.shape == (4,):  # one quaternion: the same operations in floats
        return np.array(_quat_matrix_rows(*q.tolist()))
    n2 = np.add.reduce(q * q, axis=-1)
    if not np.all((n2 > 0) & (n2 < np.inf)):
        raise ValueError("cannot convert a zero or non-finite quaternion")
    s = 2.0 / n2  # dividing by |q|^2 makes the result a rotation for any nonzero q
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y),
            s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x),
            s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y),
        ],
        axis=-1,
    ).reshape(q.shape[:-1] + (3, 3))  # fmt: skip


def _quat_matrix_rows(w: float, x: float, y: float, z: float) -> list[list[float]]:
    """quat_to_matrix of one quaternion in floats (numpy's sum of the squares runs from 0 in order)."""
    n2 = 0.0 + w * w + x * x + y * y + z * z
    if not math.isfinite(n2) or n2 == 0:
        raise ValueError("cannot convert a zero or non-finite quaternion")
    s = 2.0 / n2
    return [[1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
            [s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)],
            [s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)]]


def matrix_to_quat(R) -> np.ndarray:
    """Canonical unit quaternion of R, shape (..., 3, 3) -> (..., 4).

    Shepperd's method: of the four ways to read q from R, use the one built on the largest of
    w^2, x^2, y^2, z^2 (found from the trace and the diagonal), so nothing is divided by a
    small number. Each candidate below is 4 * (that component) * q; normalising removes the
    factor.
    """
    R = _as_matrices(R)
    if R.shape == (3, 3):  # one matrix: the chosen candidate alone, the same operations in floats
        return np.array(_unit_canonical(*_quat_candidate(*R.ravel().tolist())))
    m = R.reshape(R.shape[:-2] + (9,))  # r11 r12 r13 r21 r22 r23 r31 r32 r33
    diag = m[..., [0, 4, 8]]
    tr = diag[..., 0] + diag[..., 1] + diag[..., 2]
    # the ten numbers the candidates are made of: 1 + tr; r32 - r23, r13 - r31, r21 - r12;
    # 1 + 2 r11 - tr, 1 + 2 r22 - tr, 1 + 2 r33 - tr; r12 + r21, r13 + r31, r23 + r32
    values = np.concatenate([(1 + tr)[..., None], m[..., [7, 2, 3]] - m[..., [5, 6, 1]], 1 + 2 * diag - tr[..., None],
                             m[..., [1, 2, 5]] + m[..., [3, 6, 7]]], axis=-1)
    # w^2, x^2, y^2, z^2 are (1 + tr, 1 + 2 r11 - tr, ...) / 4: compare tr, r11, r22, r33
    best = np.argmax(np.concatenate([tr[..., None], diag], axis=-1), axis=-1)
    q = np.take_along_axis(values, _CANDIDATES[best], axis=-1)
    return quat_canonical(quat_normalize(q))


# matrix_to_quat's candidates as indices into its ten numbers: 4 w q, 4 x q, 4 y q, 4 z q
_CANDIDATES = np.array([[0, 1, 2, 3], [1, 4, 7, 8], [2, 7, 5, 9], [3, 8, 9, 6]])


def _quat_candidate(r11, r12, r13, r21, r22, r23, r31, r32, r33) -> list[float]:
    """matrix_to_quat's candidate for one matrix (before normalising): the one np.argmax picks
    (the first of the largest of tr, r11, r22, r33)."""
    tr = r11 + r22 + r33
    best = max(range(4), key=(tr, r11, r22, r33).__getitem__)  # max keeps the first of equals
    if best == 0:
        return [1 + tr, r32 - r23, r13 - r31, r21 - r12]
    if best == 1:
        return [r32 - r23, 1 + 2 * r11 - tr, r12 + r21, r13 + r31]
    if best == 2:
        return [r13 - r31, r12 + r21, 1 + 2 * r22 - tr, r23 + r32]
    return [r21 - r12, r13 + r31, r23 + r32, 1 + 2 * r33 - tr]


def _unit_canonical(w: float, x: float, y: float, z: float) -> list[float]:
    """quat_canonical(quat_normalize(q)) of one quaternion in floats (numpy's sum of the squares
    runs from 0 in order)."""
    n = math.sqrt(0.0 + w * w + x * x + y * y + z * z)
    if not 0.0 < n < math.inf:
        raise ValueError("cannot normalise a zero or non-finite quaternion")
    q = [w / n, x / n, y / n, z / n]
    lead = next((v for v in q if v != 0), q[3])
    return [-v + 0.0 for v in q] if lead < 0 else [v + 0.0 for v in q]


def quat_angle(q1, q2):
    """Smallest rotation angle (rad, in [0, pi]) taking orientation q1 to q2.

    Uses atan2 on the relative quaternion instead of acos(|q1 . q2|), which loses half the
    digits for small angles. Sign of q1 or q2 does not matter.
    """
    rel = quat_multiply(quat_conjugate(quat_normalize(q1)), quat_normalize(q2))
    return _out(2 * np.arctan2(_norm3(rel[..., 1:]), np.abs(rel[..., 0])))


def quat_slerp(q0, q1, t) -> np.ndarray:
    """Spherical linear interpolation from q0 (t = 0) to q1 (t = 1), shortest path.

    q(t) = q0 * (q0^-1 q1)^t, with q1's sign flipped if needed so the path is the short one.
    The result is not sign-canonicalised, so it varies continuously in t; at t = 1 it may be
    -q1. t may be an array (broadcast against the batch dims) and may lie outside [0, 1]
    (extrapolation). The angle grows exactly linearly in t.
    """
    q0, q1 = quat_normalize(q0), quat_normalize(q1)
    t = np.asarray(t, dtype=float)
    # Shortest path: rel and -rel are one rotation; the canonical sign has w >= 0, so the
    # relative angle is <= pi. For exactly pi its tie-break fixes the direction, so q1 and -q1
    # still give the same path.
    rel = quat_canonical(quat_normalize(quat_multiply(quat_conjugate(q0), q1)))
    v = rel[..., 1:]
    half = np.arctan2(_norm3(v), rel[..., 0])  # half the angle, in [0, pi/2]
    # rel^t = (cos(t h), sin(t h) / sin(h) * v). The ratio tends to t for tiny h; below 1e-12
    # the Taylor term (t^2 - 1) h^2 / 6 is far under rounding, so t is used and 0/0 avoided.
    small = half < 1e-12
    safe = np.where(small, 1.0, half)
    ratio = np.where(small, t, np.sin(t * safe) / np.sin(safe))
    step = np.concatenate([np.cos(t * half)[..., None], ratio[..., None] * v], axis=-1)
    return quat_normalize(quat_multiply(q0, step))


# ---------------------------------------------------------------------------------------------
# Axis-angle and rotation vectors


def axis_angle_to_matrix(axis, angle) -> np.ndarray:
    """Rodrigues: rotation by ``angle`` rad about ``axis`` (normalised here; must be nonzero)."""
    axis = np.asarray(axis, dtype=float)
    if axis.shape[-1:] != (3,):
        raise ValueError(f"expected axes of shape (..., 3), got {axis.shape}")
    n = _norm3(axis)[..., None]
    if not np.all(np.isfinite(n)) or np.any(n == 0):
        raise ValueError("rotation axis must be a finite nonzero vector")
    k = axis / n
    c, s = _cos_sin(angle)
    c, s = c[..., None, None], s[..., None, None]
    kx, ky, kz = np.moveaxis(k, -1, 0)
    zero = np.zeros_like(kx)
    K = np.stack([zero, -kz, ky, kz, zero, -kx, -ky, kx, zero], -1).reshape(kx.shape + (3, 3))
    # R = c I + s [k]x + (1 - c) k k^T
    return c * np.eye(3) + s * K + (1 - c) * (k[..., :, None] * k[..., None, :])


def matrix_to_axis_angle(R) -> tuple:
    """(axis, angle) with angle in [0, pi] and a unit axis; identity gives axis (1, 0, 0).

    Read through the canonical quaternion: Shepperd's branch choice keeps it accurate near 0
    and near pi, and at exactly pi the sign rule picks a definite axis (first nonzero > 0).
    """
    q = matrix_to_quat(R)
    v = q[..., 1:]
    s = _norm3(v)
    angle = 2 * np.arctan2(s, q[..., 0])
    return _unit_or_x(v, s), _out(angle)


def _unit_or_x(v: np.ndarray, length: np.ndarray) -> np.ndarray:
    """v / length; where length is 0 (no rotation, any axis will do) the x axis."""
    zero = (length == 0)[..., None]
    return np.where(zero, np.array([1.0, 0.0, 0.0]), v / np.where(zero, 1.0, length[..., None]))


def rotvec_to_matrix(rotvec) -> np.ndarray:
    """Rotation vector (unit axis times angle, rad) -> matrix; the zero vector gives identity."""
    rv = np.asarray(rotvec, dtype=float)
    if rv.shape[-1:] != (3,):
        raise ValueError(f"expected rotation vectors of shape (..., 3), got {rv.shape}")
    angle = _norm3(rv)
    return axis_angle_to_matrix(_unit_or_x(rv, angle), angle)


def matrix_to_rotvec(R) -> np.ndarray:
    """Matrix -> rotation vector with length in [0, pi]."""
    axis, angle = matrix_to_axis_angle(R)
    return axis * np.asarray(angle)[..., None]


# ---------------------------------------------------------------------------------------------
# Cleaning up measured or parsed matrices


def nearest_rotation(R, tol: float = 1e-5) -> np.ndarray:
    """The rotation closest to a nearly orthonormal R (polar decomposition via SVD).

    Matrices read from files carry rounding (e.g. six printed decimals); this removes it.
    Raises ValueError if a singular value differs from 1 by more than ``tol`` or det(R) <= 0
    (a reflection or a scaled matrix is a mistake, not noise). Already orthonormal input
    (to 1e-12) is returned unchanged.
    """
    R = _as_matrices(R)
    if not np.all(np.isfinite(R)):
        raise ValueError("rotation matrix contains NaN or inf")
    if np.any(np.linalg.det(R) <= 0):
        raise ValueError("not a rotation matrix: determinant is not positive")
    err = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max(axis=(-2, -1))
    if np.all(err <= 1e-12):
        return R
    U, S, Vt = np.linalg.svd(R)
    if np.any(np.abs(S - 1) > tol):
        raise ValueError(
            f"not a rotation matrix: singular values {S.tolist()} differ from 1 by more than {tol}"
        )
    return np.where((err <= 1e-12)[..., None, None], R, U @ Vt)
