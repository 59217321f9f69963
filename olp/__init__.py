"""olp: offline programming and teach-pendant simulation for industrial robots.

Heavy modules load lazily so that `olp --help` and `import olp` stay fast.
"""

from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["load_robot", "robot_names", "OlpError", "__version__"]


def __getattr__(name: str):
    if name in ("load_robot", "robot_names"):
        from olp.robot import library

        return getattr(library, name)
    if name == "OlpError":
        from olp.errors import OlpError

        return OlpError
    raise AttributeError(f"module 'olp' has no attribute {name!r}")
