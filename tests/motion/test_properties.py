"""Property tests: random programs on every robot never exceed a limit and end where they should."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from olp.geometry import Pose
from olp.motion import MotionError, plan_instructions
from olp.program import CartesianTarget, Circ, JointTarget, Lin, Ptp, Wait
from olp.robot.library import load_robot

from .conftest import ROBOTS, assert_tcp_speed_kept, assert_within_limits, nominal

small = st.floats(-1.0, 1.0)
zones = st.one_of(st.none(), st.floats(0.001, 0.05))


@st.composite
def programs(draw, name: str):
    """A start configuration and 2..5 moves to nearby targets (joint offsets up to ~0.3 rad)."""
    robot = load_robot(name)
    q = nominal(name) + np.array(draw(st.tuples(*[st.floats(-0.25, 0.25)] * 6)))
    start = q.copy()
    moves = []
    for _ in range(draw(st.integers(2, 5))):
        step = np.array(draw(st.tuples(*[small] * 6))) * np.array([0.3, 0.2, 0.2, 0.4, 0.3, 0.4])
        q_next = np.clip(q + step, robot.lower + 0.2, robot.upper - 0.2)
        pose = Pose.from_matrix(robot.fk_matrix(q_next))
        kind = draw(st.sampled_from(["ptp", "ptp_pose", "lin", "circ", "wait"]))
        zone = draw(zones)
        if kind == "ptp":
            if draw(st.booleans()):
                moves.append(Ptp(JointTarget(tuple(q_next)), speed=draw(st.floats(0.2, 1.0)), zone=zone))
            else:
                moves.append(Ptp(JointTarget(tuple(q_next)), speed=draw(st.floats(0.2, 1.0)),
                                 zone_fraction=draw(st.floats(0.0, 1.0))))
        elif kind == "ptp_pose":
            moves.append(Ptp(CartesianTarget(pose, joints_hint=tuple(q_next)), zone=zone))
        elif kind == "lin":
            moves.append(Lin(CartesianTarget(pose), speed=draw(st.floats(0.05, 1.0)), zone=zone,
                             orientation=draw(st.sampled_from(["slerp", "constant", "slerp"]))))
        elif kind == "circ":
            q_via = q + 0.5 * step + np.array(draw(st.tuples(*[st.floats(-0.05, 0.05)] * 6)))
            via = CartesianTarget(Pose.from_matrix(robot.fk_matrix(q_via)))
            moves.append(Circ(via, CartesianTarget(pose), speed=draw(st.floats(0.05, 0.5)), zone=zone))
        else:
            moves.append(Wait(draw(st.floats(0.0, 0.3))))
            continue
        q = q_next
    return robot, start, moves


@pytest.mark.parametrize("name", ROBOTS)
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_random_programs_keep_every_limit(name, data):
    robot, start, moves = data.draw(programs(name))
    try:
        traj = plan_instructions(robot, moves, start=start)
    except MotionError as err:  # a typed error, located at an instruction of the program
        assert err.instruction is not None and 0 <= err.instruction < len(moves)
        return
    assert np.all(np.diff(traj.t) > 0) and traj.t[0] == 0.0
    assert np.all(np.diff(traj.instruction) >= 0)
    assert_within_limits(traj, robot)
    assert_tcp_speed_kept(traj, moves)
    assert np.allclose(traj.qd[[0, -1]], 0.0) and np.allclose(traj.qdd[-1], 0.0)
    waits = sum(m.seconds for m in moves if isinstance(m, Wait))
    assert traj.duration >= waits - 1e-9
    last = ([m for m in moves if not isinstance(m, Wait)] or [None])[-1]
    if isinstance(last, Ptp) and isinstance(last.target, JointTarget):
        assert np.allclose(traj.q[-1], last.target.joints, atol=1e-9)
    elif isinstance(last, (Lin, Circ)) and last.orientation == "slerp":
        assert np.allclose(traj.tcp[-1], last.target.pose.matrix, atol=1e-7)
    for seg in traj.segments:
        assert seg.start <= seg.end + 1e-12
