"""Synthetic hand-guided recordings for the simplifier's tests: a path (straight, an arc, a square
with rounded corners, a free wavy curve) travelled at a hand's speed and sampled at 50 Hz, with
the hand's slow wobble across the path, its jitter from sample to sample, stops at the ends and
the tool axis tilting as it goes. Lengths m, angles rad, times s."""

from __future__ import annotations

import math

import numpy as np

from olp.geometry import rotvec_to_matrix
from olp.teach.recording import Sample

RATE = 50.0  # Hz
DOWN = np.diag([1.0, -1.0, -1.0])  # tool Z pointing down


def centreline(shape: str, size: float, rng: np.random.Generator, step: float = 2e-4) -> np.ndarray:
    """Points (N, 3) every `step` m or closer along the shape, starting at the origin-ish."""
    if shape == "line":
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        s = np.linspace(0.0, size, max(2, int(size / step)))
        return s[:, None] * direction
    if shape == "arc":
        sweep = rng.uniform(math.radians(45.0), math.radians(115.0))
        return _arc(np.zeros(2), size, 0.0, sweep, step)
    if shape == "circle":
        return _arc(np.zeros(2), size, 0.0, 2 * math.pi, step)
    if shape == "square":
        r = rng.uniform(0.05, 0.2) * size  # the hand rounds the corners
        corners = np.array([(0.0, 0.0), (size, 0.0), (size, size), (0.0, size)])
        out = []
        for k in range(4):
            a, b, c = corners[k], corners[(k + 1) % 4], corners[(k + 2) % 4]
            d = (b - a) / np.linalg.norm(b - a)
            start = a + (r * d if k else 0.0 * d)
            end = b - r * d
            out.append(_line(start, end, step))
            centre = end + r * (c - b) / np.linalg.norm(c - b)
            phi0 = math.atan2(*(end - centre)[::-1])
            out.append(_arc(centre, r, phi0, math.pi / 2, step)[1:])
        return np.vstack(out)[:-1]
    # a free curve: a few waves of random amplitude along x
    length = size
    x = np.linspace(0.0, length, max(2, int(2 * length / step)))
    waves = rng.uniform(0.05, 0.2, 2) * size
    y = waves[0] * np.sin(2 * math.pi * x / length * rng.uniform(0.5, 1.5)) + \
        waves[1] * np.sin(2 * math.pi * x / length * rng.uniform(1.5, 2.5))
    return np.column_stack([x, y, np.zeros_like(x)])


def _line(a, b, step) -> np.ndarray:
    n = max(2, int(np.linalg.norm(b - a) / step) + 1)
    out = np.linspace(a, b, n)
    return np.column_stack([out, np.zeros(n)])


def _arc(centre, radius, phi0, sweep, step) -> np.ndarray:
    n = max(3, int(radius * sweep / step) + 1)
    phi = phi0 + np.linspace(0.0, sweep, n)
    return np.column_stack([centre[0] + radius * np.cos(phi), centre[1] + radius * np.sin(phi), np.zeros(n)])


def hand_recording(shape: str, *, size: float = 0.1, speed: float = 0.08, tolerance: float = 5e-4,
                   angular: float = math.radians(2.0), wobble: float = 0.0, jitter: float = 0.0,
                   tilt: float = 0.0, turn: float = 0.0, stops: int = 10, seed: int = 0,
                   bounded: bool = False) -> list[Sample]:
    """Samples of a hand following `shape` (see `centreline`) at `speed` m/s: `wobble` and
    `jitter` in tolerances (slow sway across the path, noise per sample), `tilt` in angular
    tolerances (the tool axis swaying), `turn` rad about the tool axis and a tilt of the same
    over the whole path, `stops` samples standing still at each end. `bounded`: the noise is
    uniform within its amplitude (a path that must stay one move), else normal."""
    rng = np.random.default_rng(seed)
    line = centreline(shape, size, rng)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    n = max(2, int(s[-1] / speed * RATE) + 1)
    at = np.linspace(0.0, s[-1], n)
    centre = np.column_stack([np.interp(at, s, line[:, k]) for k in range(3)])
    centre = np.vstack([np.repeat(centre[:1], stops, 0), centre, np.repeat(centre[-1:], stops, 0)])
    m = len(centre)
    t = np.arange(m) / RATE

    def noise(amplitude, size_):
        if amplitude <= 0:
            return np.zeros(size_)
        if bounded:
            return rng.uniform(-amplitude, amplitude, size_)
        return rng.normal(0.0, amplitude, size_)

    def sway(amplitude, dims):
        out = np.zeros((m, dims))
        if amplitude <= 0:
            return out
        for _ in range(2):
            f = rng.uniform(0.3, 2.0, dims)
            phase = rng.uniform(0.0, 2 * math.pi, dims)
            out += amplitude / 2 * np.sin(2 * math.pi * f * t[:, None] + phase)
        return out

    offsets = sway(wobble, 3) + noise(jitter, (m, 3))
    tilts = sway(tilt, 2) + noise(tilt / 4, (m, 2))
    if bounded:  # within a ball of the amplitudes, whatever the direction
        offsets = _clip(offsets, wobble + jitter)
        tilts = _clip(tilts, 1.25 * tilt)
    positions = centre + tolerance * offsets
    tilts = angular * tilts
    progress = np.linspace(0.0, 1.0, m)
    tcp = np.broadcast_to(np.eye(4), (m, 4, 4)).copy()
    tcp[:, :3, :3] = DOWN @ rotvec_to_matrix(np.column_stack([tilts[:, 0] + turn * progress / 2, tilts[:, 1],
                                                              turn * progress]))
    tcp[:, :3, 3] = positions
    return [Sample(float(t[k]), np.zeros(6), tcp[k]) for k in range(m)]


def _clip(v: np.ndarray, radius: float) -> np.ndarray:
    n = np.linalg.norm(v, axis=1, keepdims=True)
    return v * np.minimum(1.0, radius / np.maximum(n, 1e-300))


# -- an independent measure: the planner's own paths, densely sampled -----------------------------


def planner_paths(path):
    """The planner's geometry of every move of a `Simplified` (LinePath, ArcPath, SplinePath)."""
    from olp.motion.circ import ArcPath
    from olp.motion.lin import LinePath
    from olp.motion.spline import SplinePath

    tcps = [s.tcp for s in path.samples]
    at, out = 0, []
    for m in path.moves:
        if m.kind == "LIN":
            out.append(LinePath(tcps[at], tcps[m.targets[0]]))
        elif m.kind == "CIRC":
            out.append(ArcPath(tcps[at], tcps[m.targets[0]][:3, 3], tcps[m.targets[1]]))
        else:
            out.append(SplinePath(np.stack([tcps[at]] + [tcps[k] for k in m.targets])))
        at = m.targets[-1]
    return out


def measured_deviation(samples, path, tolerance: float, per_move: int = 6000) -> tuple[float, float]:
    """(m, rad): the largest distance of a recorded sample from the move that covers it (the
    samples from the move's start to its end) and the largest angle between a sample's tool
    axis and the nearest tool axis the move has within `tolerance` of the sample, less the
    angle the move turns between two of the `per_move` points of the planner's path that both
    are measured on by brute force (a point within the tolerance may lie between two of them)."""
    index = {id(s): k for k, s in enumerate(samples)}
    kept = [index[id(s)] for s in path.samples]
    positions = np.array([s.position for s in samples])
    axes = np.array([s.tcp[:3, 2] for s in samples])
    worst_p = worst_a = 0.0
    at = 0
    for move, geometry in zip(path.moves, planner_paths(path)):
        end = move.targets[-1]
        u = np.linspace(0.0, 1.0, per_move)
        p = geometry.positions(u)
        z = geometry.rotations(u)[:, :, 2]
        a, b = p[:-1], p[1:]
        ab = b - a
        for lo in range(kept[at], kept[end] + 1, 64):
            span = np.arange(lo, min(lo + 64, kept[end] + 1))
            q = positions[span][:, None, :]
            f = np.clip(np.einsum("kij,ij->ki", q - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300),
                        0.0, 1.0)
            d = np.linalg.norm(a + f[..., None] * ab - q, axis=2).min(axis=1)
            gap = np.linalg.norm(p - q, axis=2)
            angles = np.arccos(np.clip(axes[span] @ z.T, -1.0, 1.0))
            near = gap <= tolerance
            nearest = angles[np.arange(len(span)), np.argmin(gap, axis=1)]
            angle = np.where(near.any(axis=1), np.where(near, angles, np.inf).min(axis=1), nearest)
            worst_p = max(worst_p, float(d.max()))
            worst_a = max(worst_a, float(angle.max()) - geometry.angle / (per_move - 1))
        at = end
    return worst_p, worst_a
