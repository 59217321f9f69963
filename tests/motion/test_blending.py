"""Approximate positioning: corners are rounded inside their zones without stopping."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.motion import plan_instructions
from olp.program import Circ, JointTarget, Lin, Ptp

from .conftest import assert_tcp_speed_kept, assert_within_limits, nominal, offset_target

Q0 = nominal("kuka_kr6_r900_sixx")


def distance_to_segment(p, a, b):
    d = b - a
    u = np.clip((p - a) @ d / (d @ d), 0, 1)
    return np.linalg.norm(p - (a + u[:, None] * d), axis=1)


def corner_samples(traj, i):
    """Samples from where move i's blend starts to where move i + 1's ends."""
    seg_in = traj.segment(i + 1)
    return (traj.t >= seg_in.start) & (traj.t <= seg_in.end)


def test_lin_lin_corner_is_rounded_inside_the_zone_without_stopping(kr6):
    a = kr6.fk_matrix(Q0)[:3, 3]
    p1, p2 = offset_target(kr6, Q0, 0.15, 0, 0), offset_target(kr6, Q0, 0.15, 0.15, 0)
    moves = [Lin(p1, speed=0.3, zone=0.03), Lin(p2, speed=0.3)]
    traj = plan_instructions(kr6, moves, start=Q0)
    pos = traj.tcp_positions
    corner = p1.pose.p
    off_path = np.minimum(distance_to_segment(pos, a, corner), distance_to_segment(pos, corner, p2.pose.p)) > 1e-5
    assert off_path.any(), "the corner is not rounded"
    assert np.linalg.norm(pos[off_path] - corner, axis=1).max() <= 0.03 + 1e-6
    # the blend reaches within the zone the point where it leaves the first line
    assert np.linalg.norm(pos - corner, axis=1).min() > 0.001
    moving = (traj.t > 0.2) & (traj.t < traj.duration - 0.2)
    assert traj.tcp_speed[moving].min() > 0.1  # no stop at the corner
    assert traj.duration < plan_instructions(kr6, [Lin(p1, speed=0.3), Lin(p2, speed=0.3)], start=Q0).duration
    assert_within_limits(traj, kr6)
    assert_tcp_speed_kept(traj, moves)


def test_lin_circ_lin_blends_stay_in_their_zones(kr6):
    p1 = offset_target(kr6, Q0, 0.1, 0, 0)
    via, p2 = offset_target(kr6, Q0, 0.15, 0.05, 0), offset_target(kr6, Q0, 0.1, 0.1, 0)
    p3 = offset_target(kr6, Q0, 0.0, 0.1, 0)
    moves = [Lin(p1, speed=0.2, zone=0.02), Circ(via, p2, speed=0.1, zone=0.01), Lin(p3, speed=0.25)]
    traj = plan_instructions(kr6, moves, start=Q0)
    centre = (p1.pose.p + p2.pose.p) / 2
    pos = traj.tcp_positions
    on_line1 = distance_to_segment(pos, kr6.fk_matrix(Q0)[:3, 3], p1.pose.p) < 1e-5
    on_arc = (np.abs(np.linalg.norm(pos - centre, axis=1) - 0.05) < 1e-5) & (pos[:, 0] >= 0.1 + centre[0] - 0.1 - 1e-9)
    on_line2 = distance_to_segment(pos, p2.pose.p, p3.pose.p) < 1e-5
    elsewhere = ~(on_line1 | on_arc | on_line2)
    assert elsewhere.any()
    in_zone1 = np.linalg.norm(pos - p1.pose.p, axis=1) <= 0.02 + 1e-6
    in_zone2 = np.linalg.norm(pos - p2.pose.p, axis=1) <= 0.01 + 1e-6
    assert np.all(in_zone1[elsewhere] | in_zone2[elsewhere])
    assert in_zone1[elsewhere].any() and in_zone2[elsewhere].any()
    assert_within_limits(traj, kr6)
    assert_tcp_speed_kept(traj, moves)


def test_ptp_ptp_distance_zone_keeps_the_tcp_inside_and_keeps_moving(kr6):
    q1, q2 = Q0 + np.radians([30, 10, -10, 20, 10, 30]), Q0 + np.radians([60, 0, 0, 0, 20, 0])
    moves = [Ptp(JointTarget(tuple(q1)), zone=0.05), Ptp(JointTarget(tuple(q2)))]
    traj = plan_instructions(kr6, moves, start=Q0)
    corner = kr6.fk_matrix(q1)[:3, 3]
    # off both joint-space lines means inside the blend: the TCP is within the zone there
    def off_line(q, a, b):
        d = (b - a) / np.linalg.norm(b - a)
        r = q - a
        return np.linalg.norm(r - np.outer(r @ d, d), axis=1) > 1e-5
    blend = off_line(traj.q, Q0, q1) & off_line(traj.q, q1, q2)
    assert blend.any()
    assert np.linalg.norm(traj.tcp_positions[blend] - corner, axis=1).max() <= 0.05 + 1e-6
    assert np.linalg.norm(traj.qd[blend], axis=1).min() > 0.1
    assert_within_limits(traj, kr6)


def test_ptp_zone_fraction_blends_in_joint_space(kr6):
    q1, q2 = Q0 + np.radians([40, 0, 0, 0, 0, 0]), Q0 + np.radians([40, 20, 0, 0, 0, 0])
    stop = plan_instructions(kr6, [Ptp(JointTarget(tuple(q1))), Ptp(JointTarget(tuple(q2)))], start=Q0)
    traj = plan_instructions(kr6, [Ptp(JointTarget(tuple(q1)), zone_fraction=0.5), Ptp(JointTarget(tuple(q2)))],
                             start=Q0)
    assert traj.duration < stop.duration
    # the corner is cut: axis 2 starts before axis 1 arrives; the blend uses at most a quarter of each move
    started = traj.q[:, 1] > q1[1] + 1e-6
    assert traj.q[started, 0].min() < q1[0] - 1e-3
    assert traj.q[started, 0].min() >= q1[0] - 0.25 * np.radians(40) - 1e-9
    assert_within_limits(traj, kr6)


@pytest.mark.parametrize("first, second", [("lin", "ptp"), ("ptp", "lin")])
def test_lin_ptp_and_ptp_lin_blends(kr6, first, second):
    q_mid = Q0 + np.radians([20, 5, -5, 10, 10, 10])
    mid = offset_target(kr6, q_mid)
    end = offset_target(kr6, q_mid, 0.1, 0.05, 0)
    make = {"lin": lambda t, **kw: Lin(t, speed=0.3, **kw), "ptp": lambda t, **kw: Ptp(t, speed=0.8, **kw)}
    start_target = offset_target(kr6, Q0, 0.0, 0.0, 0.0)
    moves = [make[first](mid, zone=0.03), make[second](end)]
    q_start = Q0 if first == "ptp" else kr6.ik(kr6.fk_matrix(q_mid) @ np.eye(4), near=q_mid).best
    if first == "lin":  # start somewhere a line away from mid
        q_start = kr6.ik(offset_target(kr6, q_mid, -0.12, 0.05, 0.03).pose.matrix, near=q_mid).best
    del start_target
    traj = plan_instructions(kr6, moves, start=q_start)
    corner = mid.pose.p
    near = np.linalg.norm(traj.tcp_positions - corner, axis=1)
    seg = traj.segment(1)
    blend = (traj.t >= seg.start) & (traj.t <= seg.start + 0.5) & (near <= 0.03 + 1e-6)
    assert blend.any() and near.min() > 1e-4  # the corner point itself is not visited
    moving = (traj.t > 0.1) & (traj.t < traj.duration - 0.1)
    assert np.linalg.norm(traj.qd[moving], axis=1).min() > 0.01
    assert traj.tcp_positions[-1] == pytest.approx(end.pose.p, abs=1e-8)
    assert_within_limits(traj, kr6)
    assert_tcp_speed_kept(traj, moves)


def test_overlapping_zones_are_shrunk_with_a_warning(kr6):
    pts = [offset_target(kr6, Q0, 0.03, 0, 0), offset_target(kr6, Q0, 0.03, 0.03, 0),
           offset_target(kr6, Q0, 0.06, 0.03, 0)]
    moves = [Lin(p, speed=0.2, zone=0.05) for p in pts[:-1]] + [Lin(pts[-1], speed=0.2)]
    traj = plan_instructions(kr6, moves, start=Q0)
    shrunk = [w for w in traj.warnings if w.kind == "zone_shrunk"]
    assert len(shrunk) == 2 and all(w.details["radius"] <= 0.015 + 1e-9 for w in shrunk)
    assert {w.instruction for w in shrunk} == {0, 1}
    pos = traj.tcp_positions
    for w in shrunk:  # the corners stay inside the shrunk zones
        corner = pts[w.instruction].pose.p
        seg = traj.segment(w.instruction + 1)
        window = (traj.t >= seg.start) & (traj.t <= seg.start + 0.05)
        assert np.linalg.norm(pos[window] - corner, axis=1).min() < w.details["radius"]
    assert_within_limits(traj, kr6)
    assert_tcp_speed_kept(traj, moves)


@settings(max_examples=10, deadline=None)
@given(st.lists(st.tuples(st.floats(-0.1, 0.1), st.floats(-0.1, 0.1), st.floats(-0.05, 0.05)),
                min_size=2, max_size=4),
       st.floats(0.002, 0.05), st.floats(0.05, 0.5))
def test_random_lin_chains_keep_blends_in_their_zones(kr6, offsets, zone, speed):
    targets = [offset_target(kr6, Q0, *o) for o in offsets]
    moves = [Lin(t, speed=speed, zone=zone) for t in targets[:-1]] + [Lin(targets[-1], speed=speed)]
    try:
        traj = plan_instructions(kr6, moves, start=Q0)
    except Exception as err:  # only typed planning errors are acceptable
        from olp.motion import MotionError

        assert isinstance(err, MotionError)
        return
    radius = {w.instruction: w.details["radius"] for w in traj.warnings if w.kind == "zone_shrunk"}
    points = [kr6.fk_matrix(Q0)[:3, 3]] + [t.pose.p for t in targets]
    pos = traj.tcp_positions
    on_path = np.zeros(len(pos), dtype=bool)
    for a, b in zip(points[:-1], points[1:]):
        if np.linalg.norm(b - a) > 1e-9:
            on_path |= distance_to_segment(pos, a, b) < 1e-5
    inside = np.zeros(len(pos), dtype=bool)
    for i in range(len(moves) - 1):
        inside |= np.linalg.norm(pos - points[i + 1], axis=1) <= radius.get(i, zone) + 1e-6
    assert np.all(on_path | inside)
    assert_within_limits(traj, kr6)
    assert_tcp_speed_kept(traj, moves)


def test_trajectory_lists_its_blends(kr6):
    p1, p2, p3 = (offset_target(kr6, Q0, *o) for o in ((0.1, 0, 0), (0.1, 0.1, 0), (0.0, 0.1, 0)))
    moves = [Lin(p1, speed=0.3, zone=0.02), Lin(p2, speed=0.3, zone=0.02), Lin(p3, speed=0.3)]
    traj = plan_instructions(kr6, moves, start=Q0)
    assert [b.instruction for b in traj.blends] == [1, 2]
    for blend, corner in zip(traj.blends, (p1, p2)):
        inside = (traj.t >= blend.start) & (traj.t <= blend.end)
        d = np.linalg.norm(traj.tcp_positions[inside] - corner.pose.p, axis=1)
        assert d.max() <= 0.02 + 1e-6 and d.min() > 0.002
        assert traj.segment(blend.instruction).start == pytest.approx(blend.start)
