"""A window killed while editing leaves an autosaved copy; the next start offers and restores it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest

from olp.program.io import load_program
from tests.gui.conftest import REPO, WINDOW_SIZE

pytestmark = pytest.mark.gui

EDIT_THEN_HANG = textwrap.dedent("""
    import sys
    from olp.gui.app import application, main_window
    from olp.session import Document
    app = application()
    window = main_window(Document.open(sys.argv[1], "pick_and_place"), size=(1200, 800))
    window.simulation.wait_for_plan()
    window.holder.select(4)                       # LIN pick1, 200 mm/s
    window.properties._editors["speed"].setValue(321)
    window.properties._editors["zone"].setValue(7)
    app.processEvents()
    assert window.doc.dirty and window.autosaver.file.exists()
    print("EDITED", flush=True)
    app.exec()                                    # killed while running, never saved
""")


def test_killed_window_offers_the_autosaved_program(make_window, cell_copy, config_dir, shot, qtbot,
                                                    monkeypatch):
    from olp.gui.main_window import MainWindow

    folder = cell_copy("abb_pick_and_place")
    env = dict(os.environ, OLP_CONFIG_DIR=str(config_dir), PYTHONPATH=str(REPO))
    proc = subprocess.Popen([sys.executable, "-c", EDIT_THEN_HANG, str(folder)], cwd=REPO, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline().strip()
        assert line == "EDITED", proc.stderr.read() if proc.poll() is not None else line
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(20)
    program = folder / "programs" / "pick_and_place.xml"
    assert load_program(program).instructions[4].speed == pytest.approx(0.2)  # never saved

    offered = []
    monkeypatch.setattr(MainWindow, "ask_restore", lambda self, recovery: offered.append(recovery) or True)
    window = make_window(folder)
    assert len(offered) == 1 and offered[0].program_path == program.resolve()
    ins = window.doc.program.instructions[4]
    assert ins.speed == pytest.approx(0.321) and ins.zone == pytest.approx(0.007)
    assert window.doc.dirty and window.isWindowModified()
    assert window.windowTitle().startswith("pick_and_place.xml")
    shot(window, "12_restored_after_crash")
    assert window.size().width() == WINDOW_SIZE[0]
