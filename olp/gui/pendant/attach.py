"""Putting the pendant into olp's main window through its `add_dock` hook (a right-hand dock tabbed
with the line properties, listed in the View menu): a controller on the window's open document,
so teaching is the window's undoable editing, and the 3D view follows the controller's robot.
Opening another document gives the pendant a new controller on it."""

from __future__ import annotations

from PySide6 import QtWidgets

from olp.gui.pendant.dock import PendantPanel


def controller_for(doc, **options):
    from olp.controller import VirtualController

    return VirtualController(document=doc, **options)


def attach_pendant(window, controller=None, **options) -> QtWidgets.QDockWidget:
    """Add the pendant to `window` (an olp MainWindow) and return its dock; `dock.widget()` is the
    PendantPanel (a placeholder while no document is open). `options` go to VirtualController."""
    if controller is None and window.doc is not None:
        controller = controller_for(window.doc, **options)
    dock = window.add_dock("pendant", "Teach Pendant", _panel(window, controller))
    dock.setMinimumWidth(700)
    dock.show()
    dock.raise_()

    def replaced(doc) -> None:
        old = dock.widget()
        if isinstance(old, PendantPanel) and doc is old.controller.document:
            return
        dock.setWidget(_panel(window, None if doc is None else controller_for(doc, **options)))
        if isinstance(old, PendantPanel):
            old.shutdown()
            old.controller.close()
        old.deleteLater()

    def after_plan(_result) -> None:  # the window's replanning moved its robot: show ours again
        panel = dock.widget()
        if isinstance(panel, PendantPanel):
            window.view.set_robot(panel.controller.joints, panel.controller.tool)

    window.holder.replaced.connect(replaced)
    window.simulation.planned.connect(after_plan)
    return dock


def _panel(window, controller) -> QtWidgets.QWidget:
    if controller is None:
        label = QtWidgets.QLabel("Open a cell and a program to use the teach pendant.")
        label.setWordWrap(True)
        return label
    panel = PendantPanel(controller)
    panel.pose_shown.connect(window.view.set_robot)
    window.view.set_robot(controller.joints, controller.tool)
    return panel
