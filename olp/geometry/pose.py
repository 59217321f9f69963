"""`Pose`: an immutable rigid transform, position in metres plus a unit quaternion (w, x, y, z).

A pose T = (R, p) maps points of its own frame into the parent frame: ``x_parent = R x + p``.
``a @ b`` is ``T_a T_b``: b expressed in a's frame. SI units inside; the named edge constructors
(``from_kuka_abc``, ``from_abb``) and their ``to_`` twins are the only places with mm and degrees.

The quaternion is stored normalised and sign-canonical (w >= 0; if w == 0 the first nonzero of
x, y, z is positive), so equal rotations built the same way compare and hash equal. Equality is
exact float equality of the stored tuples; use ``isclose`` to compare with a tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from olp.geometry import rotations as rot

__all__ = ["Pose", "poses_to_matrices", "matrices_to_poses", "tool_inverse", "flange_of"]

# A quaternion shorter than this is treated as zero: its direction is meaningless.
_MIN_QUAT_NORM = 1e-12


def _finite_floats(values, n: int, what: str) -> tuple[float, ...]:
    arr = np.asarray(values, dtype=float)
    if arr.shape != (n,):
        raise ValueError(f"{what} must have {n} components, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} contains NaN or inf: {arr.tolist()}")
    return tuple(float(v) + 0.0 for v in arr)  # + 0.0 drops negative zeros


def _canonical_unit_quaternion(values) -> tuple[float, float, float, float]:
    q = np.array(_finite_floats(values, 4, "quaternion"))
    norm = math.sqrt(float(q @ q))
    if norm < _MIN_QUAT_NORM:
        raise ValueError(f"quaternion {q.tolist()} is zero; it describes no rotation")
    # Dividing an already unit quaternion by its computed norm can move the last bit; skipping
    # that keeps Pose(p.position, p.quaternion) == p and dataclasses.replace() stable.
    if abs(norm - 1.0) > 4e-16:
        q = q / norm
    return tuple(float(v) for v in rot.quat_canonical(q))


@dataclass(frozen=True, eq=True)
class Pose:
    """Rigid transform: ``position`` (m) and ``quaternion`` (w, x, y, z). Default: identity."""

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quaternion: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        # frozen: fields are set once here through object.__setattr__
        object.__setattr__(self, "position", _finite_floats(self.position, 3, "position"))
        object.__setattr__(self, "quaternion", _canonical_unit_quaternion(self.quaternion))

    # -- constructors (SI) --------------------------------------------------------------------

    @classmethod
    def identity(cls) -> Pose:
        return cls()

    @classmethod
    def from_translation(cls, x: float, y: float, z: float) -> Pose:
        return cls((x, y, z))

    @classmethod
    def from_rotation(cls, R, position: Sequence[float] = (0.0, 0.0, 0.0)) -> Pose:
        """From a 3x3 rotation; slightly non-orthonormal input is projected onto a rotation."""
        return cls(position, rot.matrix_to_quat(rot.nearest_rotation(R)))

    @classmethod
    def from_matrix(cls, T) -> Pose:
        """From a 4x4 homogeneous matrix. Raises ValueError if it is not a rigid transform."""
        T = np.asarray(T, dtype=float)
        if T.shape != (4, 4):
            raise ValueError(f"expected a 4x4 matrix, got shape {T.shape}")
        if not np.allclose(T[3], (0.0, 0.0, 0.0, 1.0), rtol=0, atol=1e-9):
            raise ValueError(f"last row of a transform must be (0, 0, 0, 1), not {T[3]}")
        return cls.from_rotation(T[:3, :3], T[:3, 3])

    @classmethod
    def from_xyz_rpy(cls, x, y, z, roll, pitch, yaw) -> Pose:
        """Metres; R = Rz(yaw) Ry(pitch) Rx(roll), radians."""
        return cls((x, y, z), rot.matrix_to_quat(rot.rpy_to_matrix(roll, pitch, yaw)))

    @classmethod
    def from_zyz(cls, x, y, z, alpha, beta, gamma) -> Pose:
        """Metres; Euler z-y'-z'': R = Rz(alpha) Ry(beta) Rz(gamma), radians."""
        return cls((x, y, z), rot.matrix_to_quat(rot.zyz_to_matrix(alpha, beta, gamma)))

    @classmethod
    def from_axis_angle(cls, position, axis, angle: float) -> Pose:
        return cls(position, rot.matrix_to_quat(rot.axis_angle_to_matrix(axis, angle)))

    @classmethod
    def from_rotvec(cls, position, rotvec) -> Pose:
        return cls(position, rot.matrix_to_quat(rot.rotvec_to_matrix(rotvec)))

    # -- vendor edges (mm, deg) ---------------------------------------------------------------

    @classmethod
    def from_kuka_abc(cls, x_mm, y_mm, z_mm, a_deg, b_deg, c_deg) -> Pose:
        """KUKA frame {X, Y, Z, A, B, C}: mm and degrees, R = Rz(A) Ry(B) Rx(C)."""
        R = rot.abc_to_matrix(math.radians(a_deg), math.radians(b_deg), math.radians(c_deg))
        return cls((x_mm / 1000.0, y_mm / 1000.0, z_mm / 1000.0), rot.matrix_to_quat(R))

    @classmethod
    def from_abb(cls, x_mm, y_mm, z_mm, q1, q2, q3, q4) -> Pose:
        """ABB robtarget trans (mm) and rot [q1, q2, q3, q4] = (w, x, y, z)."""
        return cls((x_mm / 1000.0, y_mm / 1000.0, z_mm / 1000.0), (q1, q2, q3, q4))

    def to_kuka_abc(self) -> tuple[float, float, float, float, float, float]:
        """(X, Y, Z) in mm and (A, B, C) in degrees, each in (-180, 180]; at B = +-90, C = 0."""
        a, b, c = rot.matrix_to_abc(self.rotation)
        x, y, z = (1000.0 * v for v in self.position)
        return (x, y, z, math.degrees(a), math.degrees(b), math.degrees(c))

    def to_abb(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """((x, y, z) mm, (q1, q2, q3, q4)) as in a RAPID robtarget."""
        x, y, z = (1000.0 * v for v in self.position)
        return (x, y, z), self.to_abb_quaternion()

    def to_abb_quaternion(self) -> tuple[float, float, float, float]:
        """RAPID orient [q1, q2, q3, q4]: scalar first, the same as ``quaternion``."""
        return self.quaternion

    # -- conversions (SI) ---------------------------------------------------------------------

    def to_xyz_rpy(self) -> tuple[float, float, float, float, float, float]:
        """(x, y, z, roll, pitch, yaw): metres and radians; at pitch = +-pi/2, roll = 0."""
        roll, pitch, yaw = rot.matrix_to_rpy(self.rotation)
        return (*self.position, float(roll), float(pitch), float(yaw))

    def to_zyz(self) -> tuple[float, float, float, float, float, float]:
        """(x, y, z, alpha, beta, gamma): beta in [0, pi]; at beta = 0 or pi, gamma = 0."""
        alpha, beta, gamma = rot.matrix_to_zyz(self.rotation)
        return (*self.position, float(alpha), float(beta), float(gamma))

    @property
    def p(self) -> np.ndarray:
        """Position as a new (3,) array (m)."""
        return np.array(self.position)

    @property
    def q(self) -> np.ndarray:
        """Quaternion as a new (4,) array (w, x, y, z)."""
        return np.array(self.quaternion)

    @property
    def rotation(self) -> np.ndarray:
        """3x3 rotation matrix (a new array)."""
        return self._matrix()[:3, :3].copy()

    @property
    def matrix(self) -> np.ndarray:
        """4x4 homogeneous transform (a new array)."""
        return self._matrix().copy()

    def _matrix(self) -> np.ndarray:
        """The 4x4 transform, made once per pose (the pose is immutable) and kept read-only; not
        a field, so equality, hashing and `dataclasses.replace` do not see it."""
        T = self.__dict__.get("_matrix_cache")
        if T is None:
            T = np.eye(4)
            T[:3, :3] = rot.quat_to_matrix(self.q)
            T[:3, 3] = self.position
            T.flags.writeable = False
            object.__setattr__(self, "_matrix_cache", T)
        return T

    # -- algebra ------------------------------------------------------------------------------

    def __matmul__(self, other: Pose) -> Pose:
        """T_self T_other: ``other`` given in this pose's frame."""
        if not isinstance(other, Pose):
            return NotImplemented
        return Pose(self.transform_point(other.position), rot.quat_multiply(self.q, other.q))

    def inv(self) -> Pose:
        """Inverse transform: (R^T, -R^T p)."""
        return Pose(-(self.rotation.T @ self.p), rot.quat_conjugate(self.q))

    def rotate_vector(self, v) -> np.ndarray:
        """R v for a vector (3,) or vectors (..., 3); the translation is not applied."""
        return np.asarray(v, dtype=float) @ self.rotation.T

    def transform_point(self, point) -> np.ndarray:
        """R x + p for one point (3,)."""
        return self.rotation @ np.asarray(point, dtype=float) + self.p

    def transform_points(self, points) -> np.ndarray:
        """R x + p for points of shape (N, 3) (or any (..., 3))."""
        return np.asarray(points, dtype=float) @ self.rotation.T + self.p

    def offset(self, x: float = 0.0, y: float = 0.0, z: float = 0.0,
               a: float = 0.0, b: float = 0.0, c: float = 0.0) -> Pose:
        """This pose moved by (x, y, z) m and turned by R = Rz(a) Ry(b) Rx(c) (rad) in the axes
        of the frame it is given in: ``delta @ self`` (RoboDK's ``Offset``, RAPID ``Offs`` for a
        pure translation, KRL ``{X ..}:P``). The same convention as a program's ``p.offset(...)``,
        which takes mm and degrees."""
        return self._delta(x, y, z, a, b, c) @ self

    def rel_tool(self, x: float = 0.0, y: float = 0.0, z: float = 0.0,
                 a: float = 0.0, b: float = 0.0, c: float = 0.0) -> Pose:
        """This pose moved by (x, y, z) m and turned by R = Rz(a) Ry(b) Rx(c) (rad) in its own
        axes (the tool's, for a TCP pose): ``self @ delta`` (RoboDK's and RAPID's ``RelTool``, KRL
        ``P:{X ..}``). ``pose.rel_tool(z=-0.1)`` is 100 mm back along the tool's z axis."""
        return self @ self._delta(x, y, z, a, b, c)

    @staticmethod
    def _delta(x, y, z, a, b, c) -> Pose:
        return Pose((x, y, z), rot.matrix_to_quat(rot.abc_to_matrix(a, b, c)))

    def interpolate(self, other: Pose, s: float) -> Pose:
        """Position lerp, orientation slerp (shortest path); scalar s: 0 gives self, 1 other."""
        position = (1.0 - s) * self.p + s * other.p  # exact at both ends
        return Pose(position, rot.quat_slerp(self.q, other.q, s))

    def distance(self, other: Pose) -> tuple[float, float]:
        """(translation in m, smallest rotation angle in rad) between the two poses."""
        return (
            float(np.linalg.norm(other.p - self.p)),
            float(rot.quat_angle(self.q, other.q)),
        )

    def isclose(self, other: Pose, tol_pos: float = 1e-9, tol_ang: float = 1e-9) -> bool:
        dp, da = self.distance(other)
        return dp <= tol_pos and da <= tol_ang

    def __repr__(self) -> str:
        x, y, z, a, b, c = self.to_kuka_abc()
        return (
            f"Pose(x={x:.3f} mm, y={y:.3f} mm, z={z:.3f} mm, "
            f"A={a:.3f} deg, B={b:.3f} deg, C={c:.3f} deg)"
        )


# -- batches ----------------------------------------------------------------------------------


def poses_to_matrices(poses: Sequence[Pose]) -> np.ndarray:
    """Stack poses into homogeneous matrices of shape (N, 4, 4)."""
    n = len(poses)
    T = np.zeros((n, 4, 4))
    T[:, 3, 3] = 1.0
    if n:
        T[:, :3, :3] = rot.quat_to_matrix(np.array([p.quaternion for p in poses]))
        T[:, :3, 3] = np.array([p.position for p in poses])
    return T


def matrices_to_poses(matrices) -> list[Pose]:
    """Inverse of `poses_to_matrices` for an (N, 4, 4) array; same checks as `Pose.from_matrix`."""
    T = np.asarray(matrices, dtype=float)
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise ValueError(f"expected matrices of shape (N, 4, 4), got {T.shape}")
    if not np.allclose(T[:, 3], (0.0, 0.0, 0.0, 1.0), rtol=0, atol=1e-9):
        raise ValueError("last row of every homogeneous transform must be (0, 0, 0, 1)")
    quats = rot.matrix_to_quat(rot.nearest_rotation(T[:, :3, :3]))
    return [Pose(p, q) for p, q in zip(T[:, :3, 3], quats)]


# -- tools ------------------------------------------------------------------------------------


def tool_inverse(tool):
    """TCP -> flange: the inverse of a tool (its TCP in the flange frame), a Pose for a Pose, else
    the inverse of the 4x4 matrix. A read-only matrix that owns its numbers (a tool as
    `olp.motion.resolve.TargetResolver.tool` keeps it) is inverted once; its inverse is read-only."""
    if isinstance(tool, Pose):
        return tool.inv()
    if isinstance(tool, np.ndarray) and not tool.flags.writeable and tool.flags.owndata:
        found = _INVERSES.get(id(tool))
        if found is None or found[0] is not tool:
            if len(_INVERSES) >= 64:
                _INVERSES.clear()
            inverse = np.linalg.inv(tool)
            inverse.flags.writeable = False
            found = _INVERSES[id(tool)] = (tool, inverse)
        return found[1]
    return np.linalg.inv(tool)


_INVERSES: dict[int, tuple[np.ndarray, np.ndarray]] = {}  # id -> (kept tool matrix, its inverse)


def flange_of(tcp, tool):
    """The flange pose that puts the TCP of `tool` (flange -> TCP) on `tcp`: tcp @ tool^-1, the one
    place this is written (olp.motion.resolve, olp.cell.reach, olp.planning use it). Poses give a
    Pose; a 4x4 or (N, 4, 4) array of TCP poses with a 4x4 tool gives an array."""
    if isinstance(tcp, Pose):
        return tcp @ tool_inverse(tool if isinstance(tool, Pose) else Pose.from_matrix(tool))
    return np.asarray(tcp) @ tool_inverse(tool.matrix if isinstance(tool, Pose) else np.asarray(tool))
