"""The virtual teach pendant (KUKA smartPAD / ABB FlexPendant style) over olp.controller.

    dock = PendantDock(VirtualController(document=doc))     # any QMainWindow
    dock = attach_pendant(main_window)                       # olp's MainWindow, its document
"""

from olp.gui.pendant.attach import attach_pendant
from olp.gui.pendant.dock import PendantDock, PendantPanel

__all__ = ["PendantDock", "PendantPanel", "attach_pendant"]
