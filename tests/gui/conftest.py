"""GUI tests drive the real main window (pytest-qt) under a display with OpenGL (Xvfb + Mesa in CI).

Without a display or without OpenGL every test marked `gui` is skipped with the reason. Screenshots
go to tests/_artifacts/gui/. Each test gets its own config folder ($OLP_CONFIG_DIR) and private
copies of the demo cells, so nothing in the checkout is written.
"""

from __future__ import annotations

import atexit
import os
import shutil
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CELLS = REPO / "cells"
SHOTS = REPO / "tests" / "_artifacts" / "gui"
WINDOW_SIZE = (1600, 1000)


def _own_display_per_worker() -> None:
    """Parallel workers (pytest -n 2) each get a private Xvfb: windows of two processes on one
    X server without a window manager take the focus from each other, and window shortcuts only
    fire in the active window."""
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1") or 1)
    xvfb = shutil.which("Xvfb")
    if workers < 2 or not os.environ.get("DISPLAY") or xvfb is None or os.environ.get("OLP_TEST_OWN_DISPLAY"):
        return
    read, write = os.pipe()
    server = subprocess.Popen([xvfb, "-displayfd", str(write), "-screen", "0", "1600x1000x24", "+extension", "GLX",
                               "+render", "-noreset", "-nolisten", "tcp"], pass_fds=(write,),
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    with os.fdopen(read) as pipe:
        number = pipe.readline().strip()
    if not number:
        server.kill()
        return
    atexit.register(lambda: (server.terminate(), server.wait(10)))
    os.environ["DISPLAY"] = f":{number}"
    os.environ["OLP_TEST_OWN_DISPLAY"] = "1"


_own_display_per_worker()


@lru_cache(maxsize=1)
def gui_unavailable() -> str | None:
    """Why the GUI cannot be tested here (None: it can)."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (run under xvfb-run, as scripts/test does)"
    try:
        from PySide6 import QtCore, QtGui, QtWidgets
        import pyqtgraph.opengl  # noqa: F401
    except ImportError as err:
        return f"GUI packages missing: {err}"
    QtCore.QCoreApplication.setAttribute(QtCore.Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication([sys.argv[0]])
    surface = QtGui.QOffscreenSurface()
    surface.create()
    context = QtGui.QOpenGLContext()
    if not context.create() or not context.makeCurrent(surface):
        return "no OpenGL context (install Mesa; QT_QPA_PLATFORM must not be offscreen)"
    context.doneCurrent()
    app.setQuitOnLastWindowClosed(False)
    return None


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.get_closest_marker("gui") is not None:
            reason = gui_unavailable()
            if reason:
                item.add_marker(pytest.mark.skip(reason=reason))


@pytest.fixture
def config_dir(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "config"
    monkeypatch.setenv("OLP_CONFIG_DIR", str(folder))
    return folder


@pytest.fixture
def cell_copy(tmp_path):
    def copy(name: str) -> Path:
        target = tmp_path / "cells" / name
        if not target.exists():
            shutil.copytree(CELLS / name, target)
        return target

    return copy


@pytest.fixture
def shot():
    """shot(widget, name): save a screenshot of a widget (GL content included) as PNG."""
    SHOTS.mkdir(parents=True, exist_ok=True)

    def save(widget, name: str) -> Path:
        from olp.gui import screenshot

        path = SHOTS / f"{name}.png"
        assert screenshot.save(widget, path), f"could not write {path}"
        return path

    return save


@pytest.fixture
def make_window(qapp, qtbot, config_dir, monkeypatch):
    """make_window(cell, program=None) -> a shown MainWindow of the standard size on that cell."""
    from olp.gui import style
    from olp.gui.app import main_window
    from olp.gui.main_window import MainWindow
    from olp.session import Document

    style.apply(qapp)
    monkeypatch.setattr(MainWindow, "ask_unsaved", lambda self: "discard")
    monkeypatch.setattr(MainWindow, "ask_restore", lambda self, recovery: True)
    windows = []

    def make(cell=None, program=None):
        doc = Document.open(cell, program) if cell is not None else None
        window = main_window(doc, size=WINDOW_SIZE)
        qtbot.addWidget(window)
        qtbot.waitExposed(window)
        window.activateWindow()  # window shortcuts (Space, Ctrl+Z) need the active window
        qtbot.waitUntil(window.isActiveWindow, timeout=5000)
        window.simulation.wait_for_plan()
        settle(qtbot)
        windows.append(window)
        return window

    yield make
    for window in windows:
        window.simulation.playback.pause()
        window.checks.cancel()
        qtbot.waitUntil(lambda: not window.checks.running, timeout=20000)


def settle(qtbot, ms: int = 150) -> None:
    """Let queued events, timers and repaints run."""
    qtbot.wait(ms)
