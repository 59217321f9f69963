"""Cell.express with external axes: frames on a positioner are where its axes put them, the same
as the kinematic tree's frame matrices; a pose expressed there and back is the pose again."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from olp.cell.model import Cell, Frame, Mechanism, RobotPlacement
from olp.geometry import Pose

CELL = Cell("express", robots=(RobotPlacement("r1", "kuka_kr16_2", external=("positioner1",)),),
            mechanisms=(Mechanism("positioner1", "positioner_2axis", Pose.from_kuka_abc(1050, -250, 0, 180, 0, 0)),),
            frames=(Frame("plate", Pose.from_kuka_abc(0, 0, 200, 0, 0, 0), parent="positioner1"),
                    Frame("seam", Pose.from_kuka_abc(100, 20, 50, 30, 10, -5), parent="plate"),
                    Frame("table", Pose.from_kuka_abc(-400, 900, 700, 90, 0, 0))))
TREE = CELL.kinematics()

mm = st.floats(-1500, 1500)
deg = st.floats(-170, 170)
poses = st.builds(Pose.from_kuka_abc, mm, mm, mm, deg, st.floats(-85, 85), deg)
axis_values = st.tuples(st.floats(-math.pi / 2, math.pi / 2), st.floats(-math.pi, math.pi))
frames = st.sampled_from(["world", "plate", "seam", "table", "positioner1"])


def _close(a: Pose, b: Pose) -> bool:
    return np.allclose(a.matrix, b.matrix, atol=1e-9)


@settings(max_examples=40, deadline=None)
@given(poses, frames, frames, axis_values)
def test_express_is_the_tree_s_frames_at_the_axes(pose, frame, given_in, ext):
    axes = TREE.axes_of("r1", ext)
    want = np.linalg.inv(TREE.frame_matrix(frame, axes)) @ TREE.frame_matrix(given_in, axes) @ pose.matrix
    got = CELL.express(pose, frame, given_in, axes, tree=TREE)
    assert np.allclose(got.matrix, want, atol=1e-9)
    assert _close(CELL.express(pose, frame, given_in, axes), got)  # the tree built per call: the same


@settings(max_examples=40, deadline=None)
@given(poses, frames, frames, axis_values)
def test_there_and_back_is_the_pose(pose, frame, given_in, ext):
    axes = TREE.axes_of("r1", ext)
    there = CELL.express(pose, frame, given_in, axes, tree=TREE)
    assert _close(CELL.express(there, given_in, frame, axes, tree=TREE), pose)


def test_frames_on_the_positioner_turn_and_the_others_do_not():
    pose = Pose.from_kuka_abc(10, 20, 30, 0, 0, 0)
    turned = TREE.axes_of("r1", np.radians([40, 75]))
    home = TREE.axes_of("r1", TREE.home_external("r1"))
    assert _close(CELL.express(pose, "seam"), CELL.express(pose, "seam", axes=home))
    assert not _close(CELL.express(pose, "seam", axes=turned), CELL.express(pose, "seam"))
    assert _close(CELL.express(pose, "table", axes=turned), CELL.express(pose, "table"))
    # both on the positioner: their relation is the same at any axis values
    assert _close(CELL.express(pose, "seam", "plate", turned), CELL.express(pose, "seam", "plate"))


# -- the robot base: a robot's name stands for its base, on its track where the axes put it ----------

ON_TRACK = Cell("express_track",
                robots=(RobotPlacement("r1", "abb_irb2600", Pose.from_kuka_abc(0, 0, 150, 90, 0, 0), on="track1"),),
                mechanisms=(Mechanism("track1", "linear_track_4m", Pose.from_kuka_abc(200, -300, 0, 30, 0, 0)),),
                frames=(Frame("station", Pose.from_kuka_abc(1500, 700, 600, -45, 0, 0)),))
ON_TRACK_TREE = ON_TRACK.kinematics()
track_frames = st.sampled_from(["world", "station", "track1", "r1"])


def _world(tree, name: str, axes) -> np.ndarray:
    return tree.robot_base(name, axes) if name == "r1" else tree.frame_matrix(name, axes)


@settings(max_examples=40, deadline=None)
@given(poses, track_frames, track_frames, st.floats(0.0, 4.0))
def test_the_robot_base_on_its_track_is_where_the_track_puts_it(pose, frame, given_in, travel):
    axes = ON_TRACK_TREE.axes_of("r1", [travel])
    want = np.linalg.inv(_world(ON_TRACK_TREE, frame, axes)) @ _world(ON_TRACK_TREE, given_in, axes) @ pose.matrix
    got = ON_TRACK.express(pose, frame, given_in, axes, tree=ON_TRACK_TREE)
    assert np.allclose(got.matrix, want, atol=1e-9)
    assert _close(ON_TRACK.express(pose, frame, given_in, axes), got)  # the tree built per call: the same
    assert _close(ON_TRACK.express(got, given_in, frame, axes, tree=ON_TRACK_TREE), pose)


def test_a_tcp_in_the_robot_base_follows_the_track_and_a_robot_off_a_track_stands_on_its_base():
    tcp = Pose.from_kuka_abc(900, 100, 700, 0, 180, 0)  # as the arm's forward kinematics gives it
    home = ON_TRACK.express(tcp, "world", "r1")
    moved = ON_TRACK.express(tcp, "world", "r1", ON_TRACK_TREE.axes_of("r1", [2.5]))
    shift = ON_TRACK_TREE.robot_base("r1", ON_TRACK_TREE.axes_of("r1", [2.5]))[:3, 3] - \
        ON_TRACK_TREE.robot_base("r1")[:3, 3]
    assert np.isclose(np.linalg.norm(shift), 2.5)
    assert np.allclose(np.array(moved.position) - home.position, shift, atol=1e-9)
    # the arm on the positioner cell stands on its placement's base whatever the positioner does
    base = CELL.robot("r1").base
    turned = TREE.axes_of("r1", np.radians([40, 75]))
    assert _close(CELL.express(tcp, "world", "r1", turned), base @ tcp)
    assert _close(CELL.express(tcp, "r1"), base.inv() @ tcp)
