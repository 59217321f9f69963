"""The Qt side of the open document: re-announces olp.session's events as Qt signals and keeps
the view state every panel shares (the selected line). Panels connect here once; opening
another file swaps the document underneath without reconnecting anything."""

from __future__ import annotations

from PySide6.QtCore import QObject, Signal


class DocumentHolder(QObject):
    replaced = Signal(object)  # the new Document (or None)
    edited = Signal(object)  # olp.session.Change
    dirty_changed = Signal(bool)
    saved = Signal(object)  # Path
    selection_changed = Signal(object)  # selected line index or None

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.doc = None
        self.selected: int | None = None

    def set_document(self, doc) -> None:
        if self.doc is not None:
            self.doc.changed.disconnect(self._on_changed)
            self.doc.dirty_changed.disconnect(self.dirty_changed.emit)
            self.doc.saved.disconnect(self.saved.emit)
        self.doc = doc
        self.selected = None
        if doc is not None:
            doc.changed.connect(self._on_changed)
            doc.dirty_changed.connect(self.dirty_changed.emit)
            doc.saved.connect(self.saved.emit)
        self.replaced.emit(doc)
        self.selection_changed.emit(None)

    def _on_changed(self, change) -> None:
        if self.selected is not None and self.doc is not None:
            count = len(self.doc.program.instructions)
            if self.selected >= count:
                self.selected = count - 1 if count else None
        self.edited.emit(change)

    def select(self, index: int | None) -> None:
        if self.doc is None:
            index = None
        elif index is not None and not 0 <= index < len(self.doc.program.instructions):
            index = None
        if index != self.selected:
            self.selected = index
            self.selection_changed.emit(index)
