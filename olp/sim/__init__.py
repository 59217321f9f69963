"""Simulation and checks in PyBullet (DIRECT mode, one client per world).

    from olp.sim import check_program
    report = check_program(cell, program)      # plan, then every check -> CheckReport
    print(report.to_text()); report.ok

Modules: `world` (the PyBullet world of a cell), `shapes` (collision geometry), `bounds` and
`sweep` (collision checking by conservative advancement), `carry` (gripped parts), `reach`,
`motion_checks` (limits, speeds, singularities), `checks` (all of it), `report` (Issue,
CheckReport; text, JSON, JUnit), `render` (offscreen pictures). Imports stay lazy.
"""

from __future__ import annotations

_EXPORTS = {
    "check_program": "olp.sim.checks",
    "check_path": "olp.sim.checks",
    "CheckOptions": "olp.sim.checks",
    "CheckReport": "olp.sim.report",
    "Issue": "olp.sim.report",
    "JointPath": "olp.sim.path",
    "World": "olp.sim.world",
    "render_cell": "olp.sim.render",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        import importlib

        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'olp.sim' has no attribute {name!r}")
