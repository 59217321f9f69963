"""The headless demo: the robot library with forward and inverse kinematics at each robot's home."""

from __future__ import annotations


def add_arguments(parser) -> None:
    parser.add_argument("--quiet", action="store_true", help="print only the summary line")


def run(args) -> int:
    import time

    import numpy as np

    from olp.robot.library import load_robot, robot_names

    names = robot_names()
    worst = 0.0
    for name in names:
        robot = load_robot(name)
        q = robot.home
        pose = robot.fk(q)
        start = time.perf_counter()
        result = robot.ik(pose, near=q)
        elapsed = time.perf_counter() - start
        found = bool(result) and float(np.max(np.abs(result.best - q))) < 1e-9
        errors = [max(pose.distance(robot.fk(s))) for s in result.solutions]
        worst = max([worst] + errors)
        if not args.quiet:
            flags = robot.config_flags(q)
            x, y, z, a, b, c = (v + 0.0 for v in np.round(pose.to_kuka_abc(), 6))  # no "-0.0"
            print(f"{robot.controller.display_name}")
            print(f"  home {', '.join(f'{n} {v:g}' for n, v in zip(robot.axis_names, np.round(robot.to_controller_deg(q), 6)))} deg")
            print(f"  flange X {x:.1f} Y {y:.1f} Z {z:.1f} mm, A {a:.1f} B {b:.1f} C {c:.1f} deg;"
                  f" KUKA {flags.kuka}; ABB cf {flags.abb}")
            count = f"{len(result)} solution{'s' if len(result) != 1 else ''}"
            print(f"  IK ({robot.solver}): {count} in {elapsed * 1e3:.2f} ms, home found: "
                  f"{'yes' if found else 'NO'}, worst FK error {max(errors, default=0):.1e}")
    print(f"demo: {len(names)} robots, worst IK round-trip error {worst:.1e} (m or rad)")
    return 0
