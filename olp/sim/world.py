"""A PyBullet world of a cell: robots, tools on the flange, parts and fixtures.

One DIRECT client per World (close() it, or use it as a context manager). One robot is active (the
program's): it moves with `set_joints`, its tools follow the flange, and a gripped part follows the
flange with the relative pose it had when gripped, until it is released where it is. Other robots
stand at their home position as obstacles.

Checked pairs: everything that moves against everything else, except the cell's allowed pairs,
members of one rigid segment (a tool and the flange link, a gripped part and its tool), adjacent
links, link pairs that can never come near within the joint limits, and pairs of the arm and its
tools already touching at the home position (overlaps built into the models; listed in `notes`).
A concave robot collision mesh is checked as its convex pieces (olp.sim.self_collision).
Distances are exact for the collision geometry of `olp.sim.shapes`: the 1 mm margin PyBullet puts around every shape is taken off again.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from olp.cell.model import FLANGE, Cell, colour_rgba
from olp.errors import OlpError
from olp.geometry import Pose
from olp.meshfiles import MeshError
from olp.sim.bullet import collision_shape, give_back_client, hulls_file, pb_pose, take_client, visual_shape
from olp.sim.quiet import import_pybullet, native_output_silenced
from olp.sim.self_collision import collision_urdf, never_near_pairs
from olp.sim.shapes import Piece, shape_pieces, visual_mesh

MARGIN = 0.001  # m: PyBullet's collision margin, set on every shape and corrected for
HOME_TOUCH = 1e-4  # m: arm/tool pairs nearer than this at home are built-in overlaps
ALL_LINKS = -2  # PyBullet's "every link of the body"


@dataclass(frozen=True)
class Member:
    """Something that can collide: a robot link, a tool, a part or a fixture."""

    body: str  # the cell's name of the robot, tool, part or fixture
    link: str | None  # robot link name; None for the other bodies
    kind: str  # "robot", "tool", "part", "fixture"
    uid: int  # PyBullet body id
    index: int  # PyBullet link index (-1 = base), ALL_LINKS for tools, parts and fixtures
    segment: int  # 0 = fixed in the world; k = moved by the active robot's joints 1..k
    concave: bool = False  # has triangle-mesh pieces (queries get dearer with distance)

    @property
    def label(self) -> str:
        return f"{self.body}/{self.link}" if self.link else self.body


@dataclass(frozen=True)
class Pair:
    a: Member  # the one further out along the arm (a.segment > b.segment)
    b: Member
    category: str  # robot-self, robot-cell, tool-robot, tool-part, tool-cell, part-robot, part-cell

    @property
    def bodies(self) -> tuple[str, str]:
        return (self.a.body, self.b.body)

    @property
    def links(self) -> tuple[str | None, str | None]:
        return (self.a.link, self.b.link)

    @property
    def key(self) -> frozenset:
        return frozenset(((self.a.body, self.a.link), (self.b.body, self.b.link)))


@dataclass(frozen=True)
class Proximity:
    """Closest points of a pair: distance in m (negative: penetration depth), points in world."""

    pair: Pair
    distance: float
    point_a: np.ndarray = field(repr=False)
    point_b: np.ndarray = field(repr=False)


class World:
    def __init__(self, cell: Cell, robot: str | None = None, tools=None, *, visuals: bool = False):
        """`robot`: the active robot (default: the cell's only one). `tools`: names of the tools on
        its flange (default: every tool of the cell that has a shape). `visuals`: load what
        pictures need (slower)."""
        from olp.robot.library import load_robot

        self.cell = cell
        self.p = import_pybullet()
        self.visuals = visuals
        self.client = take_client(self.p, visuals)
        self.notes: list[str] = []
        self.members: list[Member] = []
        self.gripped: dict[str, Pose] = {}  # part -> its pose in the flange frame
        self.part_poses: dict[str, Pose] = {}
        self._pairs: dict = {}
        self._home_overlaps: frozenset = frozenset()
        self._never_near: frozenset = frozenset()  # {link, link} of the active robot, never near
        self._tcp_offsets: dict = {}
        self._pieces: dict[str, list[Piece]] = {}
        self._boxes: dict = {}  # (uid, index, 0) of fixed members, ("pieces", uid, 0) -> axis-aligned box (lo, hi)
        self._moving_boxes: dict = {}  # (uid, index, segment > 0) -> the same where the arm is now
        self._spheres: dict = {}  # uid of a tool's or part's body -> ball (centre in its frame, radius)
        self._zone_free: dict = {}  # (tool, radius) -> bodies of the tool without its process zone
        self._body_pieces: dict[int, list[Piece]] = {}  # uid -> pieces of a tool, part or fixture
        self._zone_pairs: dict = {}  # (id of a pair, radius) -> (the pair, without_process_zone's)
        self.memo: dict = {}  # what checks derive from this World's geometry alone (olp.sim.sweep)
        self._uids: dict[str, int] = {}  # body -> its PyBullet id (the first member's), for `uid`
        self._uids_of = -1  # how many members `_uids` was made from
        try:
            self.placement = cell.robot(robot)
            self.robot = load_robot(self.placement.model)
            self.robot_bodies: dict[str, int] = {}
            self.chains: dict[str, list[int]] = {}  # robot or mechanism -> PyBullet joints of its chain
            for placement in cell.robots:
                self._load_robot(placement, load_robot(placement.model), placement is self.placement)
            for mechanism in cell.mechanisms:  # tracks, positioners: moved by olp.sim.external
                self._load_robot(mechanism, load_robot(mechanism.model), False)
            if tools is None:
                tools = [t.name for t in cell.tools]
            self.tools = [cell.tool(n) for n in tools if n != FLANGE and cell.tool(n).shape is not None]
            for tool in self.tools:
                self._add_body(tool.name, "tool", tool.shape, tool.colour, Pose(), self.robot.dof)
            for part in cell.parts:
                self.part_poses[part.name] = cell.part_pose(part.name)
                self._add_body(part.name, part.kind, part.shape, part.colour,
                               self.part_poses[part.name], 0)
            self._initial_poses = dict(self.part_poses)
            self.set_joints(self.robot.home)
            self._home_overlaps = self._touching_at_home()
        except BaseException:
            self.close()
            raise

    # -- life cycle ------------------------------------------------------------------------------

    def close(self) -> None:
        client, self.client = getattr(self, "client", None), None
        if client is not None:
            give_back_client(self.p, client, getattr(self, "visuals", True))

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:  # a forgotten close() must not leak a physics server
        try:
            self.close()
        except Exception:
            pass

    # -- building --------------------------------------------------------------------------------

    def _load_robot(self, placement, robot, active: bool) -> None:
        p, c = self.p, self.client
        flags = p.URDF_USE_SELF_COLLISION | p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT
        if not self.visuals:
            flags |= p.URDF_IGNORE_VISUAL_SHAPES
        base = placement.base
        if getattr(placement, "on", None):  # a robot on a track: on the carriage at the track's home
            base = Pose.from_matrix(self.cell.kinematics().robot_base(placement.name))
        position, orientation = pb_pose(base)
        with native_output_silenced():
            uid = p.loadURDF(collision_urdf(robot), position, orientation, useFixedBase=True, flags=flags,
                             physicsClientId=c)
        links = {robot.urdf.root: -1}
        joints = {}
        for i in range(p.getNumJoints(uid, physicsClientId=c)):
            info = p.getJointInfo(uid, i, physicsClientId=c)
            joints[info[1].decode()] = i
            links[info[12].decode()] = i
        segments = link_segments(robot) if active else {}
        for name, index in links.items():
            p.changeDynamics(uid, index, collisionMargin=MARGIN, physicsClientId=c)
            if robot.urdf.links[name].collisions:
                self.members.append(Member(placement.name, name, "robot", uid, index, segments.get(name, 0)))
        for joint in robot.urdf.joints.values():  # PyBullet's own contact filter, same rule
            p.setCollisionFilterPair(uid, uid, links[joint.parent], links[joint.child], 0, physicsClientId=c)
        chain = [joints[j.name] for j in robot.chain.joints]
        self.robot_bodies[placement.name] = uid
        self.chains[placement.name] = chain
        if active:
            self.robot_uid, self.joint_indices = uid, chain
            self.flange_index = links[robot.chain.flange]
            self.link_indices = links
            self._never_near = never_near_pairs(p, c, uid, robot, links, chain, segments, MARGIN)
        else:
            for index, value in zip(chain, robot.home):
                p.resetJointState(uid, index, float(value), physicsClientId=c)

    def _add_body(self, name: str, kind: str, shape, colour: str, pose: Pose, segment: int) -> None:
        p, c = self.p, self.client
        mesh_file = self.cell.mesh_path(shape) if hasattr(shape, "file") else None
        moving = kind != "fixture"
        try:
            pieces, concave = shape_pieces(shape, mesh_file, moving=moving)
        except MeshError as err:  # a cell made in Python (load_cell has checked its meshes)
            raise OlpError(f"mesh of {kind} {name!r} {err}", file=mesh_file) from None
        if concave:
            how = (f"as {len(pieces)} convex pieces in all (convex decomposition)" if moving
                   else "as exact triangle meshes")
            self.notes.append(f"{kind} {name!r}: {concave} non-convex solid(s) checked {how}")
        shapes = self._collision_shapes(name, pieces)
        self._pieces[name] = pieces
        visual = -1
        if self.visuals:
            visual = visual_shape(p, c, *visual_mesh(shape, mesh_file), colour_rgba(colour))
        uid = self._multibody(shapes, visual, pb_pose(pose))
        self._body_pieces[uid] = pieces
        self.members.append(Member(name, None, kind, uid, ALL_LINKS, segment, concave=not moving and concave > 0))

    def _multibody(self, shapes: list[int], visual: int, pose) -> int:
        """A static body of collision shapes (the first as its base, the others as fixed links)
        at `pose` (PyBullet's position, quaternion)."""
        p, c = self.p, self.client
        rest = shapes[1:]
        n = len(rest)
        uid = p.createMultiBody(
            0.0, shapes[0], visual, *pose,
            linkMasses=[0.0] * n, linkCollisionShapeIndices=rest, linkVisualShapeIndices=[-1] * n,
            linkPositions=[(0, 0, 0)] * n, linkOrientations=[(0, 0, 0, 1)] * n,
            linkInertialFramePositions=[(0, 0, 0)] * n, linkInertialFrameOrientations=[(0, 0, 0, 1)] * n,
            linkParentIndices=[0] * n, linkJointTypes=[p.JOINT_FIXED] * n, linkJointAxis=[(0, 0, 1)] * n,
            physicsClientId=c,
        )
        for index in range(-1, n):
            p.changeDynamics(uid, index, collisionMargin=MARGIN, physicsClientId=c)
        return uid

    def _collision_shapes(self, name: str, pieces: list[Piece]) -> list[int]:
        """One compound of every convex piece (Bullet culls its children in C++; separate links
        would cost a query per pair of pieces), then one shape per concave piece."""
        p, c = self.p, self.client
        convex = [piece for piece in pieces if piece.convex]
        shapes = []
        if len(convex) == 1:
            shapes.append(collision_shape(p, c, convex[0]))
        elif convex:
            path = hulls_file([piece.vertices for piece in convex])
            with native_output_silenced():  # the OBJ reader may print
                shapes.append(p.createCollisionShape(p.GEOM_MESH, fileName=path, physicsClientId=c))
        shapes += [collision_shape(p, c, piece) for piece in pieces if not piece.convex]
        return shapes

    # -- state -----------------------------------------------------------------------------------

    def set_joints(self, q) -> None:
        """Move the active robot (rad); its tools and gripped parts follow. Values beyond the arm's
        axes are its external axes' (a track, a positioner: olp.sim.external.set_external)."""
        p, c = self.p, self.client
        self.q = np.array(q, dtype=float)
        if len(self.q) > self.robot.dof and self.cell.mechanisms:
            from olp.sim.external import set_external

            self.q, ext = self.q[:self.robot.dof], self.q[self.robot.dof:]
            set_external(self, ext)
            return
        self._move_arm()
        for tool in self.tools:
            p.resetBasePositionAndOrientation(self.uid(tool.name), *self._flange, physicsClientId=c)
        for uids in self._zone_free.values():
            for uid in uids or ():
                p.resetBasePositionAndOrientation(uid, *self._flange, physicsClientId=c)
        for name, relative in self.gripped.items():
            pose = p.multiplyTransforms(*self._flange, *pb_pose(relative))
            p.resetBasePositionAndOrientation(self.uid(name), *pose, physicsClientId=c)

    def _move_arm(self) -> None:
        """The robot's links to self.q, and the flange pose; moving members' boxes forgotten."""
        p, c = self.p, self.client
        p.resetJointStatesMultiDof(self.robot_uid, self.joint_indices, [[v] for v in self.q.tolist()],
                                   physicsClientId=c)
        state = p.getLinkState(self.robot_uid, self.flange_index, computeForwardKinematics=1,
                               physicsClientId=c)
        self._flange = (state[4], state[5])
        if self._moving_boxes:  # moving ones change
            self._moving_boxes = {}

    def set_joints_for(self, q, member: Member) -> None:
        """`set_joints` for measuring `member` alone (a moving member: a robot link, a tool or a
        gripped part): the robot's links and the member's own body are moved, the other bodies on
        the flange are left where they were until the next `set_joints` (a contact's deepest
        moment is searched pair by pair, hundreds of states each)."""
        if member.segment == 0 or member.kind not in ("robot", "tool", "part") or (
                len(q) > self.robot.dof and self.cell.mechanisms):
            self.set_joints(q)
            return
        p, c = self.p, self.client
        self.q = np.array(q, dtype=float)
        self._move_arm()
        if member.kind == "tool":  # the tool's body or one of its bodies without the process zone
            p.resetBasePositionAndOrientation(member.uid, *self._flange, physicsClientId=c)
        elif member.kind == "part":
            pose = p.multiplyTransforms(*self._flange, *pb_pose(self.gripped[member.body]))
            p.resetBasePositionAndOrientation(member.uid, *pose, physicsClientId=c)

    def set_state(self, q, gripped: dict | None = None) -> None:
        """Joints q and, if given, which parts are gripped (part -> its pose in the flange frame);
        parts no longer gripped stay where they are."""
        if gripped is not None:
            for part in [p for p in self.gripped if p not in gripped]:
                self.release(part)
            for part, relative in gripped.items():
                self.gripped[part] = relative
                self._forget_boxes(part)
        self.set_joints(q)

    def flange_pose(self) -> Pose:
        """tool0 of the active robot in world."""
        position, (x, y, z, w) = self._flange
        return Pose(position, (w, x, y, z))

    def tcp_position(self, tool: str) -> tuple[float, float, float]:
        """The TCP of `tool` in world; fast (no Pose objects)."""
        if tool not in self._tcp_offsets:
            self._tcp_offsets[tool] = pb_pose(self.cell.tool(tool).tcp)
        return self.p.multiplyTransforms(*self._flange, *self._tcp_offsets[tool])[0]

    def grip(self, part: str) -> None:
        """Attach `part` to the flange where it is now (set the grip position first)."""
        if part not in self.part_poses:
            raise KeyError(f"cell {self.cell.name!r} has no part {part!r}")
        if part not in self.gripped:
            self.gripped[part] = _relative(self._flange, self.part_poses[part])
            self._forget_boxes(part)

    def release(self, part: str) -> None:
        """Leave a gripped part where it is now."""
        relative = self.gripped.pop(part, None)
        if relative is not None:
            self._forget_boxes(part)
            self.part_poses[part] = _composed(self._flange, relative)
            self.p.resetBasePositionAndOrientation(self.uid(part), *pb_pose(self.part_poses[part]),
                                                   physicsClientId=self.client)

    def reset(self) -> None:
        """Every part back where the cell puts it, none gripped (a part gripped until now is moved
        back too: its body went with the flange, though its pose in `part_poses` stayed)."""
        gripped = list(self.gripped)
        for name in gripped:
            self._forget_boxes(name)
        self.gripped.clear()
        for name, pose in self._initial_poses.items():
            if self.part_poses[name] is not pose or name in gripped:
                self._forget_boxes(name)
                self.part_poses[name] = pose
                self.p.resetBasePositionAndOrientation(self.uid(name), *pb_pose(pose), physicsClientId=self.client)

    def part_pose(self, part: str) -> Pose:
        if part in self.gripped:
            return self.flange_pose() @ self.gripped[part]
        return self.part_poses[part]

    def uid(self, body: str) -> int:
        if body in self.robot_bodies:
            return self.robot_bodies[body]
        if len(self.members) != self._uids_of:  # (looked up for every state a check sets: kept)
            self._uids = {}
            for m in self.members:
                self._uids.setdefault(m.body, m.uid)
            self._uids_of = len(self.members)
        found = self._uids.get(body)
        return found if found is not None else next(m.uid for m in self.members if m.body == body)

    def zone_free(self, pair: Pair, radius: float, partners=frozenset()) -> list[Pair]:
        """The pairs to measure for `pair`: a tool against one of its process partners (body
        names, `olp.sim.partners`) without its process zone (`without_process_zone`); every other
        pair as it is, the whole tool included."""
        if pair.a.kind == "tool" and pair.b.body in partners:
            return self.without_process_zone(pair, radius)
        return [pair]

    def without_process_zone(self, pair: Pair, radius: float) -> list[Pair]:
        """`pair` with its tool (pair.a) measured without its process zone: what is within
        `radius` of the TCP (olp.sim.zone); [pair] if no part of the tool is there. What is left
        of the tool comes as two bodies, one pair each: the pieces near the TCP, which work close
        to the part, and the rest, so that the rest's turning does not bound the near pieces'
        steps (olp.sim.bounds)."""
        known = self._zone_pairs.get((id(pair), radius))
        if known is not None and known[0] is pair:
            return known[1]
        tool = pair.a.body
        key = (tool, radius)
        if key not in self._zone_free:
            self._zone_free[key] = self._zone_free_bodies(tool, radius)
        uids = self._zone_free[key]
        out = [pair] if uids is None else [replace(pair, a=replace(pair.a, uid=uid)) for uid in uids]
        self._zone_pairs[(id(pair), radius)] = (pair, out)  # (the pair kept: its id stays its own)
        return out

    def _zone_free_bodies(self, tool: str, radius: float) -> list[int] | None:
        """None if no piece reaches into the zone; no bodies if nothing is left outside it."""
        from olp.sim.zone import near_and_far, without_zone

        tcp = self.cell.tool(tool).tcp.position
        pieces, cut = without_zone(self._pieces[tool], tcp, radius)
        if not cut:
            return None
        uids = []
        for group in near_and_far(pieces, tcp) if pieces else []:
            uid = self._multibody(self._collision_shapes(tool, group), -1, self._flange)
            self._body_pieces[uid] = group
            uids.append(uid)
        return uids

    def body_vertices(self, m: Member) -> np.ndarray:
        """The collision vertices of a tool's, part's or fixture's body in its own frame."""
        return np.vstack([piece.vertices for piece in self._body_pieces[m.uid]])

    # -- bounding boxes --------------------------------------------------------------------------

    def box(self, m: Member) -> tuple[tuple, tuple]:
        """An axis-aligned box (lo, hi) around a member where it is now: PyBullet's for robot links,
        one around the bounding sphere for a tool or gripped part, around every piece for fixed
        bodies."""
        key = (m.uid, m.index, m.segment)
        kept = self._moving_boxes if m.segment > 0 else self._boxes
        box = kept.get(key)
        if box is None:
            p, c = self.p, self.client
            if m.kind == "robot":
                box = p.getAABB(m.uid, m.index, physicsClientId=c)
            elif m.segment > 0:
                centre, radius = self.flange_sphere(m)
                x, y, z = p.multiplyTransforms(*self._flange, tuple(centre), (0, 0, 0, 1))[0]
                box = ((x - radius, y - radius, z - radius), (x + radius, y + radius, z + radius))
            else:
                boxes = [p.getAABB(m.uid, i, physicsClientId=c)
                         for i in range(-1, p.getNumJoints(m.uid, physicsClientId=c))]
                box = (tuple(np.min([b[0] for b in boxes], axis=0).tolist()),
                       tuple(np.max([b[1] for b in boxes], axis=0).tolist()))  # compound: all pieces
            kept[key] = box
        return box

    def flange_sphere(self, m: Member) -> tuple[np.ndarray, float]:
        """A ball around a tool's body or a gripped part (with PyBullet's margin): its centre in
        the flange frame, its radius."""
        if m.uid not in self._spheres:
            points = self.body_vertices(m)
            centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
            self._spheres[m.uid] = (centre, float(np.max(np.linalg.norm(points - centre, axis=1))) + MARGIN)
        centre, radius = self._spheres[m.uid]
        if m.kind != "tool":  # a gripped part: its frame is where it was gripped
            centre = self.gripped[m.body].transform_points(centre[None, :])[0]
        return centre, radius

    def box_gap(self, pair: Pair) -> float:
        """A lower bound on the pair's distance: the gap between their boxes (0 if they overlap);
        against a fixed body of several pieces, the smallest gap to a piece's box."""
        (ax, ay, az), (bx, by, bz) = self.box(pair.a)
        pieces = self._piece_boxes(pair.b) if pair.b.segment == 0 and pair.b.index == ALL_LINKS else None
        if pieces is not None:
            lo, hi = pieces
            gap = np.maximum(np.maximum(lo - (bx, by, bz), (ax, ay, az) - hi), 0.0)
            return float(np.sqrt(np.min(np.einsum("ij,ij->i", gap, gap))))
        (cx, cy, cz), (dx, dy, dz) = self.box(pair.b)
        gx = max(cx - bx, ax - dx, 0.0)
        gy = max(cy - by, ay - dy, 0.0)
        gz = max(cz - bz, az - dz, 0.0)
        return (gx * gx + gy * gy + gz * gz) ** 0.5

    def _forget_boxes(self, body: str) -> None:
        uid = self.uid(body)
        self._boxes = {k: v for k, v in self._boxes.items() if k[1 if k[0] == "pieces" else 0] != uid}
        self._moving_boxes = {k: v for k, v in self._moving_boxes.items() if k[0] != uid}

    def _piece_boxes(self, m: Member):
        """Boxes (lo (k, 3), hi (k, 3)) of the pieces of a fixed body; None for a single piece."""
        key = ("pieces", m.uid, 0)
        if key not in self._boxes:
            pieces = self._pieces.get(m.body, ())
            boxes = None
            if len(pieces) > 1:
                pose = self.part_poses[m.body]
                world = [pose.transform_points(piece.vertices) for piece in pieces]
                boxes = (np.array([v.min(axis=0) for v in world]) - MARGIN,
                         np.array([v.max(axis=0) for v in world]) + MARGIN)
            self._boxes[key] = boxes
        return self._boxes[key]

    # -- pairs and distances ---------------------------------------------------------------------

    def pairs(self, allowed=frozenset()) -> list[Pair]:
        """The pairs to check with the parts gripped now; `allowed`: extra {a, b} body-name sets."""
        allowed = frozenset(frozenset(x) for x in allowed)
        key = (frozenset(self.gripped), allowed)
        if key not in self._pairs:
            self._pairs[key] = [pr for pr in self._moving_pairs()
                                if not self._excluded(pr, allowed) and pr.key not in self._home_overlaps]
        return self._pairs[key]

    def _moving_pairs(self):
        members = [self._current(m) for m in self.members]
        for i, a in enumerate(members):
            for b in members[i + 1:]:
                if a.segment == b.segment:
                    continue  # both fixed, or rigidly joined: their distance never changes
                hi, lo = (a, b) if a.segment > b.segment else (b, a)
                yield Pair(hi, lo, self._category(hi, lo))

    def _current(self, m: Member) -> Member:
        if m.kind == "part" and m.body in self.gripped:
            return Member(m.body, m.link, m.kind, m.uid, m.index, self.robot.dof, m.concave)
        return m

    def _category(self, hi: Member, lo: Member) -> str:
        arm = lo.kind == "robot" and lo.body == self.placement.name
        if hi.kind == "robot":
            return "robot-self" if arm else "robot-cell"
        if hi.kind == "tool":
            return "tool-robot" if arm else ("tool-part" if lo.kind == "part" else "tool-cell")
        return "part-robot" if arm else "part-cell"

    def _excluded(self, pair: Pair, allowed: frozenset) -> bool:
        a, b = pair.a, pair.b
        if a.kind == b.kind == "robot" and a.body == b.body and (
                a.segment - b.segment <= 1 or frozenset((a.link, b.link)) in self._never_near):
            return True  # adjacent links, or links that never come near
        names = frozenset((a.body, b.body))
        return names in allowed or self.cell.collision_allowed(a.body, b.body)

    def _touching_at_home(self) -> frozenset:
        touching = set()
        for pair in self.pairs():
            if pair.category not in ("robot-self", "tool-robot"):
                continue
            prox = self.closest_points(pair, HOME_TOUCH)
            if prox is not None:
                touching.add(pair.key)
                self.notes.append(f"{pair.a.label} and {pair.b.label} touch at the home position: "
                                  "not checked against each other")
        self._pairs.clear()
        return frozenset(touching)

    def closest_points(self, pair: Pair, max_distance: float) -> Proximity | None:
        """The nearest points of a pair if nearer than `max_distance` (m), else None."""
        rows = self.rows(pair, max_distance)
        if not rows:
            return None
        row = min(rows, key=lambda r: r[8])
        return Proximity(pair, row[8] + 2 * MARGIN, np.array(row[5]), np.array(row[6]))

    def rows(self, pair: Pair, max_distance: float) -> list:
        """PyBullet's closest-point rows of a pair (one per pair of pieces); distances uncorrected."""
        a, b = pair.a, pair.b
        return self.p.getClosestPoints(a.uid, b.uid, max_distance - 2 * MARGIN, a.index, b.index,
                                       physicsClientId=self.client)

    def closest(self, max_distance: float = 0.05, allowed=frozenset()) -> list[Proximity]:
        """Every checked pair nearer than `max_distance` (m), nearest first."""
        found = (self.closest_points(pair, max_distance) for pair in self.pairs(allowed))
        return sorted((x for x in found if x is not None), key=lambda x: x.distance)


def link_segments(robot) -> dict[str, int]:
    """URDF link -> how many chain joints move it (0 = fixed to the base)."""
    chain_index = {j.name: k + 1 for k, j in enumerate(robot.chain.joints)}
    by_child = {j.child: j for j in robot.urdf.joints.values()}
    out = {}
    for name in robot.urdf.links:
        link, segment = name, 0
        while link in by_child:
            joint = by_child[link]
            if joint.name in chain_index:
                segment = chain_index[joint.name]
                break
            link = joint.parent
        out[name] = segment
    return out


# Poses of grip and release in plain floats (double precision; PyBullet's transform helpers work in
# single precision, Pose algebra on numpy costs more than the rest of a sweep phase's setup)


def _rotated(q: tuple, v: tuple) -> tuple:
    """Vector v rotated by the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    vx, vy, vz = v
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)  # t = 2 q.xyz x v
    return (vx + w * tx + y * tz - z * ty, vy + w * ty + z * tx - x * tz, vz + w * tz + x * ty - y * tx)


def _product(a: tuple, b: tuple) -> tuple:
    """Quaternion product a b, both (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def _unit(q: tuple) -> tuple:
    """q scaled to unit length (PyBullet's quaternions are unit in single precision only; Pose's are
    made unit in double)."""
    x, y, z, w = q
    n = (x * x + y * y + z * z + w * w) ** 0.5
    return (x / n, y / n, z / n, w / n)


def _composed(frame: tuple, pose: Pose) -> Pose:
    """frame . pose, frame as PyBullet's (position, quaternion x y z w)."""
    (px, py, pz), q = frame[0], _unit(frame[1])
    w, x, y, z = pose.quaternion
    dx, dy, dz = _rotated(q, tuple(pose.position))
    qx, qy, qz, qw = _product(q, (x, y, z, w))
    return Pose((px + dx, py + dy, pz + dz), (qw, qx, qy, qz))


def _relative(frame: tuple, pose: Pose) -> Pose:
    """frame^-1 . pose, frame as PyBullet's (position, quaternion x y z w)."""
    (px, py, pz), (x, y, z, w) = frame[0], _unit(frame[1])
    inverse = (-x, -y, -z, w)
    (ox, oy, oz), (vw, vx, vy, vz) = pose.position, pose.quaternion
    position = _rotated(inverse, (ox - px, oy - py, oz - pz))
    qx, qy, qz, qw = _product(inverse, (vx, vy, vz, vw))
    return Pose(position, (qw, qx, qy, qz))

