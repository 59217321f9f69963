"""Window layout and settings for the main window (a mixin of MainWindow): default dock sizes,
geometry and dock state saved in olp.session's Settings, reset to the default layout."""

from __future__ import annotations

import base64

from PySide6 import QtCore
from PySide6.QtCore import Qt


class WindowLayout:
    """Needs from the window: settings, the docks, sim_bar, simulation, actions, view."""

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if not self._sized:  # dock sizes only take once the window is laid out
            self._sized = True
            QtCore.QTimer.singleShot(0, self._default_sizes)

    def _default_sizes(self) -> None:
        width, height = self.width(), self.height()
        self.resizeDocks([self.program_dock, self.properties_dock],
                         [max(540, int(width * 0.32)), max(320, int(width * 0.2))], Qt.Orientation.Horizontal)
        self.resizeDocks([self.plots_dock], [max(250, int(height * 0.28))], Qt.Orientation.Vertical)
        QtCore.QTimer.singleShot(0, self.view.fit_all)

    def default_geometry(self) -> None:
        """85 % of the screen, centred: room for the docks and a useful 3D view."""
        screen = self.screen().availableGeometry()
        self.resize(max(1100, int(screen.width() * 0.85)), max(720, int(screen.height() * 0.85)))
        frame = self.frameGeometry()
        frame.moveCenter(screen.center())
        self.move(frame.topLeft())

    def reset_layout(self) -> None:
        self.restoreState(self._default_state)
        for dock in (self.program_dock, self.properties_dock, self.plots_dock):
            dock.show()
        self._default_sizes()

    def _restore_layout(self) -> None:
        window = self.settings["window"] or {}
        if not window.get("geometry"):
            self.default_geometry()
        try:
            if window.get("geometry"):
                self.restoreGeometry(QtCore.QByteArray(base64.b64decode(window["geometry"])))
            if window.get("state"):
                self._sized = self.restoreState(QtCore.QByteArray(base64.b64decode(window["state"])))
        except (ValueError, TypeError):
            pass  # a damaged entry: keep the default layout
        self.sim_bar.override.setValue(int(self.settings["override_percent"]))
        rate = float(self.settings["playback_rate"])
        index = self.sim_bar.rate.findData(rate)
        if index >= 0:
            self.sim_bar.rate.setCurrentIndex(index)
        self.actions["loop"].setChecked(bool(self.settings["loop_playback"]))
        self.simulation.playback.loop = bool(self.settings["loop_playback"])

    def _save_settings(self) -> None:
        self.settings["window"] = {
            "geometry": base64.b64encode(bytes(self.saveGeometry())).decode("ascii"),
            "state": base64.b64encode(bytes(self.saveState())).decode("ascii"),
        }
        try:
            self.settings.save()
        except OSError as err:
            self.show_problem(f"Settings not saved: {err}")
