"""Starting the application: display check, QApplication set-up, the main window."""

from __future__ import annotations

import os
import sys


def display_problem() -> str | None:
    """Why no window can open here, or None if a display is available."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        if os.environ.get("QT_QPA_PLATFORM", "").startswith(("offscreen", "minimal")):
            return "QT_QPA_PLATFORM is offscreen: the 3D view needs OpenGL on a real (or Xvfb) display"
        return "no display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
    return None


def application(argv=None):
    """The QApplication (created once), styled, with OpenGL contexts shared between views."""
    from PySide6 import QtCore, QtWidgets

    app = QtWidgets.QApplication.instance()
    if app is None:
        QtCore.QCoreApplication.setAttribute(QtCore.Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
        app = QtWidgets.QApplication(list(argv or sys.argv[:1]))
        app.setApplicationName("olp")
        app.setOrganizationName("olp")
        from olp.gui import style

        style.apply(app)
    return app


def main_window(doc=None, settings=None, size=None):
    """A shown MainWindow on an open Document (or on nothing); offers crash recovery.
    `size` (w, h) fixes the window size (screenshots, benchmarks)."""
    from olp.gui.main_window import MainWindow

    window = MainWindow(settings)
    if size is not None:
        window.resize(*size)
    window.show()
    if doc is not None:
        window.show_document(doc)
    else:
        window.offer_orphan_recoveries()
    return window


def run(cell=None, program=None, argv=None, pendant: bool = False) -> int:
    """Open `cell`/`program` (an OlpError about them is raised before any window opens);
    `pendant` adds the virtual teach pendant dock."""
    from olp.session import Document

    doc = Document.open(cell, program) if cell is not None else None
    app = application(argv)
    window = main_window(doc)
    if pendant:
        from olp.gui.pendant import attach_pendant

        attach_pendant(window)
    window.raise_()
    _close_on_ctrl_c(app, window)
    return app.exec()


def _close_on_ctrl_c(app, window) -> None:
    """Ctrl+C in the terminal closes the window (asking about unsaved changes) instead of being
    swallowed by Qt's event loop: a timer lets Python look at its signals now and then."""
    import signal

    from PySide6.QtCore import QTimer

    signal.signal(signal.SIGINT, lambda *_: QTimer.singleShot(0, window.close))
    timer = QTimer(app)
    timer.timeout.connect(lambda: None)
    timer.start(250)
