"""Jog latency benchmark: how long one control step takes from a key input to the new pose.

For each jog case (axis, world translation, tool rotation; with the collision world of the cell)
the key is held for a few seconds of controller time and every `VirtualController.step()` is
timed, plus the first step after the key press (input to the first new pose). A step covers the
ruckig update, IK for the step and for the stopping point, the guard (limits, singularities,
PyBullet clearance) and T1 speed monitoring. Goal: under 4 ms per step, a third of the 12 ms
interpolation cycle. The baseline printed next to it is one bare ruckig update of the same run.

    .venv/bin/python bench/jog.py [--cell kuka_arc_welding] [--seconds 3]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from olp.cell.io import load_cell  # noqa: E402
from olp.controller import CYCLE, ControllerSettings, VirtualController  # noqa: E402

GOAL_MS = 4.0
CELLS = Path(__file__).resolve().parents[1] / "cells"
START = {"kuka_arc_welding": (0, -90, 90, 0, 30, 0), "collision_demo": (-50, 0, 0, 0, 60, 0),
         "abb_pick_and_place": (0, 10, 10, 0, 50, 0)}
CASES = (("axis A1", "axis", 0, +1), ("axis A3", "axis", 2, -1), ("world X", "world", 0, +1),
         ("world Z", "world", 2, -1), ("tool C", "tool", 5, +1))


def ruckig_baseline(repeat: int = 2000) -> float:
    from ruckig import InputParameter, OutputParameter, Ruckig

    otg, inp, out = Ruckig(6, CYCLE), InputParameter(6), OutputParameter(6)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0] * 6, [0.0] * 6, [0.0] * 6
    inp.target_position, inp.target_velocity, inp.target_acceleration = [1.0] * 6, [0.0] * 6, [0.0] * 6
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [1.0] * 6, [2.0] * 6, [10.0] * 6
    start = time.perf_counter()
    for _ in range(repeat):
        otg.update(inp, out)
    return (time.perf_counter() - start) / repeat * 1000.0


def jog_case(cell, start_deg, coordinates: str, row: int, direction: int, seconds: float):
    ctl = VirtualController(cell, joints=np.radians(start_deg), settings=ControllerSettings(collisions=True))
    ctl.set_enabling("middle")
    ctl.set_jog_override(1.0)
    ctl.set_coordinates(coordinates)
    ctl._ensure_world()  # build the PyBullet world before timing (done once, at the first jog)
    began = time.perf_counter()
    ctl.jog_press(row, direction)
    ctl.step(CYCLE)
    first = (time.perf_counter() - began) * 1000.0
    times = []
    for _ in range(int(seconds / CYCLE)):
        began = time.perf_counter()
        ctl.step(CYCLE)
        times.append((time.perf_counter() - began) * 1000.0)
        if not ctl.jogger.moving:
            break
    stopped = ctl.messages.texts[0] if len(ctl.messages) else ""
    ctl.close()
    return first, np.array(times), stopped


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cell", default="kuka_arc_welding", choices=sorted(START))
    parser.add_argument("--seconds", type=float, default=3.0, help="controller time per case")
    args = parser.parse_args()
    cell = load_cell(CELLS / args.cell)
    base = ruckig_baseline()
    print(f"cell {args.cell}; goal {GOAL_MS:.1f} ms per step; baseline: one bare ruckig update "
          f"{base * 1000:.1f} us")
    print(f"{'case':<9} {'first':>7} {'mean':>7} {'p95':>7} {'max':>7} {'steps':>6} {'mean/goal':>9} "
          f"{'x ruckig':>9}  stopped by")
    worst = 0.0
    for label, coordinates, row, direction in CASES:
        first, times, stopped = jog_case(cell, START[args.cell], coordinates, row, direction, args.seconds)
        mean, p95 = float(times.mean()), float(np.percentile(times, 95))
        worst = max(worst, p95)
        print(f"{label:<9} {first:6.2f}ms {mean:6.2f}ms {p95:6.2f}ms {times.max():6.2f}ms {len(times):6d} "
              f"{mean / GOAL_MS:9.2f} {mean / base:9.0f}  {stopped or '-'}")
    verdict = "meets" if worst < GOAL_MS else "MISSES"
    print(f"worst p95 {worst:.2f} ms per control step: {verdict} the {GOAL_MS:.0f} ms goal")


if __name__ == "__main__":
    main()
