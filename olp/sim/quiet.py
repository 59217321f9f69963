"""Silence PyBullet's C-level prints (it writes warnings straight to file descriptor 1)."""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys


def _flush_c_stdio() -> None:
    # C-level printf output sits in libc's buffer; flush it while fd 1 still points at /dev/null.
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


@contextlib.contextmanager
def native_output_silenced():
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no real stdout (e.g. some test runners): nothing to silence
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        sys.stdout.flush()
        _flush_c_stdio()
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


_exit_guard_installed = False


def _silence_stdout_at_exit() -> None:
    # pybullet's own (statically linked) stdio buffer holds its start-up banner and flushes it when
    # the process exits, after our redirection has ended: point fd 1 at /dev/null for that moment.
    sys.stdout.flush()
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)


def import_pybullet():
    """pybullet prints its build time on import; keep stdout clean for reports and CSV output."""
    global _exit_guard_installed
    with native_output_silenced():
        import pybullet
    if not _exit_guard_installed and not os.isatty(1):
        import atexit

        atexit.register(_silence_stdout_at_exit)
        _exit_guard_installed = True
    return pybullet
