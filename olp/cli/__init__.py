"""The `olp` command. Each subcommand is a small module in `olp.cli`; imports stay lazy."""

from __future__ import annotations

import argparse
import importlib
import sys

from olp.errors import OlpError

# name -> (module in olp.cli, one-line help). Modules define add_arguments(parser) and run(args) -> int,
# and import anything heavy inside run().
COMMANDS: dict[str, tuple[str, str]] = {
    "demo": ("demo", "run the headless demo on the bundled robots and cells"),
    "robots": ("robots", "list the robots in the library"),
    "robot": ("robot_info", "show a robot's data, FK/IK and configuration flags at a pose"),
    "show": ("show", "print a summary of a cell and, optionally, one of its programs"),
    "check": ("check", "check a program: reach, limits, singularities, collisions, cycle time"),
    "run": ("run", "simulate a program: cycle time, instruction timing, joint trace as CSV"),
    "render": ("render", "render a picture of a cell and a program's path (PNG)"),
    "gui": ("gui", "open the desktop application"),
    "export": ("export", "post-process a program to controller text (KUKA KRL, ABB RAPID ...)"),
    "import": ("import_", "read a controller program (.src, .mod ...) into an olp program file"),
    "posts": ("posts", "list the installed post-processors"),
}


def build_parser() -> argparse.ArgumentParser:
    from olp import __version__

    parser = argparse.ArgumentParser(
        prog="olp",
        description="olp: offline programming and teach-pendant simulation for industrial robots.",
    )
    parser.add_argument("--version", action="version", version=f"olp {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module_name, help_text) in COMMANDS.items():
        module = importlib.import_module(f"olp.cli.{module_name}")
        p = sub.add_parser(name, help=help_text, description=getattr(module, "__doc__", None))
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        return int(args._module.run(args) or 0)
    except OlpError as err:
        print(f"olp {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("olp: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
