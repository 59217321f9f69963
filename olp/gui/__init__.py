"""The desktop application (PySide6 + pyqtgraph): the only package that imports Qt.

A thin face over `olp.session`: widgets subscribe to the open document's change events and call
session services; they hold no program state of their own and run no kinematics.
"""

import os as _os

if not _os.environ.get("OLP_GL_CHECKS"):
    # PyOpenGL checks glGetError after every call; that is a quarter of the 3D view's frame time.
    # Set OLP_GL_CHECKS=1 to have GL errors raised while debugging. Must run before OpenGL.GL loads.
    import OpenGL as _OpenGL

    _OpenGL.ERROR_CHECKING = False


def run(cell=None, program=None, argv=None) -> int:
    """Open the main window (on `cell` and `program` if given) and run until it closes."""
    from olp.gui.app import run as _run

    return _run(cell, program, argv)
