"""Motion-planning benchmark: plan a 200-move mixed program on every robot, against its duration.

The program (the same recipe for every robot, fixed seed): PTPs to joint and Cartesian targets,
LINs, CIRCs and a few SPLINEs around a comfortable working configuration, about half of them
ending in a zone (blended), speeds a programmer would use. Each move is first checked alone so
the program is plannable; then the whole program is planned and timed (best of `--repeat` runs).
Goal (issue 15): planning at least 200x faster than the program runs on every robot (program
duration / planning CPU time). Both the wall-clock and the process CPU time are printed (best run
each); on a busy machine the CPU time is the fairer figure, and the ratio uses it. As a yardstick
measured in the same run, on the same machine under the same load: the batched TCP pose and
Jacobian of every sample of the planned trajectory (`olp.robot.batch.tcp_jacobian`, which the
planner itself calls once for the trajectory's TCP); the table prints planning time over it.

    python bench/motion.py [--robot NAME] [--moves 200] [--repeat 3] [--layers]

--layers: where the planning time goes, per package (olp.robot, olp.motion, olp.geometry, ...):
each function's own time plus that of the library code (numpy, scipy, toppra) it calls directly,
from one planning run under cProfile (its per-call overhead weighs many small calls more: shares,
not timings).
"""

from __future__ import annotations

import argparse
import collections
import cProfile
import os
import pstats
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from olp.geometry import Pose  # noqa: E402
from olp.motion import MotionError, plan_instructions  # noqa: E402
from olp.program import CartesianTarget, Circ, JointTarget, Lin, Ptp, Spline  # noqa: E402
from olp.robot.batch import tcp_jacobian  # noqa: E402
from olp.robot.library import load_robot, robot_names  # noqa: E402

GOAL = 200.0  # x real time, every robot (issue 15)

WORKING = {  # degrees: away from singularities and limits
    "kuka_kr6_r900_sixx": (0, -90, 90, 0, 45, 0),
    "kuka_kr16_2": (0, -90, 90, 0, 45, 0),
    "abb_irb120": (0, 20, 10, 0, 50, 0),
    "abb_irb2600": (0, 20, 10, 0, 50, 0),
    "ur5e": (0, -100, 100, -90, -90, 0),
}
STEP = np.array([0.35, 0.2, 0.2, 0.4, 0.3, 0.5])  # rad: how far one move may take each axis


def _pose(robot, q) -> CartesianTarget:
    return CartesianTarget(Pose.from_matrix(robot.fk_matrix(q)))


def mixed_program(robot, n_moves: int, seed: int = 1) -> tuple[np.ndarray, list]:
    rng = np.random.default_rng(seed)
    home = np.radians(WORKING.get(robot.name, np.degrees(robot.home)))
    lower, upper = robot.lower + 0.3, robot.upper - 0.3
    q, moves = home.copy(), []
    while len(moves) < n_moves:
        q_next = np.clip(q + rng.uniform(-1, 1, robot.dof) * STEP, lower, upper)
        q_next = home + np.clip(q_next - home, -0.8, 0.8)  # stay in the working area
        kind = rng.choice(["ptp", "ptp_pose", "lin", "lin", "circ", "spline"], p=[0.2, 0.1, 0.3, 0.15, 0.17, 0.08])
        zone = float(rng.uniform(0.005, 0.03)) if rng.random() < 0.5 else None
        if kind == "ptp":
            move = Ptp(JointTarget(tuple(q_next)), speed=float(rng.uniform(0.3, 1.0)),
                       zone_fraction=float(rng.uniform(0.2, 0.8)) if zone else None)
        elif kind == "ptp_pose":
            move = Ptp(CartesianTarget(_pose(robot, q_next).pose, joints_hint=tuple(q_next)), zone=zone)
        elif kind == "lin":
            move = Lin(_pose(robot, q_next), speed=float(rng.uniform(0.1, 0.5)), zone=zone)
        elif kind == "circ":
            q_via = 0.5 * (q + q_next) + rng.uniform(-0.1, 0.1, robot.dof)
            move = Circ(_pose(robot, q_via), _pose(robot, q_next), speed=float(rng.uniform(0.05, 0.2)), zone=zone)
        else:
            q_mid = 0.5 * (q + q_next) + rng.uniform(-0.1, 0.1, robot.dof)
            move = Spline((_pose(robot, q_mid), _pose(robot, q_next)), speed=float(rng.uniform(0.1, 0.3)), zone=zone)
        try:
            alone = plan_instructions(robot, [move], start=q)
        except MotionError:
            continue  # this target would make the program unplannable: draw another
        moves.append(move)
        q = alone.q[-1]
    return home, moves


def bench(name: str, n_moves: int, repeat: int) -> dict:
    robot = load_robot(name)
    start, moves = mixed_program(robot, n_moves)
    plan_instructions(robot, moves[:5], start=start)  # warm caches and imports
    wall, cpu, traj = np.inf, np.inf, None
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        traj = plan_instructions(robot, moves, start=start)
        wall, cpu = min(wall, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    yardstick = np.inf
    for _ in range(repeat):
        c0 = time.process_time()
        tcp_jacobian(robot.chain, traj.q, np.eye(4))
        yardstick = min(yardstick, time.process_time() - c0)
    kinds = {k: sum(type(m).__name__ == k for m in moves) for k in ("Ptp", "Lin", "Circ", "Spline")}
    blended = sum(1 for m in moves if m.zone or getattr(m, "zone_fraction", None))
    return dict(robot=name, moves=len(moves), kinds=kinds, blended=blended, duration=traj.duration,
                wall=wall, plan=cpu, ratio=traj.duration / cpu, samples=len(traj.t), warnings=len(traj.warnings),
                yardstick=yardstick, program=(robot, start, moves))


def layers(robot, start, moves) -> dict[str, float]:
    """Share of one planning run's time per olp package (the library code a function calls
    directly counted with that function's package)."""
    profile = cProfile.Profile()
    profile.enable()
    plan_instructions(robot, moves, start=start)
    profile.disable()
    stats = pstats.Stats(profile).stats

    def package(filename: str) -> str | None:
        parts = filename.replace(os.sep, "/").split("/olp/")
        return None if len(parts) < 2 else "olp." + parts[-1].split("/")[0].removesuffix(".py")

    share: collections.Counter = collections.Counter()
    for (filename, _, _), (_, _, own, _, callers) in stats.items():
        mine = package(filename)
        if mine is not None:
            share[mine] += own
            continue
        for (caller, _, _), (_, _, _, inclusive) in callers.items():
            if package(caller) is not None:
                share[package(caller)] += inclusive
    total = sum(share.values()) or 1.0
    return {k: v / total for k, v in share.most_common()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", action="append", help="robot name (repeatable); default: all")
    parser.add_argument("--moves", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--layers", action="store_true", help="print where the planning time goes, per package")
    args = parser.parse_args()
    worst = (np.inf, "")
    names = args.robot or [n for n in robot_names() if n in WORKING] + [n for n in robot_names() if n not in WORKING]
    print(f"{'robot':22} {'moves':>5} {'P/L/C/S':>13} {'blend':>5} {'program s':>10} {'wall s':>7} {'cpu s':>7} "
          f"{'ms/move':>7} {'x real time':>11} {'samples':>8} {'FK+J ms':>8} {'plan/FK+J':>9}")
    programs = []
    for name in names:
        r = bench(name, args.moves, args.repeat)
        programs.append((name, r["program"]))
        k = r["kinds"]
        mix = f"{k['Ptp']}/{k['Lin']}/{k['Circ']}/{k['Spline']}"
        verdict = "ok" if r["ratio"] >= GOAL else "BELOW GOAL"
        worst = min(worst, (r["ratio"], r["robot"]))
        print(f"{r['robot']:22} {r['moves']:5d} {mix:>13} {r['blended']:5d} {r['duration']:10.1f} "
              f"{r['wall']:7.2f} {r['plan']:7.2f} "
              f"{1000 * r['plan'] / r['moves']:7.1f} {r['ratio']:10.0f}x {r['samples']:8d} "
              f"{1000 * r['yardstick']:8.1f} {r['plan'] / r['yardstick']:8.0f}x  {verdict}")
    print(f"slowest planning: {worst[0]:.0f}x faster than real time ({worst[1]}); goal: >= {GOAL:.0f}x on every "
          "robot (program duration / planning CPU time)")
    if args.layers:
        print("share of planning time per package (cProfile: own time plus the library code called directly)")
        for name, program in programs:
            print(f"{name:22} " + "  ".join(f"{k} {100 * v:.0f}%" for k, v in layers(*program).items() if v >= 0.005))


if __name__ == "__main__":
    main()
