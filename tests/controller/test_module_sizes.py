"""The controller's parts stay small (issue 15): each module one thing a reader can hold in one
sitting, the facade delegation only. A module that outgrows this is split along what it does."""

from __future__ import annotations

from tests.conftest import REPO

MOST = 310  # lines: "at most ~300"


def test_every_controller_module_is_at_most_about_300_lines():
    sizes = {path.name: len(path.read_text(encoding="utf-8").splitlines())
             for path in sorted((REPO / "olp" / "controller").glob("*.py"))}
    over = {name: n for name, n in sizes.items() if n > MOST}
    assert not over, f"olp/controller modules over {MOST} lines (split them along their responsibilities): {over}"
