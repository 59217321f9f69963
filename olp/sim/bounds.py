"""How far a point of a moving body can travel while the joints move: at most sum_i |dq_i| * r_i.

`r_i` bounds the distance from joint i's axis to any point of the body, over every position of the
joints between them: the exact distance for the joint that carries the body, and for joints further
in, the distance from joint i's axis to joint i+1 plus the lengths of the links between them plus
the body's radius about its own joint. Computed once from the collision geometry, at q = 0 (the
quantities used do not depend on q). Relative to a body moved by joints 1..a, only joints a+1..
count. Prismatic joints move every point by |dq_i|.

Against a fixed body there is a second, often much tighter bound per sample interval: a ball
around the body moves by |delta centre| + angle * radius between the samples (exact FK of its
frame at both; the ball is centred on the body, not on the joint, so that turning moves its rim
least), and along the joint-linear path between them a point's speed differs from its mean by at
most (sum_i |dq_i|)^2 * max r_i (the second derivatives of a point's position are bounded by its
distances from the axes). The smaller of the two bounds counts, interval by interval.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from olp.robot.batch import segment_frames
from olp.sim.shapes import mesh_arrays


class ArmBounds:
    """Motion bounds for the bodies moved by one robot's chain (coordinates: robot base, q = 0)."""

    def __init__(self, robot):
        self.robot = robot
        chain = robot.chain
        transform = np.eye(4)
        origins, axes = [], []
        for joint, fixed in zip(chain.joints, chain.fixed):
            transform = transform @ fixed
            origins.append(transform[:3, 3].copy())
            axes.append(transform[:3, :3] @ joint.axis / np.linalg.norm(joint.axis))
        self.flange = transform @ chain.end
        self.origins, self.axes = np.array(origins), np.array(axes)
        self.prismatic = np.array([j.type == "prismatic" for j in chain.joints])
        travel = np.where(self.prismatic, np.maximum(np.abs(robot.lower), np.abs(robot.upper)), 0.0)
        # |o_{j+1} - o_j| and the distance of o_{j+1} from axis j: constant for revolute joints
        steps = np.linalg.norm(np.diff(self.origins, axis=0), axis=1) + travel[:-1]
        self.lengths = steps
        self.offsets = np.array([_axis_distance(self.origins[j + 1], self.origins[j], self.axes[j])
                                 for j in range(len(steps))]) + travel[:-1]
        self._travel = travel
        self._links: dict = {}  # (link, segment) -> `link_bounds`

    def flange_to_base(self, points: np.ndarray) -> np.ndarray:
        """Points given in the flange frame, in the base frame at q = 0."""
        return _transform(self.flange, points)

    def coefficients(self, points: np.ndarray, segment: int) -> np.ndarray:
        """r_i (dof,) for a body moved by joints 1..segment with `points` (k, 3) at q = 0."""
        r = np.zeros(self.robot.dof)
        if segment == 0 or len(points) == 0:
            return r
        s = segment - 1  # 0-based index of the joint that carries the body
        radius = float(np.max(np.linalg.norm(points - self.origins[s], axis=1))) + self._travel[s]
        r[s] = 1.0 if self.prismatic[s] else float(
            np.max(_axis_distance(points, self.origins[s], self.axes[s])))
        for i in range(s):
            r[i] = 1.0 if self.prismatic[i] else self.offsets[i] + self.lengths[i + 1:s].sum() + radius
        return r

    def link_points(self) -> dict[str, np.ndarray]:
        """Collision-geometry vertices of every URDF link at q = 0, in the robot base frame."""
        return _link_points(self.robot)

    def link_bounds(self, link: str, segment: int) -> tuple[np.ndarray, np.ndarray, float]:
        """(`coefficients`, and `local_sphere` in its joint's frame) of a URDF link; kept."""
        key = (link, segment)
        if key not in self._links:
            points = self.link_points()[link]
            rotations, origins = segment_frames(self.robot.chain, np.zeros((1, self.robot.dof)))
            s = max(segment - 1, 0)
            self._links[key] = (self.coefficients(points, segment),
                                *local_sphere(rotations[0, s], origins[0, s], points))
        return self._links[key]


@lru_cache(maxsize=16)
def arm_bounds(robot) -> ArmBounds:
    """The ArmBounds of a robot, kept: robots do not change."""
    return ArmBounds(robot)


def pair_rates(world, pair) -> np.ndarray:
    """r_i (dof,) of a checked pair of an `olp.sim.world.World`: how fast each axis can bring
    pair.a (a robot link, or a tool or gripped part on the flange) towards pair.b; joints that
    move both do not move them apart."""
    bounds = arm_bounds(world.robot)
    a = pair.a
    if a.kind == "robot":
        r = bounds.link_bounds(a.link, a.segment)[0].copy()
    else:  # a tool or a gripped part, on the flange
        points = world.body_vertices(a)
        if a.body in world.gripped:
            points = world.gripped[a.body].transform_points(points)
        r = bounds.coefficients(bounds.flange_to_base(points), a.segment).copy()
    r[: pair.b.segment] = 0.0
    return r


@lru_cache(maxsize=16)
def _link_points(robot) -> dict[str, np.ndarray]:
    urdf = robot.urdf
    frames = {urdf.root: np.eye(4)}
    pending = list(urdf.joints.values())
    while pending:
        rest = []
        for joint in pending:
            if joint.parent in frames:
                frames[joint.child] = frames[joint.parent] @ joint.origin
            else:
                rest.append(joint)
        if len(rest) == len(pending):
            break  # links not connected to the root: nothing moves them
        pending = rest
    out = {}
    for name, link in urdf.links.items():
        clouds = [_transform(frames.get(name, np.eye(4)) @ g.origin, _geometry_points(g))
                  for g in link.collisions]
        out[name] = np.vstack(clouds) if clouds else np.zeros((0, 3))
    return out


def _axis_distance(points, origin, axis) -> np.ndarray:
    d = np.asarray(points, dtype=float) - origin
    return np.linalg.norm(d - np.outer(d @ axis, axis) if d.ndim == 2 else d - (d @ axis) * axis, axis=-1)


def _transform(matrix: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def _geometry_points(geometry) -> np.ndarray:
    if geometry.kind == "mesh":
        return mesh_arrays(geometry.filename)[0] * np.asarray(geometry.scale)
    if geometry.kind == "box":
        half = np.asarray(geometry.size) / 2.0
        return np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
    if geometry.kind == "cylinder":
        radius, length = geometry.size
        return np.array([[x * radius, y * radius, z * length / 2]
                         for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    radius = geometry.size[0]
    return np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * radius


def local_sphere(rotation: np.ndarray, origin: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, float]:
    """(centre in the frame, radius) of a ball around `points` (given in the frame's parent):
    centred on their box, so that turning the frame moves the ball's rim as little as it can."""
    local = (points - origin) @ rotation
    centre = 0.5 * (local.min(axis=0) + local.max(axis=0))
    return centre, float(np.max(np.linalg.norm(local - centre, axis=1)))


def rigid_steps(rotations: np.ndarray, origins: np.ndarray, radius: float, centre=None,
                angles: np.ndarray | None = None) -> np.ndarray:
    """How far any point within `radius` of `centre` (in the frame; default its origin) moves
    between consecutive samples of the frame: |delta centre| + rotation angle * radius (N - 1,).
    `angles`: `turn_angles(rotations)` if already known."""
    if centre is not None:
        origins = origins + np.einsum("nij,j->ni", rotations, np.asarray(centre, dtype=float))
    moved = np.linalg.norm(np.diff(origins, axis=0), axis=1)
    return moved + (turn_angles(rotations) if angles is None else angles) * radius


def turn_angles(rotations: np.ndarray) -> np.ndarray:
    """The angle (rad) a frame turns by between consecutive samples (N - 1,)."""
    change = np.linalg.norm((rotations[1:] - rotations[:-1]).reshape(len(rotations) - 1, 9), axis=1)
    return 2.0 * np.arcsin(np.minimum(1.0, change / (2.0 * np.sqrt(2.0))))
