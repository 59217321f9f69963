"""The cell's mechanisms as the editor shows them (issue 21): where a track, a turntable or a
positioner, the robot on a track, the frames and the parts on a positioner are for given values
of the robot's external axes E1.. (SI: m, rad), as data the 3D view hands to OpenGL.

    mech = CellMechanisms(doc.cell, doc.placement)
    mech.axes                          # ExternalAxis E1.. of the robot (olp.cell.kinematics)
    at = mech.at([math.radians(90), 0.0])
    at.robot_base, at.mechanisms["positioner1"], at.frames["pipe"], at.parts["pipe_body"]
    mech.visual_matrices("positioner1", at.mechanisms["positioner1"])   # every visual of its links

The poses come from the cell's kinematic tree (`olp.cell.kinematics.CellTree`), the link poses
of each mechanism from the same `RobotPoser` that draws the arm. A cell without mechanisms gives
an empty set of axes and its fixed poses. Teaching at given axis values: `taught_at` gives what
olp.controller.teach reads and the values it teaches at (it expresses the pose through
Cell.express with them), `with_external` puts the values on what it taught.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from olp.session.scene import RobotPoser


@dataclass(frozen=True)
class AxesPose:
    """The cell at one set of external axis values: `ext` (the robot's E1.., SI), each
    mechanism's joints, the robot's base, every frame and every part or fixture on a moving frame
    (4x4 in world)."""

    ext: np.ndarray
    mechanisms: dict = field(default_factory=dict)
    robot_base: np.ndarray = field(default_factory=lambda: np.eye(4))
    frames: dict = field(default_factory=dict)
    parts: dict = field(default_factory=dict)

    def frame(self, name: str) -> np.ndarray | None:
        """Frame `name` in world at these axes; None for an unknown frame (world is the identity)."""
        if name == "world":
            return np.eye(4)
        return self.frames.get(name)


class CellMechanisms:
    """The mechanisms of a cell and the external axes of one robot placed in it."""

    def __init__(self, cell, placement) -> None:
        self.cell = cell
        self.placement = placement
        self.tree = cell.kinematics()
        self.axes = self.tree.external_axes(placement.name) if placement is not None else ()
        self.posers = {name: RobotPoser(mounted.robot, mounted.placement.base)
                       for name, mounted in self.tree.mechanisms.items()}
        self.moving_parts = tuple(p.name for p in cell.parts if cell.moving_frame(p.frame) is not None)
        self._home = self.at(self.home)

    @property
    def home(self) -> np.ndarray:
        return np.array([a.home for a in self.axes], dtype=float)

    def robot_of(self, mechanism: str):
        """The library entry (olp.robot Robot) of a mechanism."""
        return self.tree.mechanisms[mechanism].robot

    def clamp(self, ext) -> np.ndarray:
        """External axis values of the right length (missing ones at home), within their limits."""
        ext = self.home if ext is None else np.asarray(ext, dtype=float).reshape(-1)
        if len(ext) != len(self.axes):
            ext = self.home
        return np.array([min(max(v, a.lower), a.upper) for v, a in zip(ext, self.axes)], dtype=float)

    def at(self, ext=None) -> AxesPose:
        """The cell with the robot's external axes at `ext` (SI; None: at home); the mechanisms
        of other robots at their home."""
        ext = self.home if ext is None else np.asarray(ext, dtype=float).reshape(-1)
        own = self.tree.axes_of(self.placement.name, ext) if self.axes else {}
        joints = {name: own.get(name, np.asarray(mounted.robot.home, dtype=float))
                  for name, mounted in self.tree.mechanisms.items()}
        base = (self.tree.robot_base(self.placement.name, joints) if self.placement is not None
                else np.eye(4))
        frames = {f.name: self.tree.frame_matrix(f.name, joints) for f in self.cell.frames}
        parts = {}
        for name in self.moving_parts:
            part = self.cell.part(name)
            frame = np.eye(4) if part.frame == "world" else frames[part.frame]
            parts[name] = frame @ part.pose.matrix
        return AxesPose(ext.copy(), joints, base, frames, parts)

    def home_pose(self) -> AxesPose:
        return self._home

    def visual_matrices(self, mechanism: str, q) -> np.ndarray:
        """(n_visuals, 4, 4) world poses of a mechanism's visuals at its joints `q`."""
        return self.posers[mechanism].visual_matrices(q)


def axes_words(vendor: str) -> tuple[str, tuple[str, ...]]:
    """What a controller calls the external axes and each of them: KUKA 'External axes' E1..E6,
    ABB 'Additional axes' eax_a..eax_f (a robtarget's extax), FANUC 'Extended axes' E1..E3 of a
    position (olp's own words elsewhere)."""
    vendor = (vendor or "").lower()
    if vendor == "abb":
        return "Additional axes", tuple(f"eax_{c}" for c in "abcdef")
    if vendor == "fanuc":
        return "Extended axes", tuple(f"E{i}" for i in range(1, 7))
    return "External axes", tuple(f"E{i}" for i in range(1, 7))


def mechanisms_of(doc) -> CellMechanisms | None:
    """The document's mechanisms (None for a cell without any: nothing to draw or move)."""
    if doc is None or not doc.cell.mechanisms:
        return None
    return CellMechanisms(doc.cell, doc.placement)


# -- teaching at external axis values ------------------------------------------------------------


@dataclass(frozen=True)
class TaughtAt:
    """A document as olp.controller.teach reads it (`cell`, `program`, `placement`, `robot`) and
    the external axes `ext` (SI) to teach at, which the session hands on to it (the frames and the
    robot's base where they put them: Cell.express); `ext` None: a robot without external axes."""

    cell: object
    program: object
    placement: object
    robot: object
    mechanisms: CellMechanisms | None = None
    ext: np.ndarray | None = None


def taught_at(doc, ext=None) -> TaughtAt:
    """What teaching at external axis values `ext` (SI; None: their home) reads."""
    mech = mechanisms_of(doc)
    if mech is None or not mech.axes:
        return TaughtAt(doc.cell, doc.program, doc.placement, doc.robot)
    return TaughtAt(doc.cell, doc.program, doc.placement, doc.robot, mech, mech.clamp(ext))


def with_external(ws: TaughtAt, edit, slot: int = -1, auxiliary: bool = False):
    """A teaching edit (olp.teach.edit.ProgramEdit) with the external axes' values `ws.ext` on
    the points it sets and the inline target it writes in target slot `slot` (unchanged without
    external axes); a CIRC's `auxiliary` point records none (it takes the axes of its move's end;
    taught where `ws.ext` has the frames and the base all the same)."""
    if ws.ext is None:
        return edit
    from dataclasses import replace

    from olp.controller.teach import with_slot
    from olp.program.instructions import targets_of
    from olp.program.targets import ExternalValues

    values = None if auxiliary else ExternalValues(tuple(float(v) for v in ws.ext),
                                                   tuple(a.unit for a in ws.mechanisms.axes))
    points = {name: replace(target, ext=values) for name, target in edit.points.items()}
    replaced = {}
    for line, ins in edit.replaced.items():
        slots = targets_of(ins)
        ref = slots[slot % len(slots)]
        replaced[line] = with_slot(ins, slot % len(slots), replace(ref, ext=values)) if hasattr(ref, "ext") else ins
    return replace(edit, points=points, replaced=replaced)


# -- the values a program's external-axis rule gives a target -------------------------------------


@dataclass(frozen=True)
class RuleValues:
    """What the program's rules give one target without `ext`: the rules' `kinds` (in the
    program's order), the indices of the external axes they choose (`axes`) and the values of all
    the robot's external axes there (`values`, SI, as olp.motion.external_rules resolves them)."""

    kinds: tuple[str, ...]
    axes: tuple[int, ...]
    values: np.ndarray


_SCHEDULES: dict = {}  # id(doc) -> (doc.version, program, schedule): a form refresh resolves once per change


def rule_values(doc, index: int, slot: int) -> RuleValues | None:
    """The values the program's external-axis rules give target `slot` of line `index`; None when
    the target gives its own (`ext`), or no rule governs it (a JointTarget, a target not on the
    rule's positioner for seam_flat, a program without rules): its axes are kept."""
    rules = getattr(doc.program, "external_rules", ()) or ()
    if not rules or doc.placement is None:
        return None
    from olp.program.instructions import Spline, targets_of
    from olp.program.targets import CartesianTarget

    ins = doc.program.instructions[index]
    refs = targets_of(ins)
    try:
        target = doc.program.resolve(refs[slot])
    except (KeyError, TypeError, AttributeError, IndexError):
        return None
    if not isinstance(target, CartesianTarget) or target.ext is not None:
        return None
    tree = doc.cell.kinematics()
    axes = tree.external_axes(doc.placement.name)
    mine = doc.placement.external_mechanisms
    kinds, chosen = [], []
    for rule in rules:
        if rule.kind == "follow_tcp":
            mechanism = rule.mechanism or doc.placement.on
        elif rule.kind == "seam_flat" and doc.cell.has_frame(rule.frame):
            mechanism = tree.moves(rule.frame)
            if tree.moves(target.frame) != mechanism:
                continue  # the rule keeps the seam flat for targets on its positioner only
        else:
            continue
        if mechanism is None or mechanism not in mine:
            continue
        kinds.append(rule.kind)
        chosen.extend(k for k, a in enumerate(axes) if a.mechanism == mechanism)
    if not chosen:
        return None
    schedule = _schedule(doc)
    last = slot % len(refs) == len(refs) - 1
    values = schedule.at_move.get(index) if last or not isinstance(ins, Spline) else \
        schedule.at_point.get((index, slot % len(refs)))
    if values is None:
        return None
    return RuleValues(tuple(kinds), tuple(sorted(set(chosen))), np.asarray(values, dtype=float))


def _schedule(doc):
    from olp.motion.external_rules import resolve_external

    known = _SCHEDULES.get(id(doc))
    if known is not None and known[0] == doc.version and known[1] is doc.program:
        return known[2]
    schedule = resolve_external(doc.program, doc.cell, doc.placement, strict=False)
    _SCHEDULES.clear()  # one document's at a time: the one whose form is showing
    _SCHEDULES[id(doc)] = (doc.version, doc.program, schedule)
    return schedule
