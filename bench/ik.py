"""IK benchmark: closed-form all-branch IK against PyBullet's numeric IK, measured in one run.

Prints, per OPW robot: the time for all branches of one pose (olp.robot.ik_opw.solve, the 8 branches;
and Robot.ik, which adds every extra turn within the limits, sorting and branch labels), PyBullet's
calculateInverseKinematics (one numeric answer; default 20 iterations, and at 1e-9) on the same poses,
and the vectorised batch throughput for 100,000 poses on one core. Goals (issue 15): Robot.ik for one
pose, all branches and turns, faster than PyBullet's single answer; batch >= 1,500,000 poses/s. Each
figure is printed with its ratio to PyBullet measured in the same run (for the batch: PyBullet's
poses/s, one numeric answer each), so a loaded machine shows in the baseline too.

A second table sets the compiled kernel (olp/robot/_ikkernel.c, the default where it is built)
against the pure-Python code (what OLP_PURE_PYTHON=1 runs), measured in the same run, with the
UR-type arm (ur5e, Robot.ik only) after the OPW robots.

    .venv/bin/python bench/ik.py [--robot NAME] [--poses N] [--cpu]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core, as the goal says

import numpy as np  # noqa: E402

from olp.geometry import matrices_to_poses  # noqa: E402
from olp.robot import ik_opw, native  # noqa: E402
from olp.robot.library import load_robot  # noqa: E402


BATCH_GOAL = 1.5e6  # poses/s on one core (issue 15)
COMPILED = native.kernel


class pure_python:
    """Within: the Python code (the compiled kernel switched off, as OLP_PURE_PYTHON=1 does)."""

    def __enter__(self):
        native.kernel = None

    def __exit__(self, *exc):
        native.kernel = COMPILED


def batch_rate(solve, poses, clock) -> float:
    """Poses per second of the best of three runs (after a warm-up), by `clock`."""
    solve(poses[:1000])
    best = float("inf")
    for _ in range(3):
        start = clock()
        solve(poses)
        best = min(best, clock() - start)
    return len(poses) / best


def best_time(fn, items, repeat=5, clock=time.perf_counter) -> float:
    """Best mean time per item over `repeat` passes (the least disturbed pass)."""
    best = float("inf")
    for _ in range(repeat):
        start = clock()
        for item in items:
            fn(item)
        best = min(best, (clock() - start) / len(items))
    return best


def pybullet_setup(robot):
    from olp.sim.quiet import import_pybullet, native_output_silenced

    p = import_pybullet()
    with native_output_silenced():
        client = p.connect(p.DIRECT)
        body = p.loadURDF(robot.urdf.path, useFixedBase=True, physicsClientId=client)
    names = [p.getJointInfo(body, i, physicsClientId=client)[12].decode() for i in
             range(p.getNumJoints(body, physicsClientId=client))]
    return p, client, body, names.index(robot.chain.flange)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", action="append", help="robot name (default: every OPW robot)")
    parser.add_argument("--poses", type=int, default=100_000, help="batch size")
    parser.add_argument("--cpu", action="store_true",
                        help="time the single poses by this process's CPU time (time.process_time) instead of the "
                             "wall clock: on a machine shared with other work the wall clock counts the waits "
                             "for a core")
    args = parser.parse_args()
    clock = time.process_time if args.cpu else time.perf_counter
    names = args.robot or ["kuka_kr6_r900_sixx", "kuka_kr16_2", "abb_irb120", "abb_irb2600"]
    rng = np.random.default_rng(0)
    versus = []  # the compiled kernel against the Python code: (robot, 8 branches, Robot.ik, batch) each (C, Python)
    print(f"{'robot':<20} {'8 branches':>11} {'Robot.ik':>10} {'PyBullet':>10} {'ratio':>7} "
          f"{'PyB 1e-9':>10} {'ratio':>7} {'batch poses/s':>14} {'ratio':>7} {'per CPU s':>10} {'ik goal':>8} "
          f"{'batch goal':>10}")
    for name in names:
        robot = load_robot(name)
        qs = rng.uniform(robot.lower, robot.upper, (400, robot.dof))
        mats = robot.fk_batch(qs)
        lists = [m.tolist() for m in mats]
        t_branches = best_time(lambda m: ik_opw.solve(robot.opw, m), lists, clock=clock)
        t_robot = best_time(lambda m: robot.ik(m), mats, repeat=3, clock=clock)
        p, client, body, flange = pybullet_setup(robot)
        targets = []
        for pose in matrices_to_poses(mats):
            w, x, y, z = pose.quaternion
            targets.append((pose.position, (x, y, z, w)))  # PyBullet wants x, y, z, w
        t_pybullet = best_time(lambda t: p.calculateInverseKinematics(
            body, flange, t[0], t[1], physicsClientId=client), targets, clock=clock)
        # PyBullet's default stops after 20 iterations, far from exact; this is the same at 1e-9.
        t_exact = best_time(lambda t: p.calculateInverseKinematics(
            body, flange, t[0], t[1], maxNumIterations=200, residualThreshold=1e-9,
            physicsClientId=client), targets[:100], repeat=3, clock=clock)
        p.disconnect(client)
        batch = robot.fk_batch(rng.uniform(robot.lower, robot.upper, (args.poses, robot.dof)))
        ik_opw.solve_batch(robot.opw, batch[:1000])  # warm-up
        runs, cpu = [], []
        for _ in range(3):
            start, start_cpu = time.perf_counter(), time.process_time()
            ik_opw.solve_batch(robot.opw, batch)
            runs.append(time.perf_counter() - start)
            cpu.append(time.process_time() - start_cpu)
        rate, cpu_rate = args.poses / min(runs), args.poses / min(cpu)
        judged = cpu_rate if args.cpu else rate  # the same clock as the single poses
        ik_goal = "ok" if t_robot < t_pybullet else "MISS"
        batch_goal = "ok" if judged >= BATCH_GOAL else "MISS"
        print(f"{name:<20} {t_branches * 1e6:8.1f} us {t_robot * 1e6:7.1f} us {t_pybullet * 1e6:7.1f} us "
              f"{t_pybullet / t_robot:6.2f}x {t_exact * 1e6:7.1f} us {t_exact / t_robot:6.2f}x {rate:14,.0f} "
              f"{judged * t_pybullet:6.0f}x {cpu_rate:10,.0f} {ik_goal:>8} {batch_goal:>10}")
        with pure_python():
            py_branches = best_time(lambda m: ik_opw.solve(robot.opw, m), lists, clock=clock)
            py_robot = best_time(lambda m: robot.ik(m), mats, repeat=3, clock=clock)
            py_rate = batch_rate(lambda b: ik_opw.solve_batch(robot.opw, b), batch, clock)
        c_rate = batch_rate(lambda b: ik_opw.solve_batch(robot.opw, b), batch, clock)
        versus.append((name, (t_branches, py_branches), (t_robot, py_robot), (c_rate, py_rate)))
    if not args.robot:  # the UR-type arm: Robot.ik only (its batch is numpy in both)
        robot = load_robot("ur5e")
        mats = robot.fk_batch(rng.uniform(robot.lower, robot.upper, (40, robot.dof)))
        t_robot = best_time(lambda m: robot.ik(m), mats, repeat=3, clock=clock)
        with pure_python():
            py_robot = best_time(lambda m: robot.ik(m), mats, repeat=3, clock=clock)
        versus.append(("ur5e", None, (t_robot, py_robot), None))
    print("8 branches: olp.robot.ik_opw.solve, exact to ~1e-15; Robot.ik adds extra turns, sorting, branch labels")
    print("ratio = PyBullet time / Robot.ik time (>1: olp faster). PyBullet: one numeric answer, default")
    print("settings (20 iterations) and at residualThreshold=1e-9. Batch: one core, all 8 branches per pose;")
    print(f"its ratio = batch poses/s / PyBullet's poses/s; per CPU s: poses per second of this process's CPU time")
    print("(the wall-clock rate on a machine shared with other work is lower than one core's).")
    print(f"Goals: Robot.ik ratio > 1, batch >= {BATCH_GOAL:,.0f}/s ({'CPU time' if args.cpu else 'wall clock'})")
    print()
    if COMPILED is None:
        print("compiled kernel: not built or switched off (OLP_PURE_PYTHON): both columns are the Python code")
    print(f"{'compiled vs Python':<20} {'8 br. C':>9} {'8 br. py':>9} {'ratio':>7} {'ik C':>9} {'ik py':>9} "
          f"{'ratio':>7} {'batch C /s':>12} {'batch py /s':>12} {'ratio':>7}")

    def pair(values, unit):
        if values is None:
            return f"{'-':>9} {'-':>9} {'-':>7}" if unit else f"{'-':>12} {'-':>12} {'-':>7}"
        c, py = values
        if unit:  # times: Python / compiled
            return f"{c * 1e6:6.1f} us {py * 1e6:6.1f} us {py / c:6.1f}x"
        return f"{c:12,.0f} {py:12,.0f} {c / py:6.2f}x"  # rates: compiled / Python

    for name, branches, robot_ik, batch_rates in versus:
        print(f"{name:<20} {pair(branches, 'us')} {pair(robot_ik, 'us')} {pair(batch_rates, None)}")
    print("ratio = how many times faster the compiled kernel is, in the same run (batch: one core, all 8 branches)")


if __name__ == "__main__":
    main()
