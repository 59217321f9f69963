"""A recorded hand path simplified into moves keeps its tolerance: every recorded sample lies
within the position tolerance of the move that covers it and the move's tool axis comes within
the orientation tolerance of the sample's, measured on the planner's own paths by brute force;
a straight stretch is one LIN, an arc one CIRC, however the hand shook."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.geometry import rotvec_to_matrix
from olp.teach.recording import Sample, moving_samples, path_deviation, simplify
from olp.teach.tolerance import Slerp, arc_deviations, line_deviations
from tests.teach.hand_paths import DOWN, hand_recording, measured_deviation

MM = 1e-3
DEG = math.radians(1.0)
tolerances = st.floats(0.1 * MM, 3.0 * MM)
angulars = st.floats(0.5 * DEG, 5.0 * DEG)
seeds = st.integers(0, 2 ** 16)


def covered(samples, path) -> list[int]:
    """The kept samples' indices among all samples."""
    index = {id(s): k for k, s in enumerate(samples)}
    return [index[id(s)] for s in path.samples]


shapes = st.sampled_from(["line", "arc", "square", "free"])
hands = dict(tolerance=tolerances, angular=angulars, size=st.floats(0.02, 0.06), speed=st.floats(0.05, 0.15),
             wobble=st.floats(0.0, 2.0), jitter=st.floats(0.0, 0.5), tilt=st.floats(0.0, 1.5),
             turn=st.floats(-0.5, 0.5), seed=seeds)


@settings(max_examples=8, deadline=None)
@given(shape=shapes, motion=st.sampled_from(["auto", "auto", "lin"]), **hands)
def test_every_recorded_sample_stays_within_the_tolerances(shape, motion, tolerance, angular, **hand):
    samples = hand_recording(shape, tolerance=tolerance, angular=angular, **hand)
    path = simplify(samples, tolerance, angular, motion=motion)
    holds_the_tolerances(samples, path, tolerance, angular)
    if motion == "lin":
        assert set(path.kinds()) == {"LIN"}


@settings(max_examples=4, deadline=None)
@given(shape=shapes, **hands)
def test_splines_too(shape, tolerance, angular, **hand):
    samples = hand_recording(shape, tolerance=tolerance, angular=angular, **hand)
    holds_the_tolerances(samples, simplify(samples, tolerance, angular, motion="spline"), tolerance, angular)


def holds_the_tolerances(samples, path, tolerance, angular) -> None:
    assert path.deviation <= tolerance and path.angular_deviation <= angular
    # the same on the planner's paths, by brute force on 1000 points a move: their chords are
    # within 1e-3 tolerances of a LIN or CIRC, 1e-2 of a SPLINE round a hand's corner
    slack = 1e-2 if "SPLINE" in path.kinds() else 1e-3
    distance, angle = measured_deviation(samples, path, tolerance, per_move=1000)
    assert distance <= tolerance * (1 + slack), (distance / tolerance, path.kinds())
    assert angle <= angular * (1 + 1e-9), (angle / angular, path.kinds())
    assert abs(path.deviation - distance) <= slack * tolerance  # what the panel shows
    # the moves run forward over the kept samples, from the first to the last recorded one
    ends = [m.targets[-1] for m in path.moves]
    assert ends == sorted(set(ends)) and ends[-1] == len(path.samples) - 1
    assert path.samples[0] is samples[0] and path.samples[-1] is samples[-1]


@settings(max_examples=15, deadline=None)
@given(tolerance=tolerances, angular=angulars, size=st.floats(0.02, 0.25), speed=st.floats(0.02, 0.2),
       noise=st.floats(0.0, 0.4), sway=st.floats(0.0, 1.0), tilt=st.floats(0.0, 0.4),
       stops=st.integers(0, 20), seed=seeds)
def test_a_straight_push_however_shaky_is_one_lin(tolerance, angular, size, speed, noise, sway, tilt, stops, seed):
    # every sample within 0.4 tolerances of the line (and 0.5 angular of the tool axis): the
    # chord between the first and the last sample holds them all
    samples = hand_recording("line", size=size, speed=speed, tolerance=tolerance, angular=angular, jitter=noise,
                             wobble=sway * (0.4 - noise), tilt=tilt, stops=stops, seed=seed, bounded=True)
    path = simplify(samples, tolerance, angular)
    assert path.kinds() == ["LIN"]
    assert path.deviation <= tolerance and path.angular_deviation <= angular


@settings(max_examples=15, deadline=None)
@given(tolerance=tolerances, angular=angulars, radius=st.floats(0.03, 0.15), speed=st.floats(0.02, 0.2),
       noise=st.floats(0.0, 0.2), tilt=st.floats(0.0, 0.4), stops=st.integers(0, 20), seed=seeds)
def test_an_arc_however_shaky_is_one_circ(tolerance, angular, radius, speed, noise, tilt, stops, seed):
    # 45 to 115 degrees round, every sample within 0.2 tolerances of the circle
    samples = hand_recording("arc", size=radius, speed=speed, tolerance=tolerance, angular=angular, jitter=noise,
                             tilt=tilt, stops=stops, seed=seed, bounded=True)
    path = simplify(samples, tolerance, angular)
    assert path.kinds() == ["CIRC"]
    assert path.deviation <= tolerance


def test_the_samples_where_the_hand_stood_count_too():
    # the fitting leaves out samples closer than a tenth of the tolerance to the last one kept;
    # they are measured all the same
    tolerance, angular = 0.5 * MM, 2 * DEG
    samples = hand_recording("square", size=0.05, tolerance=tolerance, angular=angular, wobble=0.3, jitter=0.01,
                             stops=40, seed=3)
    assert len(moving_samples(samples, tolerance, angular)) < len(samples) - 40
    path = simplify(samples, tolerance, angular)
    distance, angle = measured_deviation(samples, path, tolerance, per_move=1000)
    assert distance <= tolerance * (1 + 1e-3) and angle <= angular
    positions = np.array([s.position for s in samples])
    assert path_deviation(positions, np.array([s.position for s in path.samples]), path.moves) <= distance


def test_a_hand_that_leaves_the_line_gets_a_second_move():
    # a straight push that swerves 3 tolerances sideways halfway and comes back: one LIN cannot
    # hold the samples there
    tolerance, angular = 0.5 * MM, 2 * DEG
    samples = hand_recording("line", size=0.1, tolerance=tolerance, angular=angular, stops=5, seed=1)
    start, end = samples[0].position, samples[-1].position
    axis = (end - start) / np.linalg.norm(end - start)
    side = np.cross(axis, (0.0, 0.0, 1.0))
    side /= np.linalg.norm(side)
    n = len(samples)
    for k, s in enumerate(samples):
        s.tcp[:3, 3] += 3 * tolerance * side * math.exp(-((k - n / 2) / (n / 12)) ** 2)
    path = simplify(samples, tolerance, angular)
    assert len(path.moves) >= 2
    assert measured_deviation(samples, path, tolerance, per_move=1000)[0] <= tolerance * (1 + 1e-3)


def test_turning_the_tool_on_the_spot():
    # the TCP stands (within a tenth of the tolerance), the tool axis tilts 20 degrees in 2 s:
    # one LIN, its slerp passes every recorded orientation
    tolerance, angular = 0.5 * MM, 2 * DEG
    rng = np.random.default_rng(2)
    samples = []
    for k in range(101):
        tcp = np.eye(4)
        tcp[:3, :3] = DOWN @ rotvec_to_matrix((math.radians(20.0) * k / 100, 0.0, 0.0))
        tcp[:3, 3] = (0.4, 0.1, 0.3) + rng.uniform(-0.02, 0.02, 3) * tolerance
        samples.append(Sample(k / 50, np.zeros(6), tcp))
    path = simplify(samples, tolerance, angular)
    assert path.kinds() == ["LIN"]
    assert path.deviation <= tolerance and path.angular_deviation <= angular
    assert measured_deviation(samples, path, tolerance, per_move=1000)[1] <= angular


def test_exact_line_and_arc_measures_match_brute_force():
    rng = np.random.default_rng(4)
    tolerance = 1 * MM
    start, end, via = np.eye(4), np.eye(4), np.eye(4)
    end[:3, :3] = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], float)  # 90 deg about x
    end[:3, 3] = (0.05, 0.05, 0.0)
    via[:3, 3] = (0.05 * (1 - math.cos(math.pi / 4)), 0.05 * math.sin(math.pi / 4), 0.0)
    points = rng.uniform(-0.002, 0.052, (200, 3)) * (1, 1, 0.02)
    axes = rng.normal(size=(200, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    from olp.motion.circ import ArcPath
    from olp.motion.lin import LinePath

    u = np.linspace(0.0, 1.0, 4001)
    turned = LinePath(start, end).rotations(u)[:, :, 2]
    assert np.allclose(Slerp(start[:3, :3], end[:3, :3]).axes(u), turned, atol=1e-12)  # the planner's slerp
    for measure, path in ((lambda: line_deviations(start, end, points, axes, tolerance), LinePath(start, end)),
                          (lambda: arc_deviations(start, via, end, points, axes, tolerance),
                           ArcPath(start, via[:3, 3], end))):
        distance, angle = measure()
        p, z = path.positions(u), path.rotations(u)[:, :, 2]
        gap = np.linalg.norm(points[:, None] - p[None], axis=2)
        assert np.allclose(distance, gap.min(axis=1), atol=1e-6)
        cos = np.where(gap <= tolerance, axes @ z.T, -2.0).max(axis=1)
        inside = gap.min(axis=1) <= tolerance * 0.999
        brute = np.arccos(np.clip(cos[inside], -1, 1))
        assert np.all(angle[inside] <= brute + 1e-9) and np.allclose(angle[inside], brute, atol=1e-3)


def test_a_steady_square_is_its_four_sides_and_corners():
    samples = hand_recording("square", size=0.05, seed=5)  # corners rounded to 8.5 mm
    path = simplify(samples)
    assert path.kinds() == ["LIN", "CIRC"] * 4
