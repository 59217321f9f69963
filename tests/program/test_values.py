"""Targets and instructions validate themselves; the source location is not part of the value."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from olp.geometry import Pose
from olp.program import (
    CartesianTarget,
    Circ,
    Comment,
    JointTarget,
    Lin,
    PointRef,
    Ptp,
    SourceLocation,
    Spline,
    Wait,
    WaitInput,
    keyword,
    targets_of,
)


def test_source_location_is_not_part_of_equality():
    a = Lin(PointRef("P1"), 0.25, source=SourceLocation("a.xml", 3))
    b = Lin(PointRef("P1"), 0.25, source=SourceLocation("b.xml", 9))
    assert a == b and hash(a) == hash(b)
    assert str(a.source) == "a.xml:3"


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: JointTarget(()), "at least one"),
        (lambda: JointTarget((0.0, math.nan)), "not a finite number"),
        (lambda: JointTarget((0.0, 90.0)), "degrees where radians"),
        (lambda: CartesianTarget(Pose.from_translation(60, 0, 0)), "more than 50 m"),
        (lambda: CartesianTarget(Pose(), frame="my frame"), "not a valid name"),
        (lambda: Ptp(PointRef("P"), speed=0.0), "outside"),
        (lambda: Ptp(PointRef("P"), zone=0.01, zone_fraction=0.5), "not both"),
        (lambda: Ptp((0, 0, 0)), "must be a JointTarget"),
        (lambda: Lin(PointRef("P"), 0.1, zone=2.0), "zone 2 m is outside"),
        (lambda: Lin(PointRef("P"), 0.1, acceleration=500.0), "acceleration"),
        (lambda: Circ(PointRef("A"), PointRef("B"), 0.1, angle=0.0), "nonzero"),
        (lambda: Circ(PointRef("A"), PointRef("B"), 0.1, angle=7.0), "360"),
        (lambda: Spline((PointRef("A"),), 0.1), "at least 2"),
        (lambda: Wait(-1.0), "outside"),
        (lambda: Wait(7200.0), "outside"),
        (lambda: WaitInput("di", 1), "True or False"),
        (lambda: Comment("bell\x07"), "control character"),
    ],
)
def test_bad_values_raise(make, message):
    with pytest.raises((ValueError, TypeError), match=message):
        make()


def test_values_are_frozen_and_replaceable():
    lin = Lin(PointRef("P1"), 0.25)
    with pytest.raises(AttributeError):
        lin.speed = 1.0
    faster = replace(lin, speed=0.5)
    assert faster.speed == 0.5 and lin.speed == 0.25


def test_targets_of_and_keywords():
    circ = Circ(PointRef("A"), PointRef("B"), 0.1)
    assert targets_of(circ) == (PointRef("A"), PointRef("B"))
    assert targets_of(Wait(1.0)) == ()
    assert keyword(circ) == "CIRC" and keyword(Wait(1.0)) == "WAIT"
    assert JointTarget.from_degrees(0, 90).degrees == pytest.approx((0, 90))
