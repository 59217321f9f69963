"""Loading olp's compiled kernels (C extensions built by setup.py, all optional).

Each kernel has a Python reference beside it. `load` gives the extension module, or None when it is
not built, does not import, or the environment sets OLP_PURE_PYTHON=1 (then every caller runs its
Python code, with the same answers).
"""

from __future__ import annotations

import importlib
import os


def pure_python() -> bool:
    """True where the environment asks for the Python code only (OLP_PURE_PYTHON set and not 0)."""
    return os.environ.get("OLP_PURE_PYTHON", "").strip() not in ("", "0")


def load(module: str):
    """The compiled extension `module` (dotted name), or None (see the module text)."""
    if pure_python():
        return None
    try:
        return importlib.import_module(module)
    except ImportError:
        return None
