"""List the robots in the library (shipped ones and those in $OLP_ROBOT_PATH)."""

from __future__ import annotations


def add_arguments(parser) -> None:
    parser.add_argument("--paths", action="store_true", help="also print each robot's folder")


def run(args) -> int:
    from olp.robot.library import library_dirs, load_robot, robot_dirs

    rows = []
    for name, folder in robot_dirs().items():
        robot = load_robot(str(folder))
        c = robot.controller
        rows.append((name, c.display_name, c.vendor, c.language, str(robot.dof),
                     f"{c.reach_m * 1000:.0f}" if c.reach_m else "-",
                     f"{c.payload_kg:g}" if c.payload_kg else "-", robot.solver, str(folder)))
    header = ("robot", "model", "vendor", "language", "axes", "reach mm", "payload kg", "IK", "folder")
    columns = len(header) if args.paths else len(header) - 1
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(columns)]
    for row in [header] + rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(row[:columns], widths)).rstrip())
    if not rows:
        print("no robots found in: " + ", ".join(str(d) for d in library_dirs()))
    return 0
