"""What a sweep keeps on its World for the next check: the deepest moment of each contact (keyed
by everything the search depends on) and what the path alone gives (frames, motion bounds). A
second sweep of the same path reports the same episodes with fewer queries; a changed path or
other options are searched again and answer as a fresh World does."""

from __future__ import annotations

import numpy as np

from olp.sim.sweep import Phase, SweepOptions, sweep
from olp.sim.world import World
from tests.sim.conftest import SWING, two_sample_path


def _episodes(result):
    return [(e.kind, e.pair.key, e.start, e.end, e.distance, e.time, None if e.point is None else tuple(e.point))
            for e in result.episodes]


def test_a_second_sweep_of_the_same_path_reports_the_same_with_fewer_queries(plate):
    path = two_sample_path(*SWING)
    with World(plate) as world:
        first = sweep(world, path, [Phase(0.0, 1.0)])
        again = sweep(world, path, [Phase(0.0, 1.0)])
    assert any(e.kind == "collision" for e in first.episodes)
    assert _episodes(again) == _episodes(first)
    assert again.queries < first.queries


def test_a_changed_path_is_searched_again(plate):
    path = two_sample_path(*SWING)
    changed = two_sample_path(SWING[0], SWING[1] + np.radians([0, 0, 0, 0, 2, 0]))  # the wrist bent a little more
    with World(plate) as world:
        sweep(world, path, [Phase(0.0, 1.0)])
        kept = sweep(world, changed, [Phase(0.0, 1.0)])
    with World(plate) as fresh:
        alone = sweep(fresh, changed, [Phase(0.0, 1.0)])
    assert _episodes(kept) == _episodes(alone)
    assert kept.queries == alone.queries and kept.states == alone.states


def test_other_options_are_searched_again(plate):
    path = two_sample_path(*SWING)
    coarse = SweepOptions(depth_tolerance=1e-3)
    with World(plate) as world:
        sweep(world, path, [Phase(0.0, 1.0)])
        kept = sweep(world, path, [Phase(0.0, 1.0)], coarse)
    with World(plate) as fresh:
        alone = sweep(fresh, path, [Phase(0.0, 1.0)], coarse)
    assert _episodes(kept) == _episodes(alone) and kept.queries == alone.queries


def test_checking_the_same_path_again_reports_the_same_issues(plate):
    """What check_path keeps for the path checked last (carry phases, singularity measures, the
    sweep's frames and bounds, deepest moments) gives the same report; a new path is checked anew."""
    import dataclasses

    from olp.program.program import Program
    from olp.program.targets import JointTarget
    from olp.sim.checks import check_path

    program = Program("swing", robot="r1")
    program.ptp(JointTarget(tuple(SWING[1])))
    path = two_sample_path(*SWING)

    def issues(report):
        return [(i.kind, i.instruction, i.bodies, i.links, i.message) for i in report.issues]

    first = check_path(plate, program, path)
    again = check_path(plate, program, path)
    assert first.of_kind("collision") and issues(again) == issues(first)
    assert again.stats["queries"] < first.stats["queries"]
    moved = check_path(plate, program, dataclasses.replace(path, q=path.q + 1e-12))
    assert [i[:4] for i in issues(moved)] == [i[:4] for i in issues(first)]
    depth = {i.links: i.details["depth_m"] for i in first.of_kind("collision")}
    assert all(abs(i.details["depth_m"] - depth[i.links]) < 1e-6 for i in moved.of_kind("collision"))
    assert moved.stats["queries"] > again.stats["queries"]  # searched again
