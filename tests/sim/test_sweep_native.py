"""The compiled state step of the collision sweep (olp/sim/_sweepkernel.c, olp.sim.native) against
the Python code, which is the reference: the same episodes (pairs, kinds, starts, ends, depths,
times, points: the same numbers, not merely close), the same states and distance queries, on
random coarse paths through a crowded cell with a part gripped and released (hypothesis), on a
demo program, and the kernel's refusals of arrays it does not take."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from olp.native import load
from olp.sim import native
from olp.sim.path import JointPath
from olp.sim.sweep import Phase, SweepOptions, sweep
from olp.sim.world import World
from tests.sim.conftest import SWING, demo, two_sample_path

COMPILED = native.kernel
needs_kernel = pytest.mark.skipif(COMPILED is None, reason="the sweep kernel is not built (or OLP_PURE_PYTHON=1)")


def test_the_kernel_is_built_in_this_checkout():
    if os.environ.get("OLP_PURE_PYTHON", "").strip() not in ("", "0"):
        pytest.skip("OLP_PURE_PYTHON is set")
    assert COMPILED is not None, "olp/sim/_sweepkernel.c is not built: run scripts/bootstrap (pip install -e .)"


def test_olp_pure_python_switches_the_kernel_off(monkeypatch):
    monkeypatch.setenv("OLP_PURE_PYTHON", "1")
    assert load("olp.sim._sweepkernel") is None


def _outcome(result) -> tuple:
    """Everything a sweep gives, as exact values."""
    episodes = [(sorted(map(str, e.pair.key)), e.pair.a.uid, e.kind, e.start, e.end, e.distance, e.time,
                 None if e.point is None else tuple(float(v) for v in e.point)) for e in result.episodes]
    return episodes, result.states, result.queries


def _both(monkeypatch, world, path, phases, options=SweepOptions()) -> tuple:
    """(compiled, Python) outcomes of one sweep, each in a World without kept results."""
    world.memo.clear()
    compiled = _outcome(sweep(world, path, phases, options))
    monkeypatch.setattr(native, "kernel", None)
    world.memo.clear()
    python = _outcome(sweep(world, path, phases, options))
    monkeypatch.setattr(native, "kernel", COMPILED)
    return compiled, python


@needs_kernel
def test_a_swing_through_a_plate_is_swept_the_same(plate, monkeypatch):
    with World(plate) as world:
        compiled, python = _both(monkeypatch, world, two_sample_path(*SWING), [Phase(0.0, 1.0)])
        q0, q1 = SWING[0].copy(), SWING[1].copy()
        q0[1] = q1[1] = np.radians(-112)  # just above the plate: a clearance episode
        near = _both(monkeypatch, world, two_sample_path(q0, q1), [Phase(0.0, 1.0)], SweepOptions(clearance=0.03))
    assert compiled == python and compiled[0]  # contacts found
    assert near[0] == near[1] and {e[2] for e in near[0][0]} == {"clearance"}


@pytest.fixture(scope="module")
def pick_world():
    cell, _ = demo("abb_pick_and_place")
    with World(cell) as world:
        yield world


@needs_kernel
@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**31 - 1), samples=st.integers(2, 3), cuts=st.lists(st.floats(0.05, 0.95), max_size=3),
       step=st.sampled_from([0.4, 0.6]))
def test_random_coarse_paths_with_a_part_gripped_are_swept_the_same(pick_world, monkeypatch, seed, samples, cuts,
                                                                     step):
    """Coarse paths through the pick-and-place cell (the robot's links against each other, the
    stand, the conveyor, the pallet and boxes), phases that grip a box and release it (a carried
    ball's box, a gripped part's bounds), clearance and contact episodes across phase boundaries."""
    world, robot = pick_world, pick_world.robot
    rng = np.random.default_rng(seed)
    q = rng.uniform(robot.lower * step, robot.upper * step, size=(samples, robot.dof))
    duration = float(samples)
    path = JointPath(np.linspace(0.0, duration, samples), q, np.zeros(samples, dtype=int))
    times = [0.0, *sorted({round(c * duration, 6) for c in cuts}), duration]
    times = [t for k, t in enumerate(times) if k == 0 or t > times[k - 1]]
    phases = []
    for k, (t0, t1) in enumerate(zip(times, times[1:])):
        grip = ("box_1",) if k % 2 == 1 else ()
        release = ("box_1",) if k % 2 == 0 and k > 0 else ()
        phases.append(Phase(t0, t1, grip=grip, release=release))
    options = SweepOptions(clearance=0.01, bisection=1e-3, depth_tolerance=1e-3)  # (coarse: a fast test)
    compiled, python = _both(monkeypatch, world, path, phases, options)
    assert compiled == python


@needs_kernel
def test_the_pick_and_place_demo_is_checked_the_same(monkeypatch):
    """The demo's whole check (ten grip phases, the carried boxes resting where picked and placed):
    the same issues, states and queries with and without the kernel."""
    from olp.sim.checks import check_path
    from tests.sim.conftest import planned

    cell, program, path = planned("abb_pick_and_place")

    def checked():  # (the World kept between checks keeps no contact's depth: the demo has none)
        report = check_path(cell, program, path)
        return [(i.kind, i.message, i.time, i.bodies, i.links, sorted(i.details.items())) for i in report.issues], \
            report.stats["states"], report.stats["queries"]

    compiled = checked()
    monkeypatch.setattr(native, "kernel", None)
    assert checked() == compiled


@needs_kernel
def test_arrays_the_kernel_does_not_take_are_refused():
    f, i = np.zeros(1), np.zeros(1, dtype=np.int64)

    def arrays(**changed):
        named = dict(boxes=np.zeros((1, 6)), kinds=i, centres=np.zeros((1, 3)), radii=f, pstart=np.array([0, 1]),
                     erow=np.zeros(1, dtype=np.int64), estart=np.array([0, 1]), brows=np.zeros(1, dtype=np.int64),
                     due=np.zeros(1), last=np.zeros(1), left=np.full(1, np.nan), reach=np.ones(1), status=i.copy(),
                     margin=f, matrix=np.zeros((1, 2)), row=i, times=np.array([0.0, 1.0]),
                     ids=np.zeros((1, 4), dtype=np.int64), contact=f, max_reach=f, beyond=f, min_reach=f,
                     tally=np.zeros(1, dtype=np.int64))
        named.update(changed)
        return tuple(named.values())

    def phase(values, i1=1):
        return COMPILED.Phase(values, [None], lambda *a, **k: None, lambda *a, **k: [], {}, 0, i1, 0.5, 5e-5, 32,
                              0.001)

    tally = np.zeros(1, dtype=np.int64)
    # well formed: the pair is due, measured (no rows within its reach), clear: nothing left to settle
    assert phase(arrays(tally=tally)).step(0.5, 1, (0, 0, 0), (0, 0, 0, 1)) == [] and tally[0] == 1
    made = phase(arrays())
    with pytest.raises(ValueError, match="ks and gaps of different lengths"):
        made.settle(np.zeros(1, dtype=np.int64), np.zeros(2), 0.5, 1, 40)
    with pytest.raises(TypeError, match="ks must be a C-contiguous int64"):
        made.settle(np.zeros(1), np.zeros(1), 0.5, 1, 40)
    with pytest.raises(ValueError, match="a pair out of range"):
        made.dues([0, 1], [0.1, 0.1], 0.5, 1)
    assert made.dues([0], [0.1], 0.5, 5) is None  # not within the phase's samples: nothing done
    with pytest.raises(TypeError, match="status must be a C-contiguous int64"):
        phase(arrays(status=np.zeros(1)))
    with pytest.raises(TypeError, match="due must be a C-contiguous writable float64"):
        phase(arrays(due=np.zeros(4)[::2]))  # not contiguous
    read_only = np.zeros(1)
    read_only.flags.writeable = False
    with pytest.raises(TypeError, match="left must be a C-contiguous writable float64"):
        phase(arrays(left=read_only))
    with pytest.raises(ValueError, match="mismatched lengths or indices out of range"):
        phase(arrays(brows=np.array([3])))
    with pytest.raises(ValueError, match="mismatched"):
        phase(arrays(), i1=2)  # beyond the path's samples
    with pytest.raises(TypeError, match="status must be"):
        phase(arrays(status=np.zeros(1, dtype=np.int32)))
