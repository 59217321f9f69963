"""KUKA S/T and ABB cf for known configurations, including axes exactly at 0 and +-90 deg."""

from __future__ import annotations

import numpy as np
import pytest

from olp.robot.configuration import AbbConfData, Branch, KukaStatusTurn, branch_from_abb_cfx, branch_from_kuka_status
from olp.robot.library import load_robot

KR6 = "kuka_kr6_r900_sixx"


def flags(name, axes):
    robot = load_robot(name)
    return robot.config_flags(robot.from_controller_deg(axes))


@pytest.mark.parametrize("axes, s, t", [
    ([0, -90, 90, 0, 0, 0], 2, 0b000010),      # home: basic area, A3 beyond stretched, A5 = 0 counts positive
    ([0, -90, 90, 0, 45, 0], 2, 0b000010),
    ([0, -90, 90, 0, -45, 0], 6, 0b010010),    # wrist flip sets S bit 2 and T bit 4
    ([-30, -90, 90, -10, 20, -5], 2, 0b101011),
    ([0, -45, -20, 0, 45, 0], 0, 0b000110),    # A3 below the stretched angle (+4.76 deg): bit 1 clear
    ([0, -90, 4.76, 0, 45, 0], 0, 0b000010),
    ([0, -90, 4.77, 0, 45, 0], 2, 0b000010),
    ([0, -130, 20, 0, 45, 0], 3, 0b000010),    # wrist centre behind A1 (overhead): bit 0
    ([90, -90, 90, -90, 90, -90], 2, 0b101010),
    ([-90, -90, 90, 90, -90, 90], 6, 0b010011),
])
def test_kuka_status_turn(axes, s, t):
    assert flags(KR6, axes).kuka == KukaStatusTurn(s, t)


def test_kuka_turn_bits_exactly_at_zero_and_180():
    # T bit i is set only for a strictly negative axis value.
    assert flags(KR6, [0, -90, 90, 0, 0, 0]).kuka.t == 0b000010
    assert flags(KR6, [0, -90, 90, 180, 30, -180]).kuka.t == 0b100010
    assert flags(KR6, [0, -90, 90, -180, 30, 180]).kuka.t == 0b001010


def test_kuka_elbow_switch_angle_is_derived_from_the_link_offset():
    robot = load_robot(KR6)
    switch = np.degrees(-robot.opw.elbow_stretched)
    assert switch == pytest.approx(np.degrees(np.arctan2(0.035, 0.420)), abs=1e-9)
    assert switch == pytest.approx(4.76, abs=0.01)


@pytest.mark.parametrize("axes, cf", [
    ([0, 0, 0, 0, 30, 0], (0, 0, 0, 0)),
    ([90, 0, 0, 90, 30, 90], (1, 1, 1, 0)),        # exactly 90 deg is the start of quadrant 1
    ([-90, 0, 0, -90, 30, -90], (-1, -1, -1, 0)),  # exactly -90 deg still in quadrant -1
    ([-90.001, 0, 0, -180, 30, -180], (-2, -2, -2, 0)),
    ([45, 0, 0, 135, -30, 300], (0, 1, 3, 1)),     # axis 6 beyond 270 deg: cf6 = 3; axis 5 < 0: cfx bit 0
    ([0, 30, -90, 0, 30, 0], (0, 0, 0, 2)),         # elbow below stretched: wrist centre behind the lower arm
    ([0, -110, 60, 0, 30, 0], (0, 0, 0, 4)),       # wrist centre behind axis 1
    ([-0.0, 0, 0, -0.0, 0, -0.0], (0, 0, 0, 0)),
])
def test_abb_confdata(axes, cf):
    assert flags("abb_irb120", axes).abb == AbbConfData(*cf)


@pytest.mark.parametrize("name", ["kuka_kr6_r900_sixx", "abb_irb120", "kuka_kr16_2", "abb_irb2600"])
def test_vendor_codes_decode_to_the_branch(name):
    robot = load_robot(name)
    rng = np.random.default_rng(2)
    for _ in range(300):
        q = rng.uniform(robot.lower, robot.upper)
        f = robot.config_flags(q)
        assert branch_from_kuka_status(f.kuka.s) == f.branch
        assert branch_from_abb_cfx(f.abb.cfx) == f.branch


def test_branch_validates_its_fields():
    with pytest.raises(ValueError):
        Branch("left", "up", "noflip")


def test_singularity_measures():
    robot = load_robot(KR6)
    wrist = robot.singularity(robot.from_controller_deg([0, -90, 90, 0, 0, 0]))
    assert wrist.wrist == pytest.approx(0, abs=1e-12) and wrist.nearest() == "wrist"
    stretched = robot.singularity(robot.from_controller_deg([0, -45, np.degrees(-robot.opw.elbow_stretched), 0, 45, 0]))
    assert stretched.elbow == pytest.approx(0, abs=1e-9) and stretched.nearest() == "elbow"
    ok = robot.singularity(robot.from_controller_deg([0, -90, 90, 0, 45, 0]))
    assert ok.nearest() is None and ok.manipulability > 0


def test_flags_match_across_a_boundary_within_rounding():
    robot = load_robot(KR6)
    q = robot.from_controller_deg([0, -90, 90, 0, 45, 0])
    pose = robot.fk(q)
    # A6 at exactly 0: a file may say T bit 5 set or not; both select this solution.
    for t in (0b000010, 0b100010, 0b100011 & 0b111110):
        result = robot.ik(pose, flags=KukaStatusTurn(2, t))
        assert any(np.max(np.abs(s - q)) < 1e-9 for s in result.solutions), t
    abb = load_robot("abb_irb120")
    q = abb.from_controller_deg([90, 0, 0, 0, 30, 0])
    for cf1 in (0, 1):
        result = abb.ik(abb.fk(q), flags=AbbConfData(cf1, 0, 0, 0))
        assert any(np.max(np.abs(s - q)) < 1e-9 for s in result.solutions), cf1
    assert not abb.ik(abb.fk(q), flags=AbbConfData(2, 0, 0, 0))
