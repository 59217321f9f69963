"""Timeline and Playback: sampling, program pointer, stepping motion by motion, carried parts."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from olp.session import Playback, Timeline, services, snapshot


@dataclass
class FakeTrajectory:
    t: np.ndarray
    q: np.ndarray
    instruction: np.ndarray


@pytest.fixture
def timeline(weld_doc):
    # line 3 (PTP home) from 0 to 1 s, line 5 (PTP L_approach) from 1 to 3 s, line 6 to 4 s
    t = np.linspace(0.0, 4.0, 401)
    q = np.outer(t, np.ones(6)) * 0.1
    instruction = np.where(t < 1.0, 3, np.where(t < 3.0, 5, 6))
    return Timeline(FakeTrajectory(t, q, instruction), weld_doc)


def test_sampling_and_pointer(timeline):
    assert timeline.duration == pytest.approx(4.0)
    assert timeline.q_at(2.005) == pytest.approx(np.full(6, 0.2005))
    assert timeline.q_at(-1) == pytest.approx(timeline.q[0])
    assert timeline.instruction_at(0.5) == 3 and timeline.instruction_at(2.0) == 5
    assert timeline.time_of(5) == pytest.approx(1.0) and timeline.end_of(5) == pytest.approx(3.0)
    assert timeline.time_of(0) is None  # a comment does not run
    assert timeline.qd == pytest.approx(np.full((401, 6), 0.1))  # derived when not given
    assert timeline.tcp.shape == (401, 3)


def test_playback_advances_pauses_at_the_end_and_loops(timeline):
    playback = Playback(timeline)
    times = []
    playback.time_changed.connect(times.append)
    playback.play()
    playback.advance(1.5)
    assert playback.time == pytest.approx(1.5) and playback.instruction == 5
    playback.rate = 2.0
    playback.advance(10.0)
    assert playback.time == pytest.approx(4.0) and not playback.playing
    playback.play()  # from the end: starts again
    assert playback.time == pytest.approx(0.0) and playback.playing
    playback.loop = True
    playback.advance(2.5)
    assert playback.time == pytest.approx(1.0)
    assert times


def test_stepping_goes_motion_by_motion(timeline):
    playback = Playback(timeline)
    playback.step_forward()
    assert playback.time == pytest.approx(1.0)
    playback.step_forward()
    assert playback.time == pytest.approx(3.0)
    playback.step_backward()
    assert playback.time == pytest.approx(1.0)
    playback.step_backward()
    assert playback.time == pytest.approx(0.0)
    assert playback.go_to_instruction(6) and playback.time == pytest.approx(3.0)


def test_planned_pick_and_place_carries_the_boxes(cell_copy):
    from olp.session import Document

    doc = Document.open(cell_copy("abb_pick_and_place"))
    result = services.plan(snapshot(doc))
    assert result.ok, result.error
    timeline = result.timeline
    assert [c.part for c in timeline.carries] == ["box_1", "box_2", "box_3"]
    end = timeline.part_matrices(timeline.end)
    pallet = doc.cell.frame_pose("pallet").p
    for name in ("box_1", "box_2", "box_3"):
        assert np.linalg.norm(end[name][:2, 3] - pallet[:2]) < 0.2  # put down on the pallet
    assert timeline.part_matrices(0.0) == {}
