"""olp.testing.assert_program_ok: for users' own regression tests."""

from __future__ import annotations

import pytest

from olp.testing import assert_program_ok
from tests.conftest import REPO


def test_a_clean_program_passes_and_returns_its_report():
    report = assert_program_ok(REPO / "cells" / "abb_pick_and_place", "pick_and_place", max_cycle_time=15.0)
    assert report.ok and report.cycle_time < 15.0


def test_a_failure_says_where_and_what_to_do():
    with pytest.raises(AssertionError) as failure:
        assert_program_ok(REPO / "cells" / "collision_demo", "deburr_naive")
    text = str(failure.value)
    assert "deburr_naive on collision_demo: FAILED" in text
    assert "deburr_naive.xml:58: error: LIN #9: r1/link_4 collides with pillar" in text
    assert "bodies: r1/link_4 and pillar" in text
    assert "what to do:" in text


def test_a_too_slow_cycle_fails():
    with pytest.raises(AssertionError, match="cycle time"):
        assert_program_ok(REPO / "cells" / "abb_pick_and_place", "pick_and_place", max_cycle_time=2.0)
