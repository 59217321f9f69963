"""Frames per second of the 3D view while the main window plays each demo program.

Run under a display with OpenGL, e.g. (Mesa's software renderer):

    xvfb-run -a -s "-screen 0 1600x1000x24 +extension GLX +render -noreset" .venv/bin/python bench/gui.py

For each demo cell the window (1600 x 1000, default layout) opens on the cell's program, plans it,
and plays it in real time for a few seconds, driven by the window's own timer; the frames the 3D
view actually drew are counted. "scrubbing" moves the robot on every turn of the event loop while
paused, as dragging the time slider does (the plots' cursor follows, so it is slower). The baseline, measured in the same run, is an empty 3D view of the same kind and size:
what the window system and GL set-up cost without any scene. Goal: at least 30 frames/s.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
GOAL = 30.0
CELLS = ("kuka_arc_welding", "abb_pick_and_place", "collision_demo")


def run_loop(app, seconds: float) -> None:
    from PySide6.QtCore import QEventLoop, QTimer

    loop = QEventLoop()
    QTimer.singleShot(int(seconds * 1000), loop.quit)
    loop.exec()


def back_to_back(app, view, seconds: float, step=None) -> float:
    """Frames drawn per second with a new pose and a redraw requested on every turn of the loop."""
    counted = hasattr(view, "frames")
    start, frames = time.perf_counter(), getattr(view, "frames", 0)
    loops = 0
    while time.perf_counter() - start < seconds:
        if step is not None:
            step()
        getattr(view, "repaint", view.update)()  # QWindow views have no repaint()
        app.processEvents()
        loops += 1
    drawn = view.frames - frames if counted else loops
    return drawn / (time.perf_counter() - start)


def baseline(app, size, seconds: float) -> float:
    """The same kind of view, same size, with nothing in it."""
    from olp.gui.view3d import CellView

    view = CellView()
    box = view.container()
    box.resize(*size)
    box.show()
    run_loop(app, 0.3)
    fps = back_to_back(app, view, seconds)
    close(app, box)
    return fps


def close(app, widget) -> None:
    """Close and delete now, while the GL context and the application still exist."""
    widget.close()
    widget.deleteLater()
    app.processEvents()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=4.0, help="playing time per program")
    args = parser.parse_args(argv)
    os.environ.setdefault("OLP_CONFIG_DIR", tempfile.mkdtemp(prefix="olp-bench-"))
    from olp.gui.app import application, display_problem, main_window
    from olp.session import Document

    problem = display_problem()
    if problem:
        print(f"bench/gui.py needs a display: {problem}; run it under xvfb-run", file=sys.stderr)
        return 2
    app = application()
    rows = []
    view_size = None
    for cell in CELLS:
        window = main_window(Document.open(REPO / "cells" / cell), size=(1600, 1000))
        window.simulation.wait_for_plan(120000)
        run_loop(app, 0.5)
        view, playback = window.view, window.simulation.playback
        view_size = (view.width(), view.height())
        timeline = playback.timeline
        if timeline is None:
            rows.append((cell, window.doc.program.name, None, None, None,
                         "not planned: " + str(window.simulation.result.error)))
            close(app, window)
            continue
        playback.seek(timeline.start)
        frames = view.frames
        started, cpu = time.perf_counter(), time.process_time()
        playback.play()
        run_loop(app, args.seconds)
        elapsed, cpu = time.perf_counter() - started, time.process_time() - cpu
        played = playback.time - timeline.start
        playback.pause()
        drawn = max(view.frames - frames, 1)
        fps = drawn / elapsed
        cpu_ms = 1000 * cpu / drawn  # this process: Python, Qt and Mesa's rasteriser threads
        t = [timeline.start]

        def step():
            t[0] = (t[0] + 1 / 60) % max(timeline.end, 1e-9)
            playback.seek(t[0])

        peak = back_to_back(app, view, 2.0, step)
        note = "partial plan (planning error)" if window.simulation.result.partial else ""
        rows.append((cell, window.doc.program.name, fps, peak, cpu_ms, note or f"played {played:.1f} s"))
        window.doc.replace_program(window.doc.program, dirty=False)  # nothing to save on close
        close(app, window)
    base = baseline(app, view_size or (900, 560), 2.0)
    print(f"3D view {view_size[0]} x {view_size[1]} px in a 1600 x 1000 window; goal {GOAL:.0f} frames/s")
    print(f"{'cell':<20} {'program':<16} {'playing fps':>11} {'CPU ms/frame':>12} {'scrubbing fps':>13} "
          f"{'playing/baseline':>16}  note")
    worst = None
    for cell, program, fps, peak, cpu_ms, note in rows:
        if fps is None:
            print(f"{cell:<20} {program:<16} {'-':>11} {'-':>12} {'-':>13} {'-':>16}  {note}")
            continue
        worst = fps if worst is None else min(worst, fps)
        print(f"{cell:<20} {program:<16} {fps:11.1f} {cpu_ms:12.1f} {peak:13.1f} {fps / base:16.2f}  {note}")
    print(f"baseline: an empty 3D view of the same size draws {base:.1f} frames/s")
    if hasattr(os, "getloadavg"):
        print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs (other processes slow the figures down)")
    if worst is not None:
        verdict = "meets" if worst >= GOAL else "MISSES"
        print(f"slowest program plays at {worst:.1f} frames/s: {verdict} the goal of {GOAL:.0f} frames/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
