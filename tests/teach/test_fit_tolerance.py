"""Curve teaching's fitter keeps its tolerance: every move `fit_moves` returns keeps every point
it covers (from the point it starts at to the one it ends at) within the tolerance of the path
the planner makes of it, measured here independently on the planner's own LinePath, ArcPath and
SplinePath (sampled, the nearest stretch sampled again, distances to those chords), whatever the
noise; a clean line is one LIN and a clean arc one CIRC."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.geometry import rotvec_to_matrix
from olp.motion.circ import ArcPath
from olp.motion.lin import LinePath
from olp.motion.spline import SplinePath
from olp.teach.arcs import MAX_SWEEP, FitSettings, fit_moves

MM = 1e-3
tolerances = st.floats(0.01 * MM, 0.5 * MM)
seeds = st.integers(0, 2 ** 16)
noises = st.floats(0.0, 1.5)  # in tolerances
SLACK = 1e-6  # the measure's own error (chords of a 2e-6 fraction of a move), relative


def poses_of(points: np.ndarray, rotations: np.ndarray) -> np.ndarray:
    poses = np.broadcast_to(np.eye(4), (len(points), 4, 4)).copy()
    poses[:, :3, :3], poses[:, :3, 3] = rotations, points
    return poses


def planner_path(poses: np.ndarray, start: int, move):
    if move.kind == "LIN":
        return LinePath(poses[start], poses[move.targets[0]])
    if move.kind == "CIRC":
        return ArcPath(poses[start], poses[move.targets[0]][:3, 3], poses[move.targets[1]])
    return SplinePath(poses[[start, *move.targets]])


def path_distances(path, points: np.ndarray, coarse: int = 2001, fine: int = 201) -> np.ndarray:
    """Distance of each point from the path: the nearest of `coarse` samples, then the stretch
    from the sample before it to the one after sampled `fine` times, distances to its chords."""
    u = np.linspace(0.0, 1.0, coarse)
    near = np.argmin(np.linalg.norm(points[:, None, :] - path.positions(u)[None], axis=2), axis=1)
    lo, hi = u[np.maximum(near - 1, 0)], u[np.minimum(near + 1, coarse - 1)]
    f = np.linspace(0.0, 1.0, fine)
    stretch = path.positions((lo[:, None] + (hi - lo)[:, None] * f).ravel()).reshape(len(points), fine, 3)
    a, b = stretch[:, :-1], stretch[:, 1:]
    ab, ap = b - a, points[:, None, :] - a
    t = np.clip(np.einsum("nij,nij->ni", ap, ab) / np.maximum(np.einsum("nij,nij->ni", ab, ab), 1e-300), 0.0, 1.0)
    return np.min(np.linalg.norm(ap - t[..., None] * ab, axis=2), axis=1)


def worst_deviation(points, rotations, moves) -> float:
    """Largest distance of a point from the planner's path of the move that covers it."""
    poses = poses_of(points, rotations)
    worst, start = 0.0, 0
    for move in moves:
        end = move.targets[-1]
        assert end > start, moves  # the moves run forward
        worst = max(worst, float(np.max(path_distances(planner_path(poses, start, move), points[start:end + 1]))))
        start = end
    assert start == len(points) - 1, moves  # to the last point
    return worst


def holds(points, rotations, closed, fit: FitSettings):
    moves = fit_moves(points, rotations, closed, fit)
    worst = worst_deviation(points, rotations, moves)
    assert worst <= fit.tolerance * (1 + SLACK), (worst / fit.tolerance, [m.kind for m in moves])
    return moves


# -- shapes ---------------------------------------------------------------------------------------


def plane(rng) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A random orthonormal (u, v, normal)."""
    normal = rng.normal(size=3)
    normal /= np.linalg.norm(normal)
    u = np.cross(normal, rng.normal(size=3))
    u /= np.linalg.norm(u)
    return u, np.cross(normal, u), normal


def tools(rng, n: int, normal: np.ndarray, turn: float) -> np.ndarray:
    """Tool rotations along a run: z against `normal`, turning by up to `turn` rad over it."""
    z = -normal
    x = np.cross(z, [0.3, 0.5, 0.8] if abs(z[2]) < 0.9 else [1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    base = np.column_stack([x, np.cross(z, x), z])
    axis = rng.normal(size=3)
    axis *= turn / np.linalg.norm(axis)
    return np.array([base @ rotvec_to_matrix(axis * f) for f in np.linspace(0.0, 1.0, n)])


def arc_points(rng, radius, sweep, n, u, v) -> np.ndarray:
    phi = rng.uniform(0.0, 2 * math.pi) + np.linspace(0.0, sweep, n)
    return radius * (np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v) + rng.uniform(-1.0, 1.0, 3)


def noisy(rng, points, tolerance, noise) -> np.ndarray:
    return points + rng.uniform(-1.0, 1.0, points.shape) * tolerance * noise / math.sqrt(3.0)


# -- noisy runs keep the tolerance ------------------------------------------------------------------


@settings(max_examples=10, deadline=None)
@given(tolerance=tolerances, noise=noises, radius=st.floats(0.005, 0.3), sweep=st.floats(0.2, 2 * math.pi),
       n=st.integers(6, 70), turn=st.floats(0.0, 0.6), seed=seeds)
def test_noisy_3d_arcs(tolerance, noise, radius, sweep, n, turn, seed):
    rng = np.random.default_rng(seed)
    u, v, normal = plane(rng)
    points = noisy(rng, arc_points(rng, radius, sweep, n, u, v), tolerance, noise)
    holds(points, tools(rng, n, normal, turn), False, FitSettings(tolerance=tolerance))


@settings(max_examples=8, deadline=None)
@given(tolerance=tolerances, noise=noises, radius=st.floats(0.005, 0.2), n=st.integers(8, 80), seed=seeds)
def test_noisy_closed_circles(tolerance, noise, radius, n, seed):
    rng = np.random.default_rng(seed)
    u, v, normal = plane(rng)
    points = noisy(rng, arc_points(rng, radius, 2 * math.pi, n, u, v), tolerance, noise)
    points[-1] = points[0]
    holds(points, tools(rng, n, normal, 0.0), True, FitSettings(tolerance=tolerance))


@settings(max_examples=8, deadline=None)
@given(tolerance=tolerances, noise=noises, length=st.floats(0.02, 0.3), height=st.floats(0.0, 0.5),
       waves=st.floats(0.3, 4.0), n=st.integers(10, 100), motion=st.sampled_from(["auto", "auto", "spline"]),
       seed=seeds)
def test_noisy_waves(tolerance, noise, length, height, waves, n, motion, seed):
    rng = np.random.default_rng(seed)
    u, v, normal = plane(rng)
    s = np.linspace(0.0, length, n)
    y = height * length / (2 * math.pi * waves) * np.sin(2 * math.pi * waves * s / length + rng.uniform(0, 6))
    points = noisy(rng, s[:, None] * u + y[:, None] * v, tolerance, noise)
    holds(points, tools(rng, n, normal, 0.3), False, FitSettings(tolerance=tolerance, motion=motion))


@settings(max_examples=10, deadline=None)
@given(tolerance=tolerances, noise=noises, corners=st.integers(1, 6), per_side=st.integers(1, 12),
       motion=st.sampled_from(["auto", "auto", "lin"]), seed=seeds)
def test_noisy_polylines(tolerance, noise, corners, per_side, motion, seed):
    rng = np.random.default_rng(seed)
    ends = np.cumsum(rng.normal(size=(corners + 1, 3)) * 0.03, axis=0)
    points = np.vstack([np.linspace(a, b, per_side + 1)[:-1] for a, b in zip(ends[:-1], ends[1:])] + [ends[-1:]])
    points = noisy(rng, points, tolerance, noise)
    holds(points, tools(rng, len(points), np.array([0.0, 0.0, 1.0]), 0.2),
          False, FitSettings(tolerance=tolerance, motion=motion))


# -- clean CAD curves: one move ---------------------------------------------------------------------


@settings(max_examples=15, deadline=None)
@given(tolerance=tolerances, length=st.floats(0.005, 0.5), n=st.integers(2, 40), seed=seeds)
def test_a_clean_line_is_one_lin(tolerance, length, n, seed):
    rng = np.random.default_rng(seed)
    u, _, normal = plane(rng)
    s = np.sort(np.r_[0.0, rng.uniform(0.0, length, n - 2), length])
    points = s[:, None] * u + rng.uniform(-1.0, 1.0, 3)
    moves = holds(points, tools(rng, n, normal, 0.0), False, FitSettings(tolerance=tolerance))
    assert [(m.kind, m.targets) for m in moves] == [("LIN", (n - 1,))]


@settings(max_examples=15, deadline=None)
@given(tolerance=tolerances, radius=st.floats(0.003, 0.3), sweep=st.floats(math.radians(15), math.radians(115)),
       chordal=st.floats(0.01, 1.0), seed=seeds)
def test_a_clean_arc_is_one_circ(tolerance, radius, sweep, chordal, seed):
    # tessellated like a CAD export: vertices on the circle, chords within `chordal` tolerances
    sagitta = radius * (1 - math.cos(sweep / 2))
    step = 2 * math.acos(max(1.0 - chordal * tolerance / radius, 0.0))
    n = max(5, math.ceil(sweep / step) + 1)
    if sagitta <= 2 * tolerance or n > 400:
        return  # a line within the tolerance, or more points than a mesh has
    rng = np.random.default_rng(seed)
    u, v, normal = plane(rng)
    points = arc_points(rng, radius, sweep, n, u, v)
    moves = holds(points, tools(rng, n, normal, 0.0), False, FitSettings(tolerance=tolerance))
    assert [m.kind for m in moves] == ["CIRC"] and moves[0].targets[-1] == n - 1


def test_a_clean_circle_is_three_circs_of_a_third():
    rng = np.random.default_rng(3)
    u, v, normal = plane(rng)
    points = arc_points(rng, 0.04, 2 * math.pi, 49, u, v)
    points[-1] = points[0]
    moves = holds(points, tools(rng, 49, normal, 0.0), True, FitSettings())
    assert [(m.kind, m.targets[-1]) for m in moves] == [("CIRC", 16), ("CIRC", 32), ("CIRC", 48)]
    assert MAX_SWEEP < math.pi


# -- the cases that went wrong --------------------------------------------------------------------------


def test_height_and_radial_error_together_stay_within_the_tolerance():
    # a quarter circle with one point 0.8 tolerances above its plane and 0.8 outside its radius:
    # apart, each within the tolerance (one CIRC, once); together 1.13 tolerances off
    tolerance = 1e-4
    phi = np.linspace(0.0, math.radians(90), 31)
    off = np.zeros(31)
    off[20] = 0.8 * tolerance
    points = np.c_[(0.05 + off) * np.cos(phi), (0.05 + off) * np.sin(phi), off]
    rotations = tools(np.random.default_rng(0), 31, np.array([0.0, 0.0, 1.0]), 0.0)
    moves = holds(points, rotations, False, FitSettings(tolerance=tolerance))
    assert len(moves) > 1


def test_a_tiny_circle_the_planner_refuses_becomes_lines():
    # radius 0.6 mm: the planner's CIRC needs 1 mm (olp.motion.circ.MIN_RADIUS)
    rng = np.random.default_rng(1)
    u, v, normal = plane(rng)
    points = arc_points(rng, 0.6 * MM, 2 * math.pi, 33, u, v)
    points[-1] = points[0]
    moves = holds(points, tools(rng, 33, normal, 0.0), True, FitSettings())
    assert {m.kind for m in moves} == {"LIN"}
