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
