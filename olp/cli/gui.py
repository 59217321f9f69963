"""Open the desktop application: the 3D cell, the program editor, simulation, checks and export.

CELL is a cell folder or its cell.xml; PROGRAM a program file or the name of one in CELL/programs/
(default: the cell's first program). Without a display it says so and exits with code 2.
"""

from __future__ import annotations

import argparse
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("cell", nargs="?", help="cell folder or cell.xml")
    parser.add_argument("program", nargs="?", help="program file, or a program name in CELL/programs/")
    parser.add_argument("--pendant", action="store_true",
                        help="open the virtual teach pendant dock (the 3D robot then follows the pendant)")


def run(args: argparse.Namespace) -> int:
    from olp.gui.app import display_problem

    problem = display_problem()
    if problem:
        print(f"olp gui: cannot open a window: {problem}.", file=sys.stderr)
        print("  hint: run it on a desktop session, over ssh -X, or under xvfb-run; "
              "`olp demo` works without a display", file=sys.stderr)
        return 2
    if args.program and not args.cell:
        print("olp gui: give the cell before the program", file=sys.stderr)
        return 2
    try:
        from olp.gui.app import run as run_app
    except ImportError as err:  # PySide6 or pyqtgraph missing from this environment
        print(f"olp gui: the desktop application needs {err.name or err}: install olp with its GUI "
              "dependencies", file=sys.stderr)
        return 2
    return run_app(args.cell, args.program, pendant=args.pendant)
