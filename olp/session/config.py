"""Where olp keeps per-user files: settings, recent files, autosave recovery.

`$OLP_CONFIG_DIR` overrides the folder (tests point it at a temporary directory); otherwise the
platform's usual place: `$XDG_CONFIG_HOME/olp` or `~/.config/olp` on Linux, `%APPDATA%\\olp` on
Windows, `~/Library/Application Support/olp` on macOS.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ENV_VAR = "OLP_CONFIG_DIR"


def config_dir() -> Path:
    """The per-user olp folder (not created here)."""
    override = os.environ.get(ENV_VAR)
    if override:
        return Path(override)
    if sys.platform == "win32":
        base = Path(os.environ.get("APPDATA") or Path.home() / "AppData" / "Roaming")
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Application Support"
    else:
        base = Path(os.environ.get("XDG_CONFIG_HOME") or Path.home() / ".config")
    return base / "olp"


def recovery_dir() -> Path:
    """Autosaved copies of unsaved programs live here, never next to the user's files."""
    return config_dir() / "recovery"
