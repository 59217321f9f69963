"""Export: choose an installed post-processor and its style and settings, preview the files it
would write, then write them to a folder. The text comes from olp.post through olp.session."""

from __future__ import annotations

from pathlib import Path

from PySide6 import QtGui, QtWidgets
from PySide6.QtCore import Qt

from olp.gui import style
from olp.session import services, snapshot


class ExportDialog(QtWidgets.QDialog):
    def __init__(self, doc, settings, trajectory=None, parent=None) -> None:
        super().__init__(parent)
        self.setWindowTitle(f"Export {doc.program.name}")
        self.resize(980, 680)
        self.doc, self.settings, self.trajectory = doc, settings, trajectory
        self.preview: services.ExportPreview | None = None
        self.quiet = False  # True: no confirmation box after writing (scripts, tests)
        self.written: list = []
        self.posts = [p for p in services.post_processors() if p.error is None]
        self.post_combo = QtWidgets.QComboBox()
        for post in self.posts:
            self.post_combo.addItem(f"{post.vendor} {post.language} ({post.name})".strip(), post.name)
        default = services.default_post(snapshot(doc))
        names = [p.name for p in self.posts]
        if default in names:
            self.post_combo.setCurrentIndex(names.index(default))
        self.style_combo = QtWidgets.QComboBox()
        self.settings_form = QtWidgets.QFormLayout()
        self._setting_editors: dict[str, QtWidgets.QWidget] = {}
        self.description = QtWidgets.QLabel()
        self.description.setWordWrap(True)
        self.description.setStyleSheet("color: #4a5260;")
        self.tabs = QtWidgets.QTabWidget()
        self.issues = QtWidgets.QListWidget()
        self.issues.setWordWrap(True)
        self.issues.setAlternatingRowColors(True)
        self.issues.setMinimumHeight(120)
        self.folder = QtWidgets.QLineEdit(settings.get("export_folder") or str(self._default_folder()))
        browse = QtWidgets.QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        self.write_button = QtWidgets.QPushButton("Write files")
        self.write_button.setDefault(True)
        self.write_button.clicked.connect(self.write)
        close = QtWidgets.QPushButton("Close")
        close.clicked.connect(self.reject)

        options = QtWidgets.QFormLayout()
        options.addRow("Post-processor", self.post_combo)
        options.addRow("Style", self.style_combo)
        left = QtWidgets.QVBoxLayout()
        left.addLayout(options)
        left.addWidget(self.description)
        settings_box = QtWidgets.QGroupBox("Settings")
        settings_box.setLayout(self.settings_form)
        left.addWidget(settings_box)
        left.addWidget(QtWidgets.QLabel("<b>Issues</b>"))
        left.addWidget(self.issues, 1)
        side = QtWidgets.QWidget()
        side.setLayout(left)
        side.setFixedWidth(300)
        middle = QtWidgets.QHBoxLayout()
        middle.addWidget(side)
        middle.addWidget(self.tabs, 1)
        bottom = QtWidgets.QHBoxLayout()
        bottom.addWidget(QtWidgets.QLabel("Folder"))
        bottom.addWidget(self.folder, 1)
        bottom.addWidget(browse)
        bottom.addWidget(self.write_button)
        bottom.addWidget(close)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addLayout(middle, 1)
        layout.addLayout(bottom)
        self.post_combo.currentIndexChanged.connect(self._post_changed)
        self.style_combo.currentIndexChanged.connect(lambda _i: self.refresh())
        self._post_changed()

    def _default_folder(self) -> Path:
        return self.doc.cell_path.parent / "export" / self.doc.program.name

    def _browse(self) -> None:
        folder = QtWidgets.QFileDialog.getExistingDirectory(self, "Export to folder", self.folder.text())
        if folder:
            self.folder.setText(folder)

    @property
    def post(self):
        index = self.post_combo.currentIndex()
        return self.posts[index] if 0 <= index < len(self.posts) else None

    def _post_changed(self) -> None:
        post = self.post
        self.style_combo.blockSignals(True)
        self.style_combo.clear()
        if post is not None:
            self.style_combo.addItems(list(post.styles))
            self.description.setText(post.description)
        self.style_combo.blockSignals(False)
        while self.settings_form.rowCount():
            self.settings_form.removeRow(0)
        self._setting_editors = {}
        for name, default in (post.settings.items() if post else []):
            editor = self._setting_editor(default)
            self._setting_editors[name] = editor
            self.settings_form.addRow(name.replace("_", " ").capitalize(), editor)
        self.refresh()

    def _setting_editor(self, default):
        if isinstance(default, bool):
            editor = QtWidgets.QCheckBox()
            editor.setChecked(default)
            editor.toggled.connect(lambda _v: self.refresh())
        elif isinstance(default, int):
            editor = QtWidgets.QSpinBox()
            editor.setRange(-10**6, 10**6)
            editor.setValue(default)
            editor.editingFinished.connect(self.refresh)
        elif isinstance(default, float):
            editor = QtWidgets.QDoubleSpinBox()
            editor.setRange(-1e9, 1e9)
            editor.setDecimals(3)
            editor.setValue(default)
            editor.editingFinished.connect(self.refresh)
        else:
            editor = QtWidgets.QLineEdit("" if default is None else str(default))
            editor.editingFinished.connect(self.refresh)
        return editor

    def _settings_values(self) -> dict:
        values = {}
        for name, editor in self._setting_editors.items():
            if isinstance(editor, QtWidgets.QCheckBox):
                values[name] = editor.isChecked()
            elif isinstance(editor, (QtWidgets.QSpinBox, QtWidgets.QDoubleSpinBox)):
                values[name] = editor.value()
            else:
                values[name] = editor.text()
        return values

    def refresh(self) -> None:
        """Run the post-processor and show its files (nothing is written)."""
        self.tabs.clear()
        post = self.post
        if post is None:
            status = services.post_status()
            self._message(f"No post-processor available: {status.reason}")
            self.write_button.setEnabled(False)
            return
        QtWidgets.QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            self.preview = services.export_preview(snapshot(self.doc), post.name, self.style_combo.currentText(),
                                                   self._settings_values(), trajectory=self.trajectory)
        finally:
            QtWidgets.QApplication.restoreOverrideCursor()
        if self.preview.error:
            self._message(self.preview.error)
            self.write_button.setEnabled(False)
            return
        mono = QtGui.QFont(style.MONO)
        mono.setPointSizeF(9.0)
        for name, text in self.preview.files.items():
            view = QtWidgets.QPlainTextEdit(text)
            view.setReadOnly(True)
            view.setFont(mono)
            view.setLineWrapMode(QtWidgets.QPlainTextEdit.LineWrapMode.NoWrap)
            self.tabs.addTab(view, name)
        self.issues.clear()
        order = {"error": 0, "warning": 1, "info": 2}
        for issue in sorted(self.preview.issues, key=lambda i: order.get(i.severity, 3)):
            item = QtWidgets.QListWidgetItem(f"{issue.severity}: {issue.message}")
            item.setForeground(style.SEVERITY.get(issue.severity, style.TEXT))
            item.setToolTip(issue.message)
            self.issues.addItem(item)
        if not self.preview.issues:
            self.issues.addItem("No issues.")
        self.write_button.setEnabled(True)

    def _message(self, text: str) -> None:
        label = QtWidgets.QLabel(text)
        label.setWordWrap(True)
        label.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.tabs.addTab(label, "nothing to show")
        self.issues.clear()

    def write(self) -> list:
        if self.preview is None or self.preview.error:
            return []
        folder = Path(self.folder.text()).expanduser()
        try:
            written = self.preview.write(folder)
        except Exception as err:  # an OlpError or OSError: say it, keep the dialog open
            QtWidgets.QMessageBox.warning(self, "Export", f"Could not write the files:\n{err}")
            return []
        self.settings["export_folder"] = str(folder)
        self.written = written
        if not self.quiet:
            QtWidgets.QMessageBox.information(self, "Export", "Wrote:\n" + "\n".join(str(p) for p in written))
        return written
