"""What manual motion must not run into: software limit switches, singularities and collisions.

A motion generator asks `assess(q)` about the joints it would stand at if it began braking now,
and `verdict(before, after)` whether going from the last such state to the new one is allowed.
The rule everywhere is "never deeper": a state inside a margin is refused only when it is deeper
inside than the one before, so a robot that stands at a limit (or starts in a singularity) can
always be moved out of it. Jogging, lead-through and the main window's manual pose use it.

The collision slack comes from `olp.controller.clearance` (the pair bounds that spare most
distance queries); the limits and the singularity measures (with their bounds) are here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from olp.controller.clearance import Clearance, pair_text
from olp.robot.batch import singularity_measures
from olp.sim.bounds import arm_bounds

EPS_JOINT = 1e-9  # rad
EPS_SINGULAR = 1e-6  # rad or m: a singularity measure must grow by more than this to count as leaving
EPS_CLEAR = 1e-6  # m
SINGULAR_KINDS = ("wrist", "shoulder", "elbow")


@dataclass(frozen=True)
class GuardOptions:
    """joint_margin: how far before the URDF limits (the software limit switches) motion stops.
    wrist / shoulder / elbow: singularity distances (rad, m, rad) Cartesian motion keeps.
    clearance: distance (m) kept from every checked pair; tcp_zone: a tool point this close to
    the TCP may touch a process partner (the wire tip on the seam; `MotionGuard.partners`) but not
    penetrate it. reach: query distance (m)."""

    joint_margin: float = math.radians(0.1)
    wrist: float = math.radians(5.0)
    shoulder: float = 0.05
    elbow: float = math.radians(5.0)
    clearance: float = 0.005
    tcp_zone: float = 0.005
    reach: float = 0.05


class Assessment:
    """How much room a joint vector leaves: per-axis slack to the limits (rad, negative = beyond),
    singularity measures (None when not asked) and collision slack (m) with the nearest pair.

    The singularity measures are computed when first read (`singular`): a verdict reads them only
    where a bound from the last measured state does not already show them clear of their margins."""

    __slots__ = ("q", "joint_slack", "clearance", "pair", "_singular", "_measure")

    def __init__(self, q: np.ndarray, joint_slack: np.ndarray, singular: dict | None = None,
                 clearance: float = math.inf, pair: object = None, *, measure=None) -> None:
        self.q, self.joint_slack, self.clearance = q, joint_slack, clearance
        self.pair = pair  # olp.sim.world.Pair of the tightest collision slack
        self._singular, self._measure = singular, measure

    @property
    def singular(self) -> dict | None:
        if self._singular is None and self._measure is not None:
            self._singular, self._measure = self._measure(self.q), None
        return self._singular

    @property
    def asks_singular(self) -> bool:
        return self._singular is not None or self._measure is not None

    def __setattr__(self, name, value) -> None:
        if hasattr(self, "_measure") and name not in ("_singular", "_measure"):
            raise AttributeError(f"an Assessment is not changed ({name})")
        object.__setattr__(self, name, value)


@dataclass(frozen=True)
class Verdict:
    code: str  # "limit", "singularity", "collision"
    text: str


class MotionGuard:
    """Checks for one robot. `world` (olp.sim.World) enables collision checks; `tool` names the
    tool on the flange (for the TCP zone)."""

    def __init__(self, robot, world=None, options: GuardOptions | None = None) -> None:
        self.robot = robot
        self.world = world
        self.options = options or GuardOptions()
        self.tool = "tool0"
        self.partners: frozenset = frozenset()  # bodies the TCP zone applies to (olp.sim.partners)
        self.check_collisions = world is not None
        self._singular_ref = None  # (q, measures) last measured
        self._centre_rate = None  # m per rad of each axis: how fast the wrist centre may move
        self.collisions = Clearance(self)  # the collision slack (olp.controller.clearance)
        self._ext: tuple | None = None  # (world, external axis values SI) where its mechanisms stand
        names = robot.axis_names
        sign = np.asarray(robot.controller.axis_sign, dtype=float)
        # URDF lower limit = controller "-" end unless the axis sign flips it
        self._lower_label = [f"{n} {'-' if s > 0 else '+'}" for n, s in zip(names, sign)]
        self._upper_label = [f"{n} {'+' if s > 0 else '-'}" for n, s in zip(names, sign)]
        self._singular_text = {
            "wrist": f"Singularity {names[4]} (wrist)" if len(names) > 4 else "Singularity (wrist)",
            "shoulder": f"Singularity {names[0]} (overhead)",
            "elbow": f"Singularity {names[2]} (arm stretched)" if len(names) > 2 else "Singularity (elbow)",
        }

    def place_external(self, ext) -> None:
        """Put the world's mechanisms at the robot's external axis values `ext` (SI: a
        positioner with its parts, the robot on its track) for the checks that follow. The pair
        bounds follow the arm's joints only: when the mechanisms move they start again."""
        ext = np.asarray(ext, dtype=float)
        if self._ext is not None and self._ext[0] is self.world and np.array_equal(ext, self._ext[1]):
            return
        self._ext = (self.world, ext)
        if self.world is not None and len(ext):
            self.world.set_joints(np.concatenate([np.asarray(self.world.q, dtype=float)[:self.robot.dof], ext]))
            self.collisions.forget()

    def assess_external(self, q, ext) -> Assessment:
        """`assess(q)` with the mechanisms at `ext`."""
        self.place_external(ext)
        return self.assess(q)

    def assess(self, q, *, singular: bool = False) -> Assessment:
        q = np.asarray(q, dtype=float)
        margin = self.options.joint_margin
        slack = np.minimum(q - (self.robot.lower + margin), (self.robot.upper - margin) - q)
        clearance, pair = math.inf, None
        if self.check_collisions:
            clearance, pair = self.collisions.slack(q)
        return Assessment(q, slack, None, clearance, pair, measure=self._measures if singular else None)

    def verdict(self, before: Assessment, after: Assessment) -> Verdict | None:
        """None if moving from `before` to `after` goes no deeper into any margin."""
        deeper = (after.joint_slack < 0.0) & (after.joint_slack < before.joint_slack - EPS_JOINT)
        if np.any(deeper):
            i = int(np.argmax(deeper))
            at_lower = after.q[i] - self.robot.lower[i] < self.robot.upper[i] - after.q[i]
            return self.limit_verdict(i, upper=not at_lower)
        if after.asks_singular and before.asks_singular:
            o = self.options
            for kind, tol in (("wrist", o.wrist), ("shoulder", o.shoulder), ("elbow", o.elbow)):
                if after._singular is None and self._singular_floor(kind, after.q) >= tol:
                    continue  # clear of this margin for certain: not measured
                now, was = after.singular[kind], before.singular[kind]
                if now < tol and now <= was + EPS_SINGULAR:
                    return Verdict("singularity", self._singular_text[kind])
        if after.clearance < 0.0 and after.clearance < before.clearance - EPS_CLEAR:
            return Verdict("collision", f"Collision ahead: {pair_text(after.pair)}")
        return None

    def limit_verdict(self, axis: int, *, upper: bool) -> Verdict:
        """The stop at axis `axis`'s upper (or lower) software limit switch, in the controller's
        words (the sign flips with the axis direction)."""
        label = self._upper_label[axis] if upper else self._lower_label[axis]
        return Verdict("limit", f"Software limit switch {label}")

    def _measures(self, q: np.ndarray) -> dict:
        """The singularity measures of q (`olp.robot.batch.singularity_measures`); kept as the
        reference the bounds of `_singular_floor` start from."""
        measures = {k: float(v[0]) for k, v in singularity_measures(self.robot, q[None]).items()}
        self._singular_ref = (q, measures)
        return measures

    def _singular_floor(self, kind: str, q: np.ndarray) -> float:
        """A lower bound on singularity measure `kind` at q from the last measured state (-inf if
        none). The wrist angle depends on axis 5 alone and the OPW elbow measure on axis 3 alone,
        each turning at most as fast as its axis; the shoulder measure, the wrist centre's distance
        from axis 1, changes at most as fast as the wrist centre moves (`olp.sim.bounds`)."""
        ref = self._singular_ref
        if ref is None:
            return -math.inf
        q0, measures = ref
        if kind == "wrist":
            return measures[kind] - abs(q[4] - q0[4]) if self.robot.dof >= 6 else -math.inf
        if kind == "elbow":
            return measures[kind] - abs(q[2] - q0[2]) if self.robot.opw is not None else -math.inf
        if self._centre_rate is None:
            bounds = arm_bounds(self.robot)
            if self.robot.opw is not None:
                centre, segment = bounds.flange_to_base(self.robot.opw.wrist_in_flange[None, :]), self.robot.dof
            else:  # as singularity_measures: the origin of joint 5 (or the flange) stands in
                segment = min(self.robot.dof, 4) if self.robot.dof >= 5 else self.robot.dof
                centre = bounds.origins[4][None, :] if self.robot.dof >= 5 else bounds.flange[None, :3, 3]
            self._centre_rate = bounds.coefficients(centre, segment)
        return measures[kind] - float(np.abs(q - q0) @ self._centre_rate)

    def singularity_text(self, q) -> str:
        """The message for the singularity nearest q (relative to its threshold)."""
        o = self.options
        measures = singularity_measures(self.robot, np.asarray(q, dtype=float)[None])
        ratios = {k: float(measures[k][0]) / tol for k, tol in
                  (("wrist", o.wrist), ("shoulder", o.shoulder), ("elbow", o.elbow))}
        return self._singular_text[min(ratios, key=ratios.get)]

    def prepare(self) -> None:
        """Cut the tool's process zone out and bound the pairs' motion now (once per world), not
        in the first motion step."""
        self.collisions.prepare()
