"""The bundled demo cells: `cells/<name>/cell.xml` in the checkout, or `olp/data/cells` in a wheel."""

from __future__ import annotations

from pathlib import Path

_CANDIDATES = (
    Path(__file__).resolve().parents[2] / "cells",
    Path(__file__).resolve().parents[1] / "data" / "cells",
)


def demo_cells_dir() -> Path | None:
    return next((c for c in _CANDIDATES if c.is_dir()), None)


def demo_cells() -> dict[str, Path]:
    """name -> folder of every bundled cell."""
    base = demo_cells_dir()
    if base is None:
        return {}
    return {f.name: f for f in sorted(base.iterdir()) if (f / "cell.xml").is_file()}
