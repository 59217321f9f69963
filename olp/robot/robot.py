"""`Robot`: a URDF chain with its controller data and exact, fast kinematics."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from itertools import chain as _chain

import numpy as np

from olp.geometry import Pose
from olp.robot import choice, ik_numeric, ik_opw, ik_ur, native
from olp.robot.batch import flange_jacobian, flange_poses, joint_frames
from olp.robot.configuration import Branch, ConfigFlags, encode_flags, wrist_flipped
from olp.robot.kinematics import Chain, build_chain
from olp.robot.model import ControllerData, UrdfModel


@dataclass(frozen=True, eq=False)
class IkResult:
    """All joint solutions of an IK query, nearest first, with their branches; `reason` if none.
    `joints` holds them as one (n, dof) array; `solutions` as a tuple of its rows."""

    joints: np.ndarray
    branches: tuple[Branch, ...]
    reason: str | None = None

    @cached_property
    def solutions(self) -> tuple[np.ndarray, ...]:
        return tuple(self.joints)

    def __bool__(self) -> bool:
        return len(self.branches) > 0

    def __len__(self) -> int:
        return len(self.branches)

    @property
    def best(self) -> np.ndarray | None:
        return self.joints[0] if self.branches else None


_NONE = np.zeros((0, 0))


@dataclass(frozen=True)
class SingularityMeasures:
    """How close a joint vector is to each kind of singularity (0 = singular)."""

    wrist: float  # rad: angle of axis 5 away from aligning axes 4 and 6
    shoulder: float  # m: distance of the wrist centre from axis 1
    elbow: float  # rad: how far the elbow is from stretched
    manipulability: float  # sqrt(det(J J^T)) of the full geometric Jacobian

    def nearest(self, wrist_tol=np.radians(5), shoulder_tol=0.05, elbow_tol=np.radians(5)) -> str | None:
        for kind, value, tol in (("wrist", self.wrist, wrist_tol), ("shoulder", self.shoulder, shoulder_tol),
                                 ("elbow", self.elbow, elbow_tol)):
            if value < tol:
                return kind
        return None


def _as_matrix(pose) -> np.ndarray:
    return pose.matrix if isinstance(pose, Pose) else np.asarray(pose, dtype=float)


class Robot:
    """A robot from the library. Joint values are URDF values in rad (for the robots shipped they
    equal the controller's axis values); poses are tool0 in the robot base frame."""

    def __init__(self, name: str, urdf: UrdfModel, controller: ControllerData, folder: str | None = None):
        self.name = name
        self.urdf = urdf
        self.controller = controller
        self.folder = folder
        self.chain: Chain = build_chain(urdf)
        limits = [j.limits for j in self.chain.joints]
        self.lower = np.array([lim.lower for lim in limits])
        self.upper = np.array([lim.upper for lim in limits])
        self.velocity_limits = np.array([lim.velocity for lim in limits])
        self.acceleration_limits = np.array(controller.acceleration)
        self.jerk_limits = np.array(controller.jerk)
        self.home = np.array(controller.home)
        self.opw: ik_opw.OpwGeometry | None = None
        self.ur: ik_ur.UrGeometry | None = None
        self.not_opw_reason = self.not_closed_form_reason = None
        try:
            self.opw = ik_opw.OpwGeometry.from_chain(self.chain)
        except ik_opw.NotOpw as why:
            self.not_opw_reason = str(why)
            try:
                self.ur = ik_ur.UrGeometry.from_chain(self.chain)
            except ik_ur.NotUr as not_ur:
                self.not_closed_form_reason = f"not OPW: {why}; not UR-type: {not_ur}"

    @cached_property
    def _turn_axes(self) -> tuple:
        """The joint limits as `ik_opw.turns_of` wants them (computed once per robot)."""
        return ik_opw.turn_axes(self.lower, self.upper)

    @cached_property
    def _controller_rule(self) -> tuple[tuple, tuple]:
        """Axis signs and offsets as plain numbers (as to_controller_deg multiplies them)."""
        return tuple(self.controller.axis_sign), tuple(self.controller.axis_offset)

    @cached_property
    def _forward_at_zero(self) -> np.ndarray:
        # The direction the arm reaches at q = 0, perpendicular to axis 1: "front" is this side.
        if self.opw is not None:
            return np.array([1.0, 0.0, 0.0])
        frames, centre = self._arm_points(np.zeros(self.dof))
        axis1 = frames[0][:3, :3] @ self.chain.joints[0].axis
        axis1 = axis1 / np.linalg.norm(axis1)
        off = centre - frames[0][:3, 3]
        off = off - (off @ axis1) * axis1
        return off / np.linalg.norm(off)

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, {self.dof} axes, {self.solver} IK)"

    # -- structure --------------------------------------------------------------------------
    @property
    def dof(self) -> int:
        return self.chain.dof

    @cached_property
    def joint_names(self) -> list[str]:
        return [j.name for j in self.chain.joints]

    @property
    def axis_names(self) -> list[str]:
        return list(self.controller.axis_names)

    @property
    def solver(self) -> str:
        """'opw' (spherical wrist) or 'ur' (UR-type): closed forms with all 8 branches; else 'numeric'."""
        return "opw" if self.opw is not None else "ur" if self.ur is not None else "numeric"

    @property
    def closed_form(self) -> bool:
        return self.opw is not None or self.ur is not None

    def within_limits(self, q, margin: float = 0.0) -> bool:
        q = np.asarray(q, dtype=float)
        return bool(np.all(q >= self.lower + margin) and np.all(q <= self.upper - margin))

    def to_controller_deg(self, q) -> np.ndarray:
        """The axis values the controller displays, in degrees: sign * q + offset, plus the axis
        couplings of robot.toml (FANUC: J3 against the horizon = URDF J3 - URDF J2). (dof,) or (N, dof)."""
        sign, offset = np.array(self.controller.axis_sign), np.array(self.controller.axis_offset)
        q = np.asarray(q, dtype=float)
        rad = sign * q + offset
        for axis, source, factor in self.controller.axis_coupling:
            rad[..., axis] += factor * q[..., source]
        return np.degrees(rad)

    def from_controller_deg(self, axes_deg) -> np.ndarray:
        """URDF joint values (rad) of controller axis values (deg): the inverse of to_controller_deg."""
        sign, offset = np.array(self.controller.axis_sign), np.array(self.controller.axis_offset)
        q = (np.radians(np.asarray(axes_deg, dtype=float)) - offset) / sign
        for axis, source, factor in self.controller.axis_coupling:
            q[..., axis] -= factor * q[..., source] / sign[axis]
        return q

    # -- forward kinematics -----------------------------------------------------------------
    def fk(self, q) -> Pose:
        return Pose.from_matrix(self.chain.fk(q))

    def fk_matrix(self, q) -> np.ndarray:
        return self.chain.fk(q)

    def fk_batch(self, q) -> np.ndarray:
        """Flange poses (N, 4, 4) for joints (N, dof)."""
        q = np.asarray(q, dtype=float)
        if q.ndim != 2 or q.shape[1] != self.dof:
            raise ValueError(f"expected shape (N, {self.dof}), got {q.shape}")
        return flange_poses(self.chain, q)

    def jacobian(self, q) -> np.ndarray:
        """Geometric Jacobian (6 x dof) of the flange in the base frame: rows vx vy vz wx wy wz."""
        return flange_jacobian(self.chain, q)

    # -- configuration ------------------------------------------------------------------------
    def _arm_points(self, q):
        frames, flange = self.chain.fk_frames(q)
        if self.opw is not None:
            centre = flange[:3, :3] @ self.opw.wrist_in_flange + flange[:3, 3]
        else:  # no spherical wrist: the origin of joint 5 stands in for the wrist centre
            centre = frames[4][:3, 3] if self.dof >= 5 else flange[:3, 3]
        return frames, centre

    def branch(self, q) -> Branch:
        """The solution family of q (for OPW arms: the vendors' definitions, A3 relative to stretched);
        `branch_codes` of one row."""
        return _BRANCHES[int(self.branch_codes(q)[0])]

    def branch_codes(self, q) -> np.ndarray:
        """The configuration code (`Branch.code`) of every row of joints (N, dof), in one batch (int
        array (N,)): shoulder back 4, elbow down 2, wrist flipped 1."""
        q = np.asarray(q, dtype=float).reshape(-1, self.dof)
        origins, axes, flange = joint_frames(self.chain, q)
        if self.opw is not None:
            centre = flange[:, :3, :3] @ self.opw.wrist_in_flange + flange[:, :3, 3]
        else:
            centre = origins[:, 4] if self.dof >= 5 else flange[:, :3, 3]
        axis1 = axes[0, 0] if len(q) else self.chain.fixed[0][:3, :3] @ self.chain.joints[0].axis
        forward = axis_rotation_vec(axis1, q[:, 0], self._forward_at_zero)
        back = np.einsum("ij,ij->i", forward, centre - origins[:, 0]) < 0.0
        flip = wrist_flipped(self.to_controller_deg(q)[:, 4]) if self.dof >= 5 else np.zeros(len(q), bool)
        if self.opw is not None:
            up = ik_opw._wrap(-self.opw.s3 * q[:, 2] - self.opw.elbow_stretched) < 0.0
        else:
            shoulder, elbow = origins[:, 1], origins[:, 2]
            side = np.cross(axis1 / np.linalg.norm(axis1), forward * np.where(back, -1.0, 1.0)[:, None])
            up = np.einsum("ij,ij->i", np.cross(centre - shoulder, elbow - shoulder), side) < 0.0
        return 4 * back + 2 * ~up + flip

    def config_flags(self, q) -> ConfigFlags:
        """Branch plus KUKA S/T and ABB cf1/cf4/cf6/cfx of a joint vector."""
        return encode_flags(self.branch(q), self.to_controller_deg(q))

    def matches(self, q, want) -> bool:
        """Does q have the configuration `want` (a Branch, KukaStatusTurn or AbbConfData)?"""
        return self._matches(q, want)

    def _matches(self, q, want) -> bool:
        """Does q have the configuration `want`? (olp.robot.choice.allows_one: an axis on a flag boundary,
        within its tolerance, matches both sides)."""
        if want is None:
            return True
        if isinstance(want, Branch):
            return self.branch(q) == want
        rules = choice.rules_of(want, self.dof)
        return choice.allows_one(rules, self.branch(q).code, self.to_controller_deg(q).tolist())

    # -- inverse kinematics -------------------------------------------------------------------
    def ik(self, pose, near=None, branch=None, flags=None, within_limits: bool = True,
           seeds=None) -> IkResult:
        """All solutions for a tool0 pose (Pose or 4x4 in the base frame), nearest to `near` first.

        branch: keep only solutions of this Branch; flags: a KukaStatusTurn or AbbConfData to match.
        Closed-form arms (OPW, UR-type) get every branch and every extra turn within the limits;
        other arms get what the numeric solver finds from `near`, the home position and `seeds`.
        """
        target = _as_matrix(pose)
        near = self.home if near is None else np.asarray(near, dtype=float)
        if branch is None and flags is None and self.closed_form and native.kernel is not None:
            found = self._ik_native(target, near, within_limits)  # the same answer, compiled
            if found is not None:
                data, labels = found
                if labels:
                    return IkResult(np.frombuffer(data).reshape(len(labels), self.dof), labels)
                return IkResult(_NONE, (), self._no_solution(target, near, within_limits))
        if self.opw is not None:
            joints, labels = self._ik_opw(target, near, within_limits)
        elif self.ur is not None:
            joints, labels = self._ik_ur(target, near, within_limits)
        else:
            joints = [tuple(q.tolist()) for q in self._ik_numeric(target, near, seeds)]
            labels = [self.branch(q) for q in joints]
        if (branch is not None or flags is not None) and labels:
            if self.opw is not None and flags is not None:
                keep = self._filter_opw(joints, labels, target, branch, flags)
            else:
                keep = [k for k, (q, b) in enumerate(zip(joints, labels))
                        if (branch is None or b == branch) and (flags is None or self._matches(q, flags))]
            if not keep:
                return IkResult(_NONE, (), "no solution with the requested configuration")
            if len(keep) < len(labels):
                joints, labels = [joints[k] for k in keep], [labels[k] for k in keep]
        if not labels:
            return IkResult(_NONE, (), self._no_solution(target, near, within_limits))
        return _nearest_first(joints, labels, near)

    def _no_solution(self, target, near, within_limits) -> str:
        reason = "no solution: the pose is out of reach" if self.closed_form or not within_limits \
            else "no solution found: the pose is out of reach or the solver did not converge"
        if self.closed_form and within_limits and self.ik_closed_form(target, near):
            reason = "no solution within the joint limits"
        return reason

    def _filter_opw(self, rows, labels, target, branch, flags) -> list:
        """The indices of the candidates with `branch` and `flags` (olp.robot.choice.allows_one), their
        codes as `_matches` judges them, without an FK per candidate: elbow and wrist bits follow from q
        as in `branch`; the shoulder bit is the closed form's label unless the wrist centre is within
        1 um of axis 1 (then FK decides, as in `branch`)."""
        opw = self.opw
        w = opw.wrist_in_flange
        cx = target[0, 3] + target[0, 0] * w[0] + target[0, 1] * w[1] + target[0, 2] * w[2]
        cy = target[1, 3] + target[1, 0] * w[0] + target[1, 1] * w[1] + target[1, 2] * w[2]
        shoulder_sure = math.sqrt(max(float(cx * cx + cy * cy) - opw.lateral ** 2, 0.0)) > 1e-6
        signs, offsets = self._controller_rule
        coupling = self.controller.axis_coupling
        rules = choice.rules_of(flags, self.dof)
        degrees, pi, two_pi = math.degrees, math.pi, 2.0 * math.pi
        s3, stretched = opw.s3, opw.elbow_stretched
        found = []
        for i, (q, b) in enumerate(zip(rows, labels)):
            if branch is not None and b != branch:
                continue
            shoulder = b.code & 4 if shoulder_sure else self.branch(q).code & 4
            v = -s3 * q[2]
            elbow = 0 if ((v - stretched) + pi) % two_pi - pi < 0.0 else 2  # ik_opw._wrap(...) < 0: up
            deg = [degrees(sign * x + off) for sign, x, off in zip(signs, q, offsets)]
            for axis, source, factor in coupling:
                deg[axis] += degrees(factor * q[source])
            if choice.allows_one(rules, shoulder + elbow + (deg[4] < 0.0), deg):
                found.append(i)
        return found

    @cached_property
    def _flip_rule(self) -> tuple[float, float]:
        """Axis 5's controller sign and offset: the wrist bit is A5 as the controller shows it below 0."""
        return self.controller.axis_sign[4], self.controller.axis_offset[4]

    @cached_property
    def _native_kernel(self):
        """The closed form's constants, the turn tables and the labels for the compiled kernel."""
        ur = chain = None
        if self.ur is not None:  # the UR closed form, and the chain for its branch labels
            ur = self.ur.native_constants
            chain = [float(x) for m in (*self.chain.fixed, self.chain.end) for x in np.asarray(m, float).ravel()]
            chain += [float(x) for j in self.chain.joints for x in j.axis] + self._forward_at_zero.tolist()
        return native.kernel.kernel(None if self.opw is None else self.opw.scalars, self._turn_axes,
                                    *self._flip_rule, _OPW_ARM_BITS, _BRANCHES, ur=ur, chain=chain)

    def __getstate__(self) -> dict:
        """Pickled and copied without the compiled kernel's data (made again where it is used)."""
        state = dict(self.__dict__)
        state.pop("_native_kernel", None)
        return state

    def _ik_native(self, target, near, within_limits, sort: bool = True):
        """`_ik_opw` or `_ik_ur` by the compiled kernel, and sorted as `_nearest_first` sorts: (n * dof
        float64 as a bytearray, the labels); unsorted: what `_ik_opw` / `_ik_ur` return. None where
        the kernel does not take the input (then the Python code runs)."""
        kernel = native.kernel
        if self.opw is not None:
            return kernel.opw_ik(self._native_kernel, target, near, within_limits, sort)
        if not within_limits or len(near) != 6:
            return None
        return kernel.turns(self._native_kernel, *self._ur_arms(target, near), near, sort)

    def _ik_opw(self, target, near, within_limits) -> tuple[list[tuple[float, ...]], list[Branch]]:
        """Every solution (each base solution's turns within the limits, in turn order) and its label."""
        if native.kernel is not None:
            found = self._ik_native(target, near, within_limits, sort=False)
            if found is not None:
                return found
        flip_sign, flip_offset = self._flip_rule
        labels = _OPW_LABELS
        base: list = []
        base_labels: list = []
        for index, q in ik_opw.solve(self.opw, target, q4_hint=near[3]):
            # Duplicates only arise among the base solutions (both wrist roots at a wrist singularity);
            # distinct base solutions stay distinct under whole turns.
            q3, q2 = q[3], q[2]
            for kept in base:  # (q4 and q3 tell most pairs apart at once)
                if abs(q3 - kept[3]) <= 2e-8 and abs(q2 - kept[2]) <= 2e-8 and _same_solution(q, kept):
                    break
            else:
                base.append(q)
                base_labels.append(labels[index][flip_sign * q[4] + flip_offset < 0.0])
        if not within_limits:
            return base, base_labels
        return ik_opw.turns_of_each(base, base_labels, self._turn_axes)

    def _ik_ur(self, target, near, within_limits) -> tuple[list[tuple[float, ...]], list[Branch]]:
        # shoulder and elbow labels are turn-invariant: one FK per base solution; the wrist label
        # follows A5's sign, which a whole turn of A5 can change
        if within_limits and native.kernel is not None:
            found = self._ik_native(target, near, within_limits, sort=False)
            if found is not None:
                return found
        flip_sign, flip_offset = self._flip_rule
        base = self._ur_base(target, near)
        if not within_limits:
            return [q for q, _ in base], [b for _, b in base]
        rows, arms = ik_opw.turns_of_each([q for q, _ in base], [b.code & 6 for _, b in base], self._turn_axes)
        degrees = math.degrees
        return rows, [Branch.of_code(arm + wrist_flipped(degrees(flip_sign * q[4] + flip_offset)))
                      for q, arm in zip(rows, arms)]

    def _ur_base(self, target, near) -> list:
        """The UR closed form's distinct solutions with their branches (one FK each)."""
        return _unique([(q, self.branch(q)) for _, q in ik_ur.solve(self.ur, target, q6_hint=near[5])])

    def _ur_arms(self, target, near) -> tuple[list, list]:
        """`_ur_base`'s solutions and the shoulder and elbow bits of their branches (turn-invariant).
        Compiled: the kernel's FK gives the bits, `branch` where the kernel is unsure of a sign (within
        1e-9 of a shoulder or elbow singularity), so the bits are those of `branch`."""
        found = native.kernel.ur_base(self._native_kernel, target, float(near[5]))
        if found is None:
            base = self._ur_base(target, near)
            return [q for q, _ in base], [b.code & 6 for _, b in base]
        base = _unique([(q, code if code >= 0 else self.branch(q).code & 6) for q, code in found])
        return [q for q, _ in base], [code for _, code in base]

    def ik_closed_form(self, flange, near=None) -> list[np.ndarray]:
        """The closed form's base solutions (wrapped to (-pi, pi], no limits, no labels, no sorting),
        for callers that pick the nearest themselves (jogging); [] for arms without one."""
        near = self.home if near is None else near
        if self.opw is not None:
            return [np.array(q) for _, q in ik_opw.solve(self.opw, flange, q4_hint=near[3])]
        if self.ur is not None:
            return [np.array(q) for _, q in ik_ur.solve(self.ur, flange, q6_hint=near[5])]
        return []

    def _ik_numeric(self, target, near, seeds) -> list[np.ndarray]:
        starts = [near, self.home] + ([] if seeds is None else [np.asarray(s, float) for s in seeds])
        out = []
        for start in starts:
            result = ik_numeric.solve_dls(self.chain, target, start, self.lower, self.upper)
            if result.converged:
                out.append(result.q)
        return [q for q, _ in _unique([(q, None) for q in out])]

    def ik_batch(self, poses) -> tuple[np.ndarray, np.ndarray]:
        """Closed-form arms only: the 8 branches for (N, 4, 4) poses, wrapped to (-pi, pi], and a
        validity mask (reachable and inside the joint limits up to whole turns)."""
        if self.opw is not None:
            q, ok = ik_opw.solve_batch(self.opw, poses)
        elif self.ur is not None:
            q, ok = ik_ur.solve_batch(self.ur, poses)
        else:
            raise ValueError(f"{self.name} has no closed-form IK ({self.not_closed_form_reason}); use ik()")
        kernel = native.kernel
        if kernel is not None and q.ndim == 3:  # the same test, compiled
            ok = np.ascontiguousarray(ok)
            kernel.within_turns(np.ascontiguousarray(q), np.ascontiguousarray(self.lower, dtype=float),
                                np.ascontiguousarray(self.upper, dtype=float), ok)
            return q, ok
        turns_ok = (self.upper - self.lower >= 2 * np.pi) | (
            ((q >= self.lower) & (q <= self.upper))
            | ((q + 2 * np.pi >= self.lower) & (q + 2 * np.pi <= self.upper))
            | ((q - 2 * np.pi >= self.lower) & (q - 2 * np.pi <= self.upper)))
        return q, ok & np.all(turns_ok, axis=-1)

    # -- singularities -------------------------------------------------------------------------
    def singularity(self, q) -> SingularityMeasures:
        q = np.asarray(q, dtype=float)
        frames, centre = self._arm_points(q)
        dirs = [f[:3, :3] @ j.axis for f, j in zip(frames, self.chain.joints)]
        wrist = float(np.arccos(np.clip(abs(dirs[3] @ dirs[5]), 0.0, 1.0))) if self.dof >= 6 else np.inf
        d1 = dirs[0] / np.linalg.norm(dirs[0])
        off = centre - frames[0][:3, 3]
        shoulder = float(np.linalg.norm(off - (off @ d1) * d1))
        if self.opw is not None:
            elbow = abs(float(ik_opw._wrap(-self.opw.s3 * q[2] - self.opw.elbow_stretched)))
            elbow = min(elbow, np.pi - elbow)
        else:
            upper_arm = frames[2][:3, 3] - frames[1][:3, 3]
            forearm = centre - frames[2][:3, 3]
            cos = upper_arm @ forearm / (np.linalg.norm(upper_arm) * np.linalg.norm(forearm))
            elbow = float(np.arccos(np.clip(abs(cos), 0.0, 1.0)))
        jac = self.jacobian(q)
        manipulability = float(np.sqrt(max(np.linalg.det(jac @ jac.T), 0.0)))
        return SingularityMeasures(wrist, shoulder, elbow, manipulability)


def _nearest_first(rows: list, labels: list, near) -> IkResult:
    """The solutions (tuples) sorted by squared distance to `near` (stable: equals keep their order).
    The distances are summed axis after axis, as numpy sums a row of six."""
    n = len(rows)
    if n == 1:
        return IkResult(np.array(rows), (labels[0],))
    if len(near) == 6:
        n0, n1, n2, n3, n4, n5 = near.tolist()
        dist = [(q0 - n0) * (q0 - n0) + (q1 - n1) * (q1 - n1) + (q2 - n2) * (q2 - n2) + (q3 - n3) * (q3 - n3)
                + (q4 - n4) * (q4 - n4) + (q5 - n5) * (q5 - n5) for q0, q1, q2, q3, q4, q5 in rows]
    else:
        diff = np.array(rows) - near
        dist = (diff * diff).sum(axis=1).tolist()
    order = sorted(range(n), key=dist.__getitem__)
    joints = np.fromiter(_chain.from_iterable([rows[k] for k in order]), float, n * len(near)).reshape(n, -1)
    return IkResult(joints, tuple([labels[k] for k in order]))


def axis_rotation_vec(axis, angle, vector) -> np.ndarray:
    from olp.robot.kinematics import axis_rotation

    return axis_rotation(axis / np.linalg.norm(axis), angle) @ vector


def _unique(solutions) -> list:
    """Drop duplicates (e.g. both wrist roots at a wrist singularity); items are (q, branch)."""
    seen: dict = {}
    for item in solutions:
        seen.setdefault(tuple(round(float(x), 8) for x in item[0]), item)
    return list(seen.values())


def _same_solution(a, b) -> bool:
    """Does `_unique` take a and b for one solution (equal when rounded to 8 decimals)? Values that
    round alike differ by at most 1e-8, so the cheap test rules out nearly every pair first."""
    for x, y in zip(a, b):
        if abs(x - y) > 2e-8:
            return False
    return tuple(round(float(x), 8) for x in a) == tuple(round(float(x), 8) for x in b)


# (shoulder, elbow) bits of the 8 closed-form solutions, in ik_opw.BRANCH_SIGNS order
_OPW_ARM_BITS = tuple(4 * (shoulder < 0) + 2 * (elbow > 0) for shoulder, elbow, _ in ik_opw.BRANCH_SIGNS)
# their labels, indexed [solution index][wrist flipped]
_OPW_LABELS = tuple((Branch.of_code(bits), Branch.of_code(bits + 1)) for bits in _OPW_ARM_BITS)
_BRANCHES = tuple(Branch.of_code(code) for code in range(8))  # by code
