"""Silence PyBullet's C-level prints: warnings go straight to file descriptor 1, the start-up banner
to descriptor 2. Real failures still arrive as Python exceptions."""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys


def _flush_c_stdio() -> None:
    # C-level printf output sits in libc's buffer; flush it while the descriptors point at /dev/null.
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


@contextlib.contextmanager
def native_output_silenced():
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        saved = [os.dup(1), os.dup(2)]
    except OSError:  # no real descriptors (some embedding hosts): nothing to silence
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        yield
    finally:
        _flush_c_stdio()
        for fd, copy in zip((1, 2), saved):
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)


def import_pybullet():
    """Import pybullet without its banner (keeps CLI output and CSV on stdout clean)."""
    with native_output_silenced():
        import pybullet

    return pybullet
