"""`olp gui` refuses clearly without a display, and reports a bad cell before opening a window."""

from __future__ import annotations

import os
import subprocess
import sys

from tests.gui.conftest import REPO


def run(args, **env_changes):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.update(env_changes, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, "-m", "olp", "gui", *args], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=60)


def test_without_a_display_it_says_so_and_exits_2():
    result = run(["cells/kuka_arc_welding"])
    assert result.returncode == 2
    assert "no display" in result.stderr and "xvfb-run" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_bad_cell_is_reported_before_any_window(tmp_path):
    result = run([str(tmp_path / "nowhere")], DISPLAY=":99")  # never reached: the cell fails first
    assert result.returncode == 2
    assert "olp gui: error:" in result.stderr and "Traceback" not in result.stderr


def test_help_lists_the_command():
    result = subprocess.run([sys.executable, "-m", "olp", "--help"], cwd=REPO, capture_output=True, text=True,
                            env=dict(os.environ, PYTHONPATH=str(REPO)))
    assert "gui" in result.stdout and "open the desktop application" in result.stdout
