"""List the installed post-processors (entry-point group olp.postprocessors, plus the built-ins)."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--verbose", action="store_true", help="also list each one's templates and settings")


def run(args: argparse.Namespace) -> int:
    from olp.post.registry import plugins

    rows, details, broken = [], [], []
    for name, ref in plugins().items():
        try:
            post = ref.load()
        except Exception as err:  # list a broken plugin instead of failing
            broken.append(f"{name}: cannot load {ref.target}: {type(err).__name__}: {err}")
            continue
        rows.append((name, post.vendor, post.language, " ".join(post.suffixes), "/".join(post.styles),
                     "yes" if getattr(post, "can_import", False) else "no", ref.origin))
        details.append((name, post))
    header = ("name", "vendor", "language", "files", "styles", "import", "from")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(len(header))]
    for row in [header] + rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip())
    for line in broken:
        print(f"broken: {line}")
    if args.verbose:
        for name, post in details:
            print(f"\n{name}: {post.description}")
            print(f"  templates: {', '.join(sorted(getattr(post, 'templates', {}))) or 'none'}")
            for key, value in sorted(getattr(post, "settings", {}).items()):
                print(f"  setting {key} = {value!r}")
    return 1 if broken and not rows else 0
