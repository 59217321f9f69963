"""Post-processor benchmark: export time of a 10,000-move program, against a baseline in the same run.

The program (KR 6 R900 sixx in the arc-welding demo cell; IRB 120 in the pick-and-place cell; LR Mate
200iD in the conveyor cell; UR5e in the UR pick cell)
mixes PTP, LIN and CIRC moves to Cartesian points given without joints, so every point is solved
along the program as the planner would. Prints the export time per post-processor and style
(goal, issue 15: under 0.5 s for 10,000 moves), the fidelity check (read back and solve again) and import separately, and the
ratio to the baseline: the same points solved one by one with Robot.ik(near=previous) plus
Robot.config_flags, as a straightforward post-processor would (measured on 1,000 points, scaled).

    .venv/bin/python bench/post.py [--moves N] [--post NAME ...] [--no-structured]

Each post-processor runs in a fresh process, as `olp export` does: in one process the objects the
earlier exports leave (caches, the garbage collector's old generation) slowed the later ones by
up to 2x (URScript 0.45 s alone, 0.89 s after the three others; the baseline 20 % too).

Then a structured demo exported to several languages in one process: the scenarios are
planned by the first export only.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from olp.cell import load_cell  # noqa: E402
from olp.post import ExportOptions, load_post  # noqa: E402
from olp.post.fidelity import verify  # noqa: E402
from olp.program import CartesianTarget, Circ, Lin, Program, Ptp, SetOutput  # noqa: E402
from olp.robot.library import load_robot  # noqa: E402

CELLS = Path(__file__).resolve().parents[1] / "cells"
GOAL_S = 0.5  # s per 10,000 moves


def big_program(cell, frame: str, tool: str, start_deg, moves: int, seed: int = 0) -> Program:
    """`moves` moves through points near `start_deg`, a wandering path the robot reaches."""
    placement = cell.robot()
    robot = load_robot(placement.model)
    rng = np.random.default_rng(seed)
    walk = np.radians(start_deg) + np.cumsum(rng.normal(0, 0.01, (moves + 1, robot.dof)), axis=0) * 0.3
    walk = np.clip(walk, robot.lower * 0.9, robot.upper * 0.9)
    world = placement.base.matrix @ robot.fk_batch(walk) @ cell.tool(tool).tcp.matrix
    in_frame = np.linalg.inv(cell.frame_pose(frame).matrix) @ world
    from olp.geometry import matrices_to_poses

    poses = matrices_to_poses(in_frame)
    program = Program("bench", robot=placement.name)
    outputs = [s.name for s in cell.signals if s.direction == "out"]
    k = 0
    while len(program.instructions) < moves + moves // 50:
        kind = k % 10
        target = CartesianTarget(poses[k % len(poses)], frame)
        if kind in (0, 5):
            program.instructions.append(Ptp(target, speed=0.8, zone=0.02, tool=tool))
        elif kind == 9 and k + 1 < len(poses):
            program.instructions.append(Circ(target, CartesianTarget(poses[k + 1], frame), 0.1, zone=0.002,
                                             tool=tool))
            k += 1
        else:
            program.instructions.append(Lin(target, 0.25, zone=0.005 if kind % 2 else None, tool=tool))
        if k % 50 == 49:
            program.instructions.append(SetOutput(outputs[0], bool(k % 100)))
        k += 1
    return program


def timed(fn, repeat: int = 3):
    """(best wall-clock seconds, CPU seconds of that run, result). CPU time is what the work costs
    on a machine shared with other jobs; on an idle one the two agree (one thread)."""
    best, cpu, value = float("inf"), float("inf"), None
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        value = fn()
        wall, used = time.perf_counter() - start, time.process_time() - start_cpu
        if wall < best:
            best, cpu = wall, used
    return best, cpu, value


def baseline(program, cell, points: int = 1000) -> float:
    """Seconds per point: Robot.ik nearest the previous solution, then its flags, one by one."""
    robot = load_robot(cell.robot().model)
    base_inv = cell.robot().base.inv()
    targets = [program.resolve(t) for _, ins in program.moves() for t in
               ((ins.via, ins.target) if isinstance(ins, Circ) else (ins.target,))][:points]
    frames = {t.frame: cell.frame_pose(t.frame) for t in targets}
    tools = {ins.tool: cell.tool(ins.tool).tcp.inv() for _, ins in program.moves()}
    tool_inv = next(iter(tools.values()))

    def run():
        q = robot.home
        for t in targets:
            result = robot.ik(base_inv @ frames[t.frame] @ t.pose @ tool_inv, near=q)
            q = result.best
            robot.config_flags(q)

    _, seconds, _ = timed(run, repeat=1)
    return seconds / len(targets)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=10_000)
    parser.add_argument("--no-structured", dest="structured", action="store_false",
                        help="skip the structured export (planned once, shared between languages)")
    parser.add_argument("--post", action="append", dest="posts", metavar="NAME",
                        help="only this post-processor (repeatable; default: all)")
    parser.add_argument("--rows-only", action="store_true", help=argparse.SUPPRESS)  # one case, in a child
    args = parser.parse_args()
    cases = [
        ("kuka_arc_welding", "workpiece", "torch", [10, -80, 110, 20, 40, -30], "kuka_krl", ["inline", "plain"]),
        ("abb_pick_and_place", "pallet", "vacuum", [-50, 40, 10, 10, 40, -50], "abb_rapid", ["module"]),
        ("fanuc_conveyor", "conveyor", "gripper", [0, 10, -10, 0, -60, 0], "fanuc_tp", ["ls"]),
        ("ur_pick", "tray", "gripper", [10, -100, 80, -70, -90, 20], "ur_script", ["script"]),
    ]
    chosen = [case for case in cases if not args.posts or case[4] in args.posts]
    if not args.rows_only:
        print(f"{'post-processor':<18} {'moves':>6} {'export':>8} {'(cpu)':>7} {'goal':>5} {'fidelity':>9} "
              f"{'import':>8} {'size':>8} {'baseline':>9} {'ratio':>7}")
    for cell_name, frame, tool, start, post_name, styles in chosen:
        if len(chosen) > 1:  # each post in a fresh process, as `olp export` runs it (see the module text)
            sys.stdout.flush()
            subprocess.run([sys.executable, __file__, "--rows-only", "--no-structured", "--moves", str(args.moves),
                            "--post", post_name], check=True)
            continue
        cell = load_cell(CELLS / cell_name)
        program = big_program(cell, frame, tool, start, args.moves)
        post = load_post(post_name)
        moves = len(program.moves())
        points = sum(2 if isinstance(ins, Circ) else 1 for _, ins in program.moves())
        per_point = baseline(program, cell)
        for style in styles:
            options = ExportOptions(style=style, verify=False)
            t_export, cpu_export, result = timed(lambda: post.export(program, cell, options))
            errors = [str(i) for i in result.errors]
            _, t_verify, _ = timed(lambda: verify(post, program, cell, result, result.solution), repeat=1)
            _, t_import, _ = timed(lambda: post.import_(result.files, cell=cell, main=result.main), repeat=1)
            size = sum(len(t) for t in result.files.values()) / 1e6
            t_base = per_point * points
            goal = "ok" if min(t_export, cpu_export) < GOAL_S * args.moves / 10_000 else "MISS"
            print(f"{post_name + ' ' + style:<18} {moves:>6} {t_export:7.3f}s {cpu_export:6.3f}s {goal:>5} "
                  f"{t_verify:8.3f}s {t_import:7.3f}s {size:6.2f}MB {t_base:8.2f}s {t_base / cpu_export:6.1f}x"
                  + (f"  ({len(errors)} errors: {errors[0]})" if errors else ""))
    if args.rows_only:
        return
    print(f"export: check + solve every point (batch IK, configuration flags from the written numbers) + text; "
          f"goal {GOAL_S:g} s per 10,000 moves;")
    print("best wall-clock time of 3 runs and the CPU time of that run (the goal holds on an idle machine).")
    print("fidelity, import: CPU time to read the text back (and, for fidelity, compare every point).")
    print("baseline: Robot.ik and config_flags point by point (1,000 points, scaled), CPU time;")
    print("ratio = baseline / export CPU time")
    if args.structured:
        structured()


def structured() -> None:
    """A structured demo exported to RAPID, then KRL, then RAPID again in one process, with the
    fidelity check: the first export unrolls and plans every scenario, the others take the runs
    kept by olp.post.structured.planned_runs (the baseline is the first)."""
    from olp.post.service import export_program
    from olp.program.io import load_program

    folder = CELLS / "abb_pick_and_place"
    cell, program = load_cell(folder), load_program(folder / "programs" / "pick_palletise.xml")
    print(f"\nstructured export of {program.name} ({len(program.scenarios)} scenarios), fidelity check included:")
    first = None
    for post_name in ("abb_rapid", "kuka_krl", "abb_rapid"):
        post = load_post(post_name)
        start = time.process_time()
        result = export_program(program, cell, post, ExportOptions())
        seconds = time.process_time() - start
        first = first or seconds
        errors = [str(i) for i in result.errors]
        print(f"  {post_name:<10} {seconds:7.3f}s cpu  {first / seconds:5.1f}x the first"
              + (f"  ({len(errors)} errors: {errors[0]})" if errors else ""))


if __name__ == "__main__":
    main()
