"""The program editor: the instruction list like a pendant's program view (line numbers,
program pointer, motion type, target, speed, zone, tool, base) with a small toolbar to add,
delete and reorder lines. Every action calls olp.session.edits."""

from __future__ import annotations

from PySide6 import QtCore, QtGui, QtWidgets
from PySide6.QtCore import Qt, Signal

from olp.gui import style
from olp.session.rows import line_cells

COLUMNS = ("Line", "Motion", "Target", "Speed", "Zone", "Tool", "Base")
POINTER = "\u25b6"  # the program pointer, as on a pendant


class ProgramModel(QtCore.QAbstractTableModel):
    """Rows of the open program. Reads the document on demand; holds no copy of it."""

    def __init__(self, holder, parent=None) -> None:
        super().__init__(parent)
        self.holder = holder
        self.pointer: int | None = None
        self.error_line: int | None = None
        self.issue_lines: set[int] = set()
        holder.replaced.connect(lambda _doc: self.refresh())
        holder.edited.connect(self._on_edit)

    def refresh(self) -> None:
        self.beginResetModel()
        self.endResetModel()

    def _on_edit(self, change) -> None:
        if change.structural or change.reset or not change.rows:
            self.refresh()
            return
        for row in change.rows:
            self.dataChanged.emit(self.index(row, 0), self.index(row, len(COLUMNS) - 1))

    def set_pointer(self, line: int | None) -> None:
        if line == self.pointer:
            return
        old, self.pointer = self.pointer, line
        for row in (old, line):
            if row is not None and row < self.rowCount():
                self.dataChanged.emit(self.index(row, 0), self.index(row, 0))

    def set_marks(self, error_line: int | None, issue_lines=()) -> None:
        self.error_line, self.issue_lines = error_line, set(issue_lines)
        if self.rowCount():
            self.dataChanged.emit(self.index(0, 0), self.index(self.rowCount() - 1, 0))

    def rowCount(self, parent=QtCore.QModelIndex()) -> int:
        doc = self.holder.doc
        return 0 if doc is None or parent.isValid() else len(doc.program.instructions)

    def columnCount(self, parent=QtCore.QModelIndex()) -> int:
        return len(COLUMNS)

    def headerData(self, section, orientation, role=Qt.ItemDataRole.DisplayRole):
        if orientation == Qt.Orientation.Horizontal and role == Qt.ItemDataRole.DisplayRole:
            return COLUMNS[section]
        return None

    def data(self, index, role=Qt.ItemDataRole.DisplayRole):
        doc = self.holder.doc
        if doc is None or not index.isValid() or index.row() >= len(doc.program.instructions):
            return None
        row, col = index.row(), index.column()
        cells = line_cells(doc.program, row)
        if role == Qt.ItemDataRole.DisplayRole:
            if col == 0:
                return f"{POINTER if row == self.pointer else ' '} {row + 1:>3}"
            if cells.kind != "move":
                return cells.text if col == 1 else ""
            return (cells.keyword, cells.target, cells.speed, cells.zone, cells.tool, cells.base)[col - 1]
        if role == Qt.ItemDataRole.ToolTipRole:
            tip = cells.text
            if row == self.error_line:
                tip += "\nplanning stopped here (see the status bar)"
            return tip
        if role == Qt.ItemDataRole.ForegroundRole:
            if col == 0 and row == self.pointer:
                return QtGui.QBrush(style.POINTER)
            if cells.kind == "comment":
                return QtGui.QBrush(style.COMMENT)
            if cells.kind == "logic" and col == 1:
                return QtGui.QBrush(style.LOGIC)
            if col == 1 and cells.kind == "move":
                return QtGui.QBrush(style.MOTION.get(cells.keyword, style.TEXT))
        if role == Qt.ItemDataRole.BackgroundRole:
            if row == self.error_line:
                return QtGui.QBrush(style.ERROR_ROW)
            if row in self.issue_lines:
                return QtGui.QBrush(style.ISSUE_ROW)
            if col == 0 and row == self.pointer:
                return QtGui.QBrush(style.POINTER_ROW)
        if role == Qt.ItemDataRole.FontRole:
            font = QtGui.QFont()
            if col == 1 and cells.kind == "move":
                font.setBold(True)
            if cells.kind == "comment":
                font.setItalic(True)
            if col == 0:
                font.setFamily(style.MONO)
            return font
        if role == Qt.ItemDataRole.TextAlignmentRole and col in (3, 4):
            return int(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        return None


class ProgramEditor(QtWidgets.QWidget):
    """The dock's content: toolbar over the table. `line_activated` = double click on a line."""

    line_activated = Signal(int)

    def __init__(self, holder, actions: dict, parent=None) -> None:
        super().__init__(parent)
        self.holder = holder
        self.model = ProgramModel(holder, self)
        self.table = QtWidgets.QTableView(self)
        self.setMinimumWidth(420)
        self.table.setModel(self.model)
        self.table.setSelectionBehavior(QtWidgets.QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QtWidgets.QAbstractItemView.SelectionMode.ExtendedSelection)
        self.table.setEditTriggers(QtWidgets.QAbstractItemView.EditTrigger.NoEditTriggers)
        self.table.verticalHeader().setVisible(False)
        self.table.verticalHeader().setDefaultSectionSize(22)
        self.table.setShowGrid(False)
        self.table.setAlternatingRowColors(True)
        self.table.setWordWrap(False)
        self.table.setTextElideMode(Qt.TextElideMode.ElideRight)
        header = self.table.horizontalHeader()
        header.setHighlightSections(False)
        for col, width in enumerate((50, 58, 112, 76, 60, 62, 80)):
            self.table.setColumnWidth(col, width)
        header.setStretchLastSection(True)
        self.table.selectionModel().selectionChanged.connect(self._selection_to_holder)
        self.table.doubleClicked.connect(lambda index: self.line_activated.emit(index.row()))
        holder.selection_changed.connect(self._holder_to_selection)
        self.model.modelReset.connect(self._after_reset)

        bar = QtWidgets.QToolBar(self)
        bar.setIconSize(QtCore.QSize(16, 16))
        bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        add = QtWidgets.QLabel(" Add ")
        add.setToolTip("Insert after the selected line; PTP and LIN record the robot's current pose")
        bar.addWidget(add)
        for key in ("teach_ptp", "teach_lin", "add_wait", "add_output", "add_comment"):
            bar.addAction(actions[key])
        bar.addSeparator()
        bar.addAction(actions["touch_up"])
        spacer = QtWidgets.QWidget()
        spacer.setSizePolicy(QtWidgets.QSizePolicy.Policy.Expanding, QtWidgets.QSizePolicy.Policy.Preferred)
        bar.addWidget(spacer)
        for key in ("move_up", "move_down", "delete"):
            button = QtWidgets.QToolButton(bar)
            button.setDefaultAction(actions[key])
            button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonIconOnly)
            button.setAutoRaise(True)
            bar.addWidget(button)
        self.info = QtWidgets.QLabel(self)
        self.info.setObjectName("programInfo")
        self.info.setContentsMargins(6, 2, 6, 2)
        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self.info)
        layout.addWidget(bar)
        layout.addWidget(self.table)
        holder.replaced.connect(self._describe)
        holder.edited.connect(lambda _c: self._describe(holder.doc))

    def _describe(self, doc) -> None:
        if doc is None:
            self.info.setText("No program open")
            return
        moves = len(doc.program.moves())
        robot = doc.robot.controller.display_name
        self.info.setText(f"<b>{doc.program.name}</b> &nbsp; {len(doc.program.instructions)} lines, "
                          f"{moves} moves &nbsp;·&nbsp; {robot}")

    def selected_rows(self) -> list[int]:
        return sorted({i.row() for i in self.table.selectionModel().selectedRows()})

    def _selection_to_holder(self, *_) -> None:
        current = self.table.selectionModel().currentIndex()
        rows = self.selected_rows()
        if current.isValid() and current.row() in rows:
            self.holder.select(current.row())
        else:
            self.holder.select(rows[-1] if rows else None)

    def _holder_to_selection(self, index) -> None:
        if index is None:
            return
        if index in self.selected_rows() and self.table.selectionModel().currentIndex().row() == index:
            return
        model_index = self.model.index(index, 0)
        flags = (QtCore.QItemSelectionModel.SelectionFlag.ClearAndSelect
                 | QtCore.QItemSelectionModel.SelectionFlag.Rows)
        self.table.selectionModel().setCurrentIndex(model_index, flags)
        self.table.scrollTo(model_index, QtWidgets.QAbstractItemView.ScrollHint.EnsureVisible)

    def _after_reset(self) -> None:
        self.table.clearSpans()
        doc = self.holder.doc
        if doc is not None:
            for row in range(len(doc.program.instructions)):
                if line_cells(doc.program, row).kind != "move":
                    self.table.setSpan(row, 1, 1, len(COLUMNS) - 1)  # logic lines read as one text
        if self.holder.selected is not None:
            self._holder_to_selection(self.holder.selected)

    def sizeHint(self) -> QtCore.QSize:
        return QtCore.QSize(560, 600)

    def scroll_to_pointer(self) -> None:
        if self.model.pointer is not None:
            self.table.scrollTo(self.model.index(self.model.pointer, 0))
