"""Recording while hand-guiding: a continuous path sampled at a fixed rate, or points taught one
by one, and the path simplified into program moves (issue 9).

    rec = PathRecorder(ctl, rate=50.0)      # samples on the controller's `cycled` event
    rec.start(); ...guide...; rec.stop()
    path = rec.simplify(tolerance=0.5e-3, angular=math.radians(2))
    path.append_to(program)                 # LIN / CIRC / SPLINE to named points G1, G2, ...
    doc.apply(path_edit(program, path))     # the same as a plain edit (olp.session: one undo step)
    rec.mark()                              # point-by-point: the pose now, as a teach button
    marks_edit(program, rec)                # a LIN (PTP first in an empty program) to each

Simplification removes the samples where the robot stood, then goes along the recording: each
move reaches as far as it holds, a LIN, or a CIRC where one goes further round an arc, and runs
of short moves (a free curve) become SPLINEs. A move holds when every recorded sample it covers,
the ones left out for standing included, lies within the position tolerance of the path the
planner will make (`olp.teach.tolerance`) and the tool axis the move has near the sample is
within the angular tolerance of the sample's. So the hand's wobble within the tolerance gives no
extra moves, and a move never strays from the recording by more than the tolerance.
`Simplified.deviation` and `angular_deviation` are the largest of these distances and angles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from olp.geometry import (
    CollinearPointsError,
    Pose,
    circle_through_points,
    matrix_to_rotvec,
)
from olp.program.targets import CartesianTarget
from olp.motion.circ import MIN_RADIUS
from olp.teach.arcs import (
    MAX_SWEEP, MIN_ARC_POINTS, MIN_ARC_SWEEP, MOTIONS, WEAK_ARC_SWEEP, WEAK_LINE_CHORDS, MoveSpec, spline_deviation,
)
from olp.teach.edit import ProgramEdit, clamp_index
from olp.teach.tolerance import (
    arc_deviations, circle_of, curve_from_polyline, line_deviations, spline_deviations, spline_path,
)

DEFAULT_RATE = 50.0  # Hz
WEAK_RUN = 3  # short moves in a row that become one SPLINE


@dataclass(frozen=True)
class Sample:
    """One recorded state: controller time (s), joints (rad), TCP pose in the world (4x4)."""

    time: float
    joints: np.ndarray
    tcp: np.ndarray

    @property
    def position(self) -> np.ndarray:
        return self.tcp[:3, 3]


@dataclass
class Simplified:
    """The samples kept (index 0 is where the path starts) and the moves over them."""

    samples: list[Sample]
    moves: list[MoveSpec]
    deviation: float  # m: largest distance of a recorded sample from the move covering it
    tool: str
    angular_deviation: float = 0.0  # rad: largest tool-axis angle of a sample from its move's
    frame: str = "world"
    names: list[str] = field(default_factory=list)

    def kinds(self) -> list[str]:
        return [m.kind for m in self.moves]

    def append_to(self, program, *, prefix: str = "G", speed=None, start: str | None = "LIN",
                  frame: str | None = None, cell=None, robot=None):
        """Teach the points and append the moves to `program` (a Program / ProgramBuilder):
        first a move of kind `start` ('LIN', 'PTP' or None) to the path's start, then the moves.
        Poses are stored in `frame` (default 'world'; needs `cell` for another frame), with
        the branch (needs `robot`) and the joints they were recorded at. speed mm/s."""
        frame = frame or self.frame
        used: dict[int, object] = {}

        def ref(k: int):
            if k not in used:
                s = self.samples[k]
                name = _free_name(program, prefix)
                branch = robot.branch(s.joints) if robot is not None else None
                target = CartesianTarget(_in_frame(cell, s.tcp, frame), frame, branch,
                                         tuple(float(v) for v in s.joints))
                used[k] = program.point(name, target)
                self.names.append(name)
            return used[k]

        if start == "LIN":
            program.lin(ref(0), speed=speed, tool=self.tool)
        elif start == "PTP":
            program.ptp(ref(0), tool=self.tool)
        for m in self.moves:
            if m.kind == "LIN":
                program.lin(ref(m.targets[0]), speed=speed, tool=self.tool)
            elif m.kind == "CIRC":
                program.circ(ref(m.targets[0]), ref(m.targets[1]), speed=speed, tool=self.tool)
            else:
                program.spline([ref(k) for k in m.targets], speed=speed, tool=self.tool)
        return program


def _in_frame(cell, tcp: np.ndarray, frame: str) -> Pose:
    """A recorded TCP (4x4 in world) as a pose in cell frame `frame` (world needs no cell)."""
    pose = Pose.from_matrix(tcp)
    return pose if frame == "world" else cell.express(pose, frame)


def _free_name(program, prefix: str) -> str:
    k = 1
    while f"{prefix}{k}" in program.points:
        k += 1
    return f"{prefix}{k}"


class PathRecorder:
    """Samples the controller's joints and TCP at `rate` Hz while recording; `mark()` keeps the
    pose now as a taught point whether recording or not."""

    def __init__(self, controller, rate: float = DEFAULT_RATE) -> None:
        if not (math.isfinite(rate) and rate > 0):
            raise ValueError("the sampling rate must be positive")
        self.ctl = controller
        self.rate = float(rate)
        self.samples: list[Sample] = []
        self.marks: list[Sample] = []
        self.recording = False
        self._next = 0.0
        controller.cycled.connect(self._on_cycle)

    def close(self) -> None:
        self.ctl.cycled.disconnect(self._on_cycle)

    def _sample(self) -> Sample:
        ctl = self.ctl
        return Sample(ctl.clock, ctl.joints, ctl.tcp_world.matrix.copy())

    def start(self) -> None:
        """Begin a new recording (the pose now is its first sample)."""
        self.samples = [self._sample()]
        self.recording = True
        self._next = self.ctl.clock + 1.0 / self.rate

    def stop(self) -> list[Sample]:
        if self.recording and (not self.samples or self.samples[-1].time < self.ctl.clock):
            self.samples.append(self._sample())
        self.recording = False
        return self.samples

    def _on_cycle(self, clock, _q) -> None:
        if self.recording and clock + 1e-9 >= self._next:
            self.samples.append(self._sample())
            self._next += 1.0 / self.rate
            if self._next < clock:  # cycles missed: sample on from now
                self._next = clock + 1.0 / self.rate

    def mark(self) -> Sample:
        """Point-by-point teaching: keep the pose now (the pendant's teach button)."""
        sample = self._sample()
        self.marks.append(sample)
        return sample

    def marks_to(self, program, kind: str = "LIN", *, prefix: str = "T", speed=None, first: str | None = None,
                 frame: str = "world"):
        """Append a PTP or LIN to every marked point (`first`: another kind for the first one);
        the points are stored in cell frame `frame`. speed mm/s."""
        kinds = {kind.upper(), (first or kind).upper()}
        if not kinds <= {"PTP", "LIN"}:
            raise ValueError("marked points become PTP or LIN moves")
        tool = self.ctl.tool
        for k, s in enumerate(self.marks):
            target = CartesianTarget(_in_frame(self.ctl.cell, s.tcp, frame), frame, self.ctl.robot.branch(s.joints),
                                     tuple(float(v) for v in s.joints))
            ref = program.point(_free_name(program, prefix), target)
            if ((first or kind) if k == 0 else kind).upper() == "PTP":
                program.ptp(ref, tool=tool)
            else:
                program.lin(ref, speed=speed, tool=tool)
        return program

    def simplify(self, tolerance: float = 0.5e-3, angular: float = math.radians(2.0),
                 motion: str = "auto") -> Simplified:
        return simplify(self.samples, tolerance, angular, motion=motion, tool=self.ctl.tool)


# -- as a plain edit (olp.session's Document.apply makes it one undo step) -----------------------


def path_edit(program, path: Simplified, index: int | None = None, *, speed: float | None = None,
              frame: str = "world", prefix: str = "G", cell=None, robot=None) -> ProgramEdit:
    """The path's points and moves to insert at line `index` (default: the end). The first
    move goes to the path's start: a PTP when no move comes before it, else a LIN. speed mm/s."""
    text = f"Lead-through: {len(path.moves)} move{'s' * (len(path.moves) != 1)} ({', '.join(path.kinds())})"

    def build(scratch, start: str) -> None:
        path.append_to(scratch, prefix=prefix, speed=speed, start=start, frame=frame, cell=cell, robot=robot)

    return _built_edit(program, build, text, index)


def marks_edit(program, recorder: PathRecorder, index: int | None = None, *, speed: float | None = None,
               frame: str = "world", prefix: str = "T") -> ProgramEdit:
    """A LIN to every point marked on `recorder` (a PTP for the first when no move comes
    before), to insert at `index`. speed mm/s."""
    n = len(recorder.marks)
    text = f"Lead-through: {n} taught point{'s' * (n != 1)}"

    def build(scratch, start: str) -> None:
        recorder.marks_to(scratch, "LIN", prefix=prefix, speed=speed, first=start, frame=frame)

    return _built_edit(program, build, text, index)


def _built_edit(program, build, text: str, index: int | None) -> ProgramEdit:
    """Run `build(scratch_program, start_kind)` on a scratch copy that knows the program's point
    names; its new points and lines are the edit."""
    from olp.program.instructions import MOVES
    from olp.program.program import Program

    index = clamp_index(program, index)
    start = "LIN" if any(isinstance(i, MOVES) for i in program.instructions[:index]) else "PTP"
    scratch = Program(program.name, [], dict(program.points), program.robot)
    build(scratch, start)
    points = {name: target for name, target in scratch.points.items() if name not in program.points}
    return ProgramEdit(text, points, index, tuple(scratch.instructions))


def moving_samples(samples, tolerance: float, angular: float) -> list[Sample]:
    """The samples without the ones where the robot stood (closer than a tenth of the
    tolerances to the last one kept); the last sample is always kept."""
    return [samples[k] for k in _moving_indices(samples, tolerance, angular)]


def _moving_indices(samples, tolerance: float, angular: float) -> list[int]:
    """Indices of `moving_samples`."""
    if not samples:
        return []
    kept = [0]
    for k in range(1, len(samples)):
        s, last = samples[k], samples[kept[-1]]
        moved = float(np.linalg.norm(s.position - last.position))
        turned = float(np.linalg.norm(matrix_to_rotvec(s.tcp[:3, :3] @ last.tcp[:3, :3].T)))
        if moved > tolerance / 10 or turned > angular / 10:
            kept.append(k)
    if kept[-1] != len(samples) - 1 and len(kept) > 1:
        kept[-1] = len(samples) - 1
    return kept


def simplify(samples, tolerance: float = 0.5e-3, angular: float = math.radians(2.0), *,
             motion: str = "auto", tool: str = "tool0") -> Simplified:
    """LIN / CIRC / SPLINE moves over a recorded path within `tolerance` (m) and `angular` (rad):
    every recorded sample lies within `tolerance` of the move that covers it (the samples from
    the move's start to its end), and the move's tool axis comes within `angular` of the
    sample's where the move passes within `tolerance` of it (`olp.teach.tolerance`).

    `motion` 'auto': each move goes as far along the recording as a LIN from where the last one
    ended holds, or a CIRC (through the recorded sample halfway, at least 10 and at most 120
    degrees round) where that goes further; three or more short moves in a row (a free curve)
    become SPLINEs through their ends where they hold. 'lin': LINs only. 'spline': the LINs'
    ends joined into SPLINEs where they hold."""
    if motion not in MOTIONS:
        raise ValueError(f"motion must be one of {MOTIONS}, not {motion!r}")
    if not (tolerance > 0 and angular > 0):
        raise ValueError("tolerances must be positive")
    index = _moving_indices(samples, tolerance, angular)
    kept = [samples[k] for k in index]
    if len(kept) < 2:
        return Simplified(kept, [], 0.0, tool)
    fit = _Fit(samples, index, tolerance, angular)
    moves = fit.moves(motion if motion == "auto" else "lin")
    if motion == "spline":
        moves = fit.splines(moves, 2)
    elif motion == "auto":
        moves = fit.splines(moves, WEAK_RUN, fit.weak)
    distance, angle = fit.deviation(moves)
    return Simplified(kept, moves, distance, tool, angular_deviation=angle)


class _Fit:
    """Moves over the kept samples (indices `index` into all `samples`), each checked against
    every recorded sample it covers."""

    def __init__(self, samples, index: list[int], tolerance: float, angular: float) -> None:
        self.tcp = np.array([s.tcp for s in samples])
        self.points, self.axes = self.tcp[:, :3, 3], self.tcp[:, :3, 2]
        self.index = np.asarray(index)
        self.tol, self.ang = tolerance, angular
        self.length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.points[self.index], axis=0),
                                                                       axis=1))])
        self.last = len(index) - 1
        self._circles: dict[tuple[int, int, int], object] = {}
        self._spline_key, self._spline_path = None, None

    def circle(self, start: int, via: int, end: int):
        """The circle through kept samples start, via, end (None where there is none)."""
        key = (start, via, end)
        if key not in self._circles:
            self._circles[key] = circle_of(*(self.points[self.index[k]] for k in key))
        return self._circles[key]

    def spline(self, start: int, move: MoveSpec):
        """The planner's SPLINE path of `move` from kept sample `start` (the last one asked kept)."""
        key = (start, *move.targets)
        if self._spline_key != key:
            self._spline_key = key
            self._spline_path = spline_path(np.stack([self.pose(k) for k in key]))
        return self._spline_path

    def pose(self, k: int) -> np.ndarray:
        return self.tcp[self.index[k]]

    def errors(self, start: int, move: MoveSpec, give_up: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
        """(distance, angle) of the samples the move from kept sample `start` covers (the angles
        infinite, a SPLINE's distances rough, where one is sure to be further than `give_up`)."""
        span = slice(self.index[start], self.index[move.targets[-1]] + 1)
        points, axes = self.points[span], self.axes[span]
        if move.kind == "LIN":
            return line_deviations(self.pose(start), self.pose(move.targets[0]), points, axes, self.tol, give_up)
        if move.kind == "CIRC":
            via, end = move.targets
            return arc_deviations(self.pose(start), self.pose(via), self.pose(end), points, axes, self.tol,
                                  self.circle(start, via, end), give_up)
        return spline_deviations(self.spline(start, move), points, axes, self.tol, give_up)

    def holds(self, start: int, move: MoveSpec) -> bool:
        distance, angle = self.errors(start, move, give_up=self.tol)
        if not (np.max(distance) <= self.tol and np.max(angle) <= self.ang):
            return False
        if move.kind != "SPLINE":
            return True
        recorded = self.points[self.index[start]:self.index[move.targets[-1]] + 1]
        return curve_from_polyline(self.spline(start, move), recorded, self.tol) <= self.tol

    def deviation(self, moves) -> tuple[float, float]:
        distance = angle = 0.0
        start = 0
        for m in moves:
            d, a = self.errors(start, m)
            distance, angle = max(distance, float(np.max(d))), max(angle, float(np.max(a)))
            start = m.targets[-1]
        return distance, angle

    # -- LIN and CIRC, each as far as it holds ------------------------------------------------

    def moves(self, motion: str) -> list[MoveSpec]:
        """From the first kept sample on, each move as far as it holds: a LIN, or ('auto') a
        CIRC where one reaches further."""
        out: list[MoveSpec] = []
        start = 0
        while start < self.last:
            end = _furthest(start + 1, self.last, lambda e: self.holds(start, MoveSpec("LIN", (e,))))
            move = MoveSpec("LIN", (end,))
            if motion == "auto" and end < self.last:
                arc = self._arc(start, end)
                if arc is not None:
                    move = arc
            out.append(move)
            start = move.targets[-1]
        return out

    def _arc(self, start: int, beyond: int) -> MoveSpec | None:
        """The furthest CIRC from `start` that holds and ends after `beyond`, if it is an arc:
        at least MIN_ARC_POINTS kept samples and MIN_ARC_SWEEP."""
        first = max(beyond + 1, start + MIN_ARC_POINTS - 1)
        if first > self.last:
            return None
        found: dict[int, MoveSpec] = {}

        def holds(end: int) -> bool:
            circ = self._circ(start, end)
            if circ is not None:
                found[end] = circ
            return circ is not None

        if not holds(first):
            return None
        end = _furthest(first, self.last, holds)
        move = found[end]
        return move if self.circle(start, *move.targets).sweep >= MIN_ARC_SWEEP else None

    def _circ(self, start: int, end: int) -> MoveSpec | None:
        """A CIRC start -> end that holds, through the kept sample halfway along (or one an
        eighth of the way either side of it)."""
        s = self.length[start:end + 1] - self.length[start]
        tried = set()
        for f in (0.5, 0.375, 0.625):
            via = start + int(np.argmin(np.abs(s - f * s[-1])))
            if via in tried or not start < via < end:
                continue
            tried.add(via)
            circle = self.circle(start, via, end)
            if circle is None or circle.radius < MIN_RADIUS or circle.sweep > MAX_SWEEP:
                continue
            move = MoveSpec("CIRC", (via, end))
            if self.holds(start, move):
                return move
        return None

    # -- SPLINEs ------------------------------------------------------------------------------

    def _spline(self, start: int, moves) -> MoveSpec | None:
        """One SPLINE through the ends of `moves` (from kept sample `start`) if it holds."""
        nodes = (start, *[m.targets[-1] for m in moves])
        if len(nodes) < 3:
            return None
        gaps = np.linalg.norm(np.diff(self.points[self.index[list(nodes)]], axis=0), axis=1)
        if np.any(gaps < self.tol / 10):
            return None
        move = MoveSpec("SPLINE", nodes[1:])
        return move if self.holds(start, move) else None

    def splines(self, moves, fewest: int, eligible=None) -> list[MoveSpec]:
        """Runs of `fewest` or more moves in a row (each `eligible(start, move)`, default all) as
        SPLINEs through their ends, each as long as it holds."""
        out: list[MoveSpec] = []
        starts = [0] + [m.targets[-1] for m in moves[:-1]]
        ok = [eligible is None or eligible(a, m) for a, m in zip(starts, moves)]
        k = 0
        while k < len(moves):
            run = k
            while run < len(moves) and ok[run]:
                run += 1
            first = k + fewest - 1  # the last move of the shortest SPLINE
            if run - k >= fewest and self._spline(starts[k], moves[k:first + 1]) is not None:
                last = _furthest(first, run - 1, lambda j: self._spline(starts[k], moves[k:j + 1]) is not None)
                out.append(MoveSpec("SPLINE", tuple(m.targets[-1] for m in moves[k:last + 1])))
                k = last + 1
            else:
                out.append(moves[k])
                k += 1
        return out

    def weak(self, start: int, move: MoveSpec) -> bool:
        """A move that is no evidence of a line or an arc by itself: a LIN over a few kept
        samples, a CIRC of a small sweep (a free curve falls apart into such moves)."""
        if move.kind == "LIN":
            return move.targets[0] - start <= WEAK_LINE_CHORDS
        circle = self.circle(start, *move.targets)
        return circle is None or circle.sweep < WEAK_ARC_SWEEP


def _furthest(lo: int, hi: int, holds) -> int:
    """The largest e in lo..hi for which holds(e): hi if it holds, else searching by doubling
    steps, then halving (holds(lo) is taken as true: a LIN to the next kept sample always holds).
    A hand's path need not make `holds` monotonic; this finds an e where it holds and the next
    one tried does not."""
    if lo < hi and holds(hi):  # the whole rest in one move: the common end of a recording
        return hi
    step, bad = 1, hi
    while lo + step < bad:
        if not holds(lo + step):
            bad = lo + step
            break
        lo += step
        step *= 2
    while bad - lo > 1:
        mid = (lo + bad) // 2
        if holds(mid):
            lo = mid
        else:
            bad = mid
    return lo


def path_polyline(points: np.ndarray, moves, per_arc: int = 64) -> np.ndarray:
    """The moves' path, densely sampled: LIN chords, CIRC arcs, SPLINEs as the planner's curve."""
    from olp.motion.curves import CubicCurve

    out = [points[0]]
    at = 0
    for m in moves:
        if m.kind == "LIN":
            out.append(points[m.targets[0]])
        elif m.kind == "CIRC":
            via, end = m.targets
            try:
                c = circle_through_points(points[at], points[via], points[end])
                out += [c.point_at(a) for a in np.linspace(0.0, c.sweep, per_arc + 1)[1:]]
            except CollinearPointsError:
                out += [points[via], points[end]]
        else:
            nodes = points[[at, *m.targets]]
            curve = CubicCurve(nodes, "natural")
            t = np.linspace(0.0, curve.t_end, 16 * (len(nodes) - 1) + 1)[1:]
            out += list(curve(t))
        at = m.targets[-1]
    return np.asarray(out, dtype=float)


def path_deviation(samples: np.ndarray, points: np.ndarray, moves) -> float:
    """Largest distance of the sample positions (N, 3) from the nearest of the moves over
    `points` (LIN and CIRC exactly, SPLINEs on their planner curve, `olp.teach.tolerance`)."""
    samples = np.asarray(samples, dtype=float)
    poses = np.broadcast_to(np.eye(4), (len(points), 4, 4)).copy()
    poses[:, :3, 3] = points
    axes = np.broadcast_to((0.0, 0.0, 1.0), samples.shape)
    nearest = np.linalg.norm(samples - points[0], axis=1)
    at = 0
    for m in moves:
        if m.kind == "LIN":
            d, _ = line_deviations(poses[at], poses[m.targets[0]], samples, axes, np.inf)
        elif m.kind == "CIRC":
            d, _ = arc_deviations(poses[at], poses[m.targets[0]], poses[m.targets[1]], samples, axes, np.inf)
        else:
            d, _ = spline_deviations(spline_path(poses[[at, *m.targets]]), samples, axes, 1e-4)
        nearest = np.minimum(nearest, d)
        at = m.targets[-1]
    return float(np.max(nearest)) if len(samples) else 0.0


__all__ = ["PathRecorder", "Sample", "Simplified", "marks_edit", "moving_samples", "path_edit",
           "path_deviation", "path_polyline", "simplify", "spline_deviation"]
