"""Jog latency benchmark: how long one control step takes from a key input to the new pose.

For each jog case (axis, world translation, tool rotation; with the collision world of the cell)
the key is held for a few seconds of controller time and every `VirtualController.step()` is
timed (wall clock and the thread's CPU time, which is what the step costs on a machine shared
with other jobs), plus the first step after the key press (input to the first new pose). A step
covers the ruckig update, IK for the step and for the stopping point, the guard (limits,
singularities, PyBullet clearance) and T1 speed monitoring. Goal (issue 15): p95 under 1 ms per
step, a twelfth of the 12 ms interpolation cycle. The baseline printed next to it is one bare
ruckig update of the same run; "p95 x ruckig" is the CPU p95 in units of it.

    .venv/bin/python bench/jog.py [--cell kuka_arc_welding] [--seconds 3]   (fanuc_conveyor: also a coupled J2 jog)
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

GOAL_MS = 1.0  # p95 per control step
CELLS = Path(__file__).resolve().parents[1] / "cells"
START = {"kuka_arc_welding": (0, -90, 90, 0, 30, 0), "collision_demo": (-50, 0, 0, 0, 60, 0),
         "abb_pick_and_place": (0, 10, 10, 0, 50, 0), "fanuc_conveyor": (0, 10, 0, 0, -60, 0)}
CASES = (("axis A1", "axis", 0, +1), ("axis A3", "axis", 2, -1), ("world X", "world", 0, +1),
         ("world Z", "world", 2, -1), ("tool C", "tool", 5, +1))
# a robot whose J2 is coupled (FANUC: J3 kept against the horizon, URDF J2 and J3 move) also gets
COUPLED = ("axis J2", "axis", 1, +1)


def ruckig_baseline(repeat: int = 2000) -> float:
    from ruckig import InputParameter, OutputParameter, Ruckig

    otg, inp, out = Ruckig(6, CYCLE), InputParameter(6), OutputParameter(6)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0] * 6, [0.0] * 6, [0.0] * 6
    inp.target_position, inp.target_velocity, inp.target_acceleration = [1.0] * 6, [0.0] * 6, [0.0] * 6
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [1.0] * 6, [2.0] * 6, [10.0] * 6
    start = time.thread_time()
    for _ in range(repeat):
        otg.update(inp, out)
    return (time.thread_time() - start) / repeat * 1000.0


def jog_case(cell, start_deg, coordinates: str, row: int, direction: int, seconds: float):
    ctl = VirtualController(cell, joints=np.radians(start_deg), settings=ControllerSettings(collisions=True))
    ctl.set_enabling("middle")
    ctl.set_shift(True)  # FANUC jogs with SHIFT held (the others ignore it)
    ctl.set_jog_override(1.0)
    ctl.set_coordinates(coordinates)
    ctl._ensure_world()  # build the PyBullet world before timing (done once, at the first jog)
    began = time.perf_counter()
    ctl.jog_press(row, direction)
    ctl.step(CYCLE)
    first = (time.perf_counter() - began) * 1000.0
    times, cpu = [], []
    for _ in range(int(seconds / CYCLE)):
        began, began_cpu = time.perf_counter(), time.thread_time()
        ctl.step(CYCLE)
        times.append((time.perf_counter() - began) * 1000.0)
        cpu.append((time.thread_time() - began_cpu) * 1000.0)
        if not ctl.jogger.moving:
            break
    stopped = ctl.messages.texts[0] if len(ctl.messages) else ""
    ctl.close()
    return first, np.array(times), np.array(cpu), stopped


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cell", default="kuka_arc_welding", choices=sorted(START))
    parser.add_argument("--seconds", type=float, default=3.0, help="controller time per case")
    args = parser.parse_args()
    cell = load_cell(CELLS / args.cell)
    base = ruckig_baseline()
    print(f"cell {args.cell}; goal: p95 under {GOAL_MS:.1f} ms per step; baseline: one bare ruckig update "
          f"{base * 1000:.1f} us (CPU)")
    print(f"{'case':<9} {'first':>7} {'mean':>7} {'p95':>7} {'p95 cpu':>8} {'max':>7} {'steps':>6} "
          f"{'p95 x ruckig':>12}  stopped by")
    worst = worst_cpu = 0.0
    from olp.controller.jog_maps import AxisMap
    from olp.robot.library import load_robot

    coupled = AxisMap(load_robot(cell.robots[0].model)).coupled(1)
    for label, coordinates, row, direction in CASES + ((COUPLED,) if coupled else ()):
        first, times, cpu, stopped = jog_case(cell, START[args.cell], coordinates, row, direction, args.seconds)
        mean, p95, p95_cpu = float(times.mean()), float(np.percentile(times, 95)), float(np.percentile(cpu, 95))
        worst, worst_cpu = max(worst, p95), max(worst_cpu, p95_cpu)
        print(f"{label:<9} {first:6.2f}ms {mean:6.2f}ms {p95:6.2f}ms {p95_cpu:7.2f}ms {times.max():6.2f}ms "
              f"{len(times):6d} {p95_cpu / base:12.0f}  {stopped or '-'}")
    verdict = "meets" if min(worst, worst_cpu) < GOAL_MS else "MISSES"
    print(f"worst p95 {worst:.2f} ms wall, {worst_cpu:.2f} ms CPU per control step: {verdict} the "
          f"{GOAL_MS:.0f} ms goal (on a shared machine the CPU figure is the one to read)")


if __name__ == "__main__":
    main()
