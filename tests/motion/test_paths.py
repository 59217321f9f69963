"""LIN, CIRC and SPLINE: every sample of the planned trajectory on the path, orientation by mode."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.geometry import quat_angle, quat_slerp, matrix_to_quat
from olp.geometry.rotations import axis_angle_to_matrix
from olp.motion import MotionError, plan_instructions
from olp.program import Circ, JointTarget, Lin, Spline
from olp.robot.library import load_robot

from .conftest import ROBOTS, assert_tcp_speed_kept, assert_within_limits, nominal, offset_target

ON_PATH = 1e-5  # m: 0.01 mm
ANGLE_TOL = 1e-5  # rad


def rotation_error(R, R_expected) -> np.ndarray:
    return quat_angle(matrix_to_quat(R), matrix_to_quat(R_expected))


def start_of(robot, name, perturb):
    return nominal(name) + np.asarray(perturb)


offsets = st.tuples(*[st.floats(-0.12, 0.12)] * 3).filter(lambda d: np.linalg.norm(d) > 0.02)
turns = st.tuples(*[st.floats(-0.4, 0.4)] * 3)
perturb = st.tuples(*[st.floats(-0.2, 0.2)] * 6)


@settings(max_examples=12, deadline=None)
@given(st.sampled_from(ROBOTS), perturb, offsets, turns, st.sampled_from(["slerp", "constant", "joint"]),
       st.floats(0.05, 1.0))
def test_random_lin_stays_on_the_line(name, jiggle, offset, turn, mode, speed):
    robot = load_robot(name)
    q0 = start_of(robot, name, jiggle)
    target = offset_target(robot, q0, *offset, rotvec=turn)
    lin = Lin(target, speed=speed, orientation=mode)
    try:
        traj = plan_instructions(robot, [lin], start=q0)
    except MotionError:
        return  # unreachable, singular or a limit: typed errors are the contract here
    p0, p1 = robot.fk_matrix(q0), target.pose.matrix
    a, b = p0[:3, 3], p1[:3, 3]
    d = (b - a) / np.linalg.norm(b - a)
    rel = traj.tcp_positions - a
    along = rel @ d
    off = np.linalg.norm(rel - np.outer(along, d), axis=1)
    assert off.max() < ON_PATH
    assert along.min() > -ON_PATH and along.max() < np.linalg.norm(b - a) + ON_PATH
    u = along / np.linalg.norm(b - a)
    R = traj.tcp[:, :3, :3]
    if mode == "slerp":  # position and orientation share the fraction: they finish together
        expected = quat_slerp(matrix_to_quat(p0[:3, :3]), matrix_to_quat(p1[:3, :3]), np.clip(u, 0, 1))
        assert quat_angle(matrix_to_quat(R), expected).max() < ANGLE_TOL
    elif mode == "constant":
        assert rotation_error(R, p0[:3, :3]).max() < ANGLE_TOL
    else:  # the wrist axes move linearly with the path fraction
        q_end = traj.q[-1]
        expected = q0[3:] + np.clip(u, 0, 1)[:, None] * (q_end[3:] - q0[3:])
        assert np.abs(traj.q[:, 3:] - expected).max() < 1e-4
    if mode != "constant":
        assert rotation_error(R[-1:], p1[:3, :3])[0] < 1e-6
    assert traj.tcp_positions[-1] == pytest.approx(b, abs=1e-8)
    assert_within_limits(traj, robot)
    assert_tcp_speed_kept(traj, [lin])


@settings(max_examples=12, deadline=None)
@given(st.sampled_from(ROBOTS), perturb, offsets, offsets, turns, st.sampled_from(["slerp", "constant"]),
       st.sampled_from([None, 0.6, 1.0, -0.8]))
def test_random_circ_stays_on_the_arc(name, jiggle, via_off, end_off, turn, mode, factor):
    robot = load_robot(name)
    q0 = start_of(robot, name, jiggle)
    via = offset_target(robot, q0, *via_off)
    end = offset_target(robot, q0, *end_off, rotvec=turn)
    a = robot.fk_matrix(q0)
    try:
        from olp.geometry import circle_through_points

        circle = circle_through_points(a[:3, 3], via.pose.p, end.pose.p)
    except ValueError:
        return
    angle = None if factor is None else factor * circle.sweep
    circ = Circ(via, end, speed=0.1, orientation=mode, angle=angle)
    try:
        traj = plan_instructions(robot, [circ], start=q0)
    except MotionError:
        return
    c, n = np.asarray(circle.center), np.asarray(circle.normal)
    rel = traj.tcp_positions - c
    assert np.abs(rel @ n).max() < ON_PATH
    assert np.abs(np.linalg.norm(rel, axis=1) - circle.radius).max() < ON_PATH
    sweep = circle.sweep if angle is None else angle
    phi = np.arctan2(rel @ np.asarray(circle.v), rel @ np.asarray(circle.u))
    phi = np.unwrap(np.where(phi < -1e-9 if sweep > 0 else phi > 1e-9, phi + np.sign(sweep) * 2 * np.pi, phi))
    frac = np.clip(phi / sweep, 0, 1)
    assert phi[-1] == pytest.approx(sweep, abs=1e-6)
    R = traj.tcp[:, :3, :3]
    if mode == "slerp":
        expected = quat_slerp(matrix_to_quat(a[:3, :3]), end.pose.q, frac)
        assert quat_angle(matrix_to_quat(R), expected).max() < ANGLE_TOL
    else:  # constant relative to the path: turned with the arc about its normal
        expected = axis_angle_to_matrix(n, frac * sweep) @ a[:3, :3]
        assert rotation_error(R, expected).max() < ANGLE_TOL
    assert_within_limits(traj, robot)
    assert_tcp_speed_kept(traj, [circ])


def test_circ_with_circle_angle_stops_before_and_goes_past_the_target(kr6):
    q0 = nominal("kuka_kr6_r900_sixx")
    via, end = offset_target(kr6, q0, 0.05, 0.05), offset_target(kr6, q0, 0.1, 0.0)
    full = plan_instructions(kr6, [Circ(via, end, speed=0.1)], start=q0)
    assert full.tcp_positions[-1] == pytest.approx(end.pose.p, abs=1e-8)
    assert full.tcp_positions[:, 1].max() == pytest.approx(0.05, abs=1e-4)  # a half circle of r = 5 cm
    half = plan_instructions(kr6, [Circ(via, end, speed=0.1, angle=np.pi / 2)], start=q0)
    assert half.tcp_positions[-1] - kr6.fk_matrix(q0)[:3, 3] == pytest.approx([0.05, 0.05, 0.0], abs=1e-8)
    more = plan_instructions(kr6, [Circ(via, end, speed=0.1, angle=1.5 * np.pi)], start=q0)
    assert more.tcp_positions[-1] - kr6.fk_matrix(q0)[:3, 3] == pytest.approx([0.05, -0.05, 0.0], abs=1e-8)
    assert more.duration > full.duration > half.duration


def test_tcp_speed_is_flat_at_the_programmed_speed_on_a_long_lin(kr6):
    q0 = nominal("kuka_kr6_r900_sixx")
    lin = Lin(offset_target(kr6, q0, 0.0, 0.3, 0.0), speed=0.25, acceleration=2.0)
    traj = plan_instructions(kr6, [lin], start=q0)
    speed = traj.tcp_speed
    cruise = speed > 0.2
    assert speed[cruise].max() == pytest.approx(0.25, rel=1e-3)
    t_ramp = 0.25 / 2.0  # the lecture's t_a = v / a
    assert traj.duration == pytest.approx(0.3 / 0.25 + t_ramp, rel=0.01)  # t_e = s / v + t_a
    flat = (traj.t > t_ramp + 0.02) & (traj.t < traj.duration - t_ramp - 0.02)
    assert np.abs(speed[flat] - 0.25).max() < 1e-3


def test_spline_passes_through_its_points_on_a_smooth_curve(kr6):
    q0 = nominal("kuka_kr6_r900_sixx")
    pts = [offset_target(kr6, q0, 0.05, 0.05, 0.0), offset_target(kr6, q0, 0.1, 0.0, 0.02, rotvec=(0, 0, 0.2)),
           offset_target(kr6, q0, 0.15, -0.05, 0.0)]
    spline = Spline(tuple(pts), speed=0.2)
    traj = plan_instructions(kr6, [spline], start=q0)
    for p in pts:  # the sampled path comes within one sample step of every point
        assert np.linalg.norm(traj.tcp_positions - p.pose.p, axis=1).min() < 0.2 * 0.004
    assert traj.tcp_positions[-1] == pytest.approx(pts[-1].pose.p, abs=1e-8)
    assert rotation_error(traj.tcp[-1:, :3, :3], pts[-1].pose.rotation)[0] < 1e-6
    # smooth: the direction of motion turns gradually (no corner at the supporting points)
    v = np.diff(traj.tcp_positions, axis=0)
    moving = np.linalg.norm(v, axis=1) > 1e-5
    d = v[moving] / np.linalg.norm(v[moving], axis=1, keepdims=True)
    assert np.arccos(np.clip(np.sum(d[1:] * d[:-1], axis=1), -1, 1)).max() < np.radians(3)
    assert_within_limits(traj, kr6)
    assert_tcp_speed_kept(traj, [spline])


def test_lin_to_a_point_taught_in_another_configuration_keeps_its_own_and_warns(kr6):
    q0 = np.radians([0, -90, 90, 30, 45, 20])
    flipped = kr6.ik(kr6.fk_matrix(q0 + 0.05)).solutions
    other = next(q for q in flipped if kr6.branch(q) != kr6.branch(q0))
    traj = plan_instructions(kr6, [Lin(JointTarget(tuple(other)), speed=0.1)], start=q0)
    assert kr6.branch(traj.q[-1]) == kr6.branch(q0)  # as a controller does: S/T ignored on LIN
    assert traj.tcp[-1] == pytest.approx(kr6.fk_matrix(other), abs=1e-8)
    (warning,) = [w for w in traj.warnings if w.kind == "configuration_differs"]
    assert warning.instruction == 0


@pytest.mark.parametrize("name", ["kuka_kr6_r900_sixx", "ur5e"])
def test_lin_through_the_wrist_singularity_is_an_error(name):
    from olp.motion import MotionOptions, PathChecks, SingularityOnPath, ConfigurationChange

    robot = load_robot(name)
    q0 = np.radians([0, -90, 90, 10, 5, 20]) if name != "ur5e" else np.radians([0, -100, 100, -90, 5, 0])
    q1 = q0.copy()
    q1[4] = -q0[4]  # the same arm, the wrist bent the other way: the line passes axis 5 = 0
    lin = Lin(offset_target(robot, q1), speed=0.1)
    with pytest.raises(SingularityOnPath) as err:
        plan_instructions(robot, [lin], start=q0)
    assert err.value.instruction == 0 and 0.3 < err.value.fraction < 0.7
    assert "wrist" in err.value.message
    if name == "ur5e":
        return
    # without the singularity check, following the nearest solution flips the wrist
    blind = MotionOptions(checks=PathChecks(wrist=0.0, shoulder=0.0, elbow=0.0, max_step=10.0))
    with pytest.raises(ConfigurationChange):
        plan_instructions(robot, [lin], start=q0, options=blind)


@settings(max_examples=6, deadline=None)
@given(perturb, offsets, turns)
def test_lines_stay_straight_with_a_long_tool(jiggle, offset, turn):
    """The TCP 300 mm out on a tilted torch: joint interpolation errors grow with the lever arm."""
    from olp.geometry import Pose
    from olp.motion import TargetResolver

    robot = load_robot("kuka_kr6_r900_sixx")
    torch = Pose.from_kuka_abc(0, 50, 300, 0, -30, 0)
    q0 = start_of(robot, "kuka_kr6_r900_sixx", jiggle)
    target = offset_target(robot, q0, *offset, rotvec=turn, tool=torch.matrix)
    lin = Lin(target, speed=0.5, tool="torch")
    try:
        traj = plan_instructions(robot, [lin], start=q0, resolver=TargetResolver(robot, tools={"torch": torch}))
    except MotionError:
        return
    a, b = (robot.fk_matrix(q0) @ torch.matrix)[:3, 3], target.pose.p
    d = (b - a) / np.linalg.norm(b - a)
    rel = traj.tcp_positions - a
    assert np.linalg.norm(rel - np.outer(rel @ d, d), axis=1).max() < ON_PATH
    assert traj.tcp[-1] == pytest.approx(target.pose.matrix, abs=1e-8)


@pytest.mark.parametrize("kind", ["natural", "clamped", "bezier"])
def test_spline_kinds_pass_their_points(kr6, kind):
    from olp.motion import MotionOptions

    q0 = nominal("kuka_kr6_r900_sixx")
    pts = [offset_target(kr6, q0, 0.05, 0.05, 0.0), offset_target(kr6, q0, 0.1, 0.0, 0.02),
           offset_target(kr6, q0, 0.15, -0.05, 0.0)]
    options = MotionOptions(spline=kind, bezier_tau=1.3 if kind == "bezier" else 1.0)
    spline = Spline(tuple(pts), speed=0.2)
    traj = plan_instructions(kr6, [spline], start=q0, options=options)
    for p in pts:
        assert np.linalg.norm(traj.tcp_positions - p.pose.p, axis=1).min() < 0.2 * 0.004
    assert_within_limits(traj, kr6)
    assert_tcp_speed_kept(traj, [spline])


def test_circ_with_joint_interpolated_orientation_keeps_the_arc(kr6):
    q0 = nominal("kuka_kr6_r900_sixx")
    via, end = offset_target(kr6, q0, 0.05, 0.05), offset_target(kr6, q0, 0.1, 0.0, rotvec=(0, 0, 0.6))
    traj = plan_instructions(kr6, [Circ(via, end, speed=0.1, orientation="joint")], start=q0)
    centre = kr6.fk_matrix(q0)[:3, 3] + [0.05, 0.0, 0.0]
    assert np.abs(np.linalg.norm(traj.tcp_positions - centre, axis=1) - 0.05).max() < ON_PATH
    assert traj.tcp[-1] == pytest.approx(end.pose.matrix, abs=1e-7)  # orientation arrives too
    # the wrist axes move in proportion to the swept angle
    rel = traj.tcp_positions - centre
    phi = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    frac = (phi - phi[0]) / (phi[-1] - phi[0])
    expected = q0[3:] + frac[:, None] * (traj.q[-1, 3:] - q0[3:])
    assert np.abs(traj.q[:, 3:] - expected).max() < 1e-4
