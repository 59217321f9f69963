"""Pictures of widgets with their 3D views: QWidget.grab() cannot see into the 3D view's native
OpenGL window, so each view's own framebuffer is pasted in where its container sits."""

from __future__ import annotations

from PySide6 import QtCore, QtGui, QtWidgets

from olp.gui.view3d import CellView


def grab(widget) -> QtGui.QPixmap:
    """A picture of a widget (or of a CellView) with the 3D views in it."""
    QtWidgets.QApplication.processEvents()
    if isinstance(widget, CellView):
        return QtGui.QPixmap.fromImage(widget.grabFramebuffer())
    picture = widget.grab()
    painter = QtGui.QPainter(picture)
    containers = [w for w in widget.findChildren(QtWidgets.QWidget) if hasattr(w, "cell_view")]
    for box in containers:
        if box.isVisible():
            top_left = box.mapTo(widget, QtCore.QPoint(0, 0))
            painter.drawImage(QtCore.QRect(top_left, box.size()), box.cell_view.grabFramebuffer())
    painter.end()
    return picture


def save(widget: QtWidgets.QWidget, path) -> bool:
    return grab(widget).save(str(path))
