"""Rules of the architecture that a test can keep: Qt stays inside olp.gui; the CLI starts lazily."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
QT_MODULES = ("PySide6", "shiboken6", "pyqtgraph", "OpenGL", "PyQt5", "PyQt6")


def imported_modules(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.lineno, node.module


def test_nothing_outside_olp_gui_imports_qt():
    offenders = []
    for folder in ("olp", "postprocessors"):
        for path in (REPO / folder).rglob("*.py"):
            if path.relative_to(REPO).parts[:2] == ("olp", "gui"):
                continue
            for line, module in imported_modules(path):
                if module.split(".")[0] in QT_MODULES:
                    offenders.append(f"{path.relative_to(REPO)}:{line}: imports {module}")
    assert not offenders, "Qt belongs in olp.gui only:\n" + "\n".join(offenders)


def test_olp_help_imports_nothing_heavy():
    code = ("import sys; from olp.cli import main\n"
            "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            "heavy = [m for m in ('numpy', 'pybullet', 'lxml', 'trimesh', 'toppra', 'PySide6') if m in sys.modules]\n"
            "print('HEAVY:' + ','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, check=True)
    heavy = out.stdout.strip().splitlines()[-1]
    assert heavy == "HEAVY:", f"olp --help imported {heavy[6:]}: import it inside the subcommand's run()"


# The layers of olp, bottom first: a package may import itself and the packages of lower layers
# only. The top-level helpers errors, files, meshfiles, events and issues are at the bottom;
# olp.testing (assert_program_ok for users' pytest) plans and checks, so it stands on sim. sim,
# post and calibration are peers (none imports another). teach sits below controller: the pendant's teaching
# produces the same plain edit (olp.teach.edit.ProgramEdit) as curve teaching and recording; the
# controller runs without the editor, and session adapts both into undo steps. optimise (sequence,
# reach maps, placement) and planning (OMPL paths around collisions) plan and check like testing
# does; the GUI and the CLI call them. fleet (olp check-all) checks many programs as testing does.
LAYERS = (
    ("errors",), ("files", "meshfiles", "events", "issues", "native"),
    ("geometry",), ("robot",), ("cell",), ("program",), ("motion",), ("sim", "post", "calibration"), ("testing", "optimise", "planning"),
    ("fleet",), ("teach",), ("controller",), ("session",), ("gui",), ("cli",),
)
LAYER = {name: rank for rank, names in enumerate(LAYERS) for name in names}

# Imports against the order outside the controller/teach/session work, to be removed by the
# sessions that own those packages: "file:line -> module".
ALLOWED = {
    "olp/robot/urdf.py:464 -> olp.cell.xmlfile",  # the robot reader borrows the cell's XML reading
}


def _package(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if parts[0] == "olp" and len(parts) > 1 else None


def layer_violations() -> list[str]:
    found = []
    for path in sorted((REPO / "olp").rglob("*.py")):
        rel = path.relative_to(REPO)
        own = rel.parts[1].removesuffix(".py") if len(rel.parts) > 2 or rel.parts[1] != "__init__.py" else None
        if own in (None, "__main__", "__init__") or own not in LAYER:
            continue
        for line, module in imported_modules(path):
            other = _package(module)
            if other is None or other == own or other not in LAYER:
                continue
            if LAYER[other] >= LAYER[own]:
                found.append(f"{rel.as_posix()}:{line} -> {module}")
    return found


def test_packages_import_only_lower_layers():
    """errors < files, meshfiles, events, issues < geometry < robot < cell < program < motion <
    sim, post, calibration < testing < teach < controller < session < gui < cli; imports inside functions
    count too."""
    found = layer_violations()
    new = [v for v in found if v not in ALLOWED]
    assert not new, "imports against the layer order:\n" + "\n".join(new)
    stale = sorted(set(ALLOWED) - set(found))
    assert not stale, "allowed imports that are gone (remove them from ALLOWED):\n" + "\n".join(stale)


def test_every_package_has_a_layer():
    packages = {p.name for p in (REPO / "olp").iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    modules = {p.stem for p in (REPO / "olp").glob("*.py")} - {"__init__", "__main__"}
    assert packages | modules <= set(LAYER), sorted((packages | modules) - set(LAYER))
