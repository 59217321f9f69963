"""Saves killed with SIGKILL at random moments: the file is always the old or the new complete
program, and the temporary files a kill leaves are gone after the next save.

A third of the kills come at any moment (within about two saves' time, measured in this run so
that a loaded machine does not shift them), a third while a temporary file exists (the write itself
is a few ms of a save that mostly builds the text, so random moments alone would rarely hit it: the
saver is stopped with SIGSTOP when its temporary file is seen, and killed if the file is still there),
and a third just after a save replaced the file (so the file is seen in both versions however
slow the machine is).

A server process imports olp once and forks one saver after another; each saver writes two
large versions of a program in turn, without pause, until the test kills it (fork keeps the
30 kills within a few seconds; a fresh interpreter per kill would take ten times as long).
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from olp import files
from olp.program import Comment, Program, load_program, save_program
from olp.program.io import program_to_bytes

REPO = Path(__file__).resolve().parents[2]
WELD = REPO / "cells" / "kuka_arc_welding" / "programs" / "weld_seams.xml"
KILLS = 30

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")

SAVER_SERVER = textwrap.dedent("""
    import os, sys
    from olp.program import load_program, save_program
    target, *sources = sys.argv[1:]
    versions = [load_program(p) for p in sources]
    print("READY", flush=True)
    for n, _ in enumerate(sys.stdin):        # one line: start one saver
        pid = os.fork()
        if pid == 0:
            i = n + 1                        # savers start with either version in turn
            while True:                      # until the SIGKILL
                save_program(versions[i % 2], target)
                i += 1
        print(pid, flush=True)
        os.waitpid(pid, 0)
        print("DEAD", flush=True)
""")


def _version(base: Program, tag: str, copies: int = 300) -> Program:
    """The demo program's moves `copies` times over, with a comment of 5000 characters each
    time: about 2 MB."""
    instructions = []
    for k in range(copies):
        instructions.append(Comment(f"{tag} block {k} " + tag * (5000 // len(tag))))
        instructions.extend(base.instructions)
    return Program(f"big_{tag}", instructions=instructions, points=dict(base.points), robot=base.robot,
                   description=f"version {tag}")


def _wait_for_a_new_temp(folder: Path, known: set, timeout_s: float = 2.0) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if set(_temps(folder)) - known:
            return True
    return False


def _freeze_while_writing(saver: int, folder: Path, attempts: int = 20) -> bool:
    """Stop the saver (SIGSTOP) at a moment its temporary file exists, so the kill that follows
    lands while it writes however loaded the machine is (a busy-wait that saw the file may lose
    its core before the kill). False if no attempt caught it; the saver then runs on."""
    known = set(_temps(folder))  # left by earlier kills
    for _ in range(attempts):
        seen = _wait_for_a_new_temp(folder, known)
        os.kill(saver, signal.SIGSTOP)
        if seen and set(_temps(folder)) - known:
            return True
        os.kill(saver, signal.SIGCONT)
    return False


def _wait_for_a_replace(target: Path, timeout_s: float = 60.0) -> None:
    before = target.stat().st_ino
    end = time.monotonic() + timeout_s
    while target.stat().st_ino == before and time.monotonic() < end:  # a rename gives a new inode
        time.sleep(0.001)


def _temps(folder: Path) -> list[Path]:
    return [p for p in folder.iterdir() if files._TEMP.match(p.name)]


def test_a_save_killed_at_any_moment_leaves_the_old_or_the_new_file(tmp_path):
    base = load_program(WELD)
    sources = []
    for tag in ("old", "new"):
        source = tmp_path / f"{tag}.xml"
        started = time.perf_counter()
        save_program(_version(base, tag), source)
        save_s = time.perf_counter() - started
        sources.append(source)
    versions = {p.read_bytes() for p in sources}
    work = tmp_path / "work"
    work.mkdir()
    target = work / "program.xml"
    target.write_bytes(sources[0].read_bytes())

    env = dict(os.environ, PYTHONPATH=str(REPO))
    server = subprocess.Popen([sys.executable, "-c", SAVER_SERVER, str(target), *map(str, sources)], cwd=REPO,
                              env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    rng = random.Random(14)
    seen = set()
    hits_while_writing = 0
    try:
        assert server.stdout.readline().strip() == "READY"
        for kill in range(KILLS):
            server.stdin.write("save\n")
            server.stdin.flush()
            saver = int(server.stdout.readline())
            if kill % 3 == 0:
                time.sleep(rng.uniform(0.0, 2.5 * save_s))  # anywhere in the first saves
            elif kill % 3 == 1:
                writing = _freeze_while_writing(saver, work)  # most of a save is making the text
                hits_while_writing += writing
            else:
                _wait_for_a_replace(target)  # a save completed: the file is the other version now
                time.sleep(rng.uniform(0.0, save_s))
            os.kill(saver, signal.SIGKILL)
            assert server.stdout.readline().strip() == "DEAD"
            data = target.read_bytes()
            assert data in versions, f"kill {kill}: the file is neither version ({len(data)} bytes)"
            seen.add(data)
            if kill % 10 == 0:
                assert load_program(target).name in ("big_old", "big_new")
    finally:
        server.stdin.close()
        server.kill()
        server.wait(20)
    assert len(seen) == 2, "the savers never replaced the file: kill later"
    assert hits_while_writing, "no kill hit a save while it wrote"

    left = _temps(work)
    assert left, "no kill hit a save while it wrote"
    stale = time.time() - files.STALE_AFTER_S - 1
    for temp in left:  # as if the kills were a minute ago
        os.utime(temp, (stale, stale))
    save_program(load_program(target), target)
    assert _temps(work) == [], f"{len(left)} temporary files left by the kills, not cleaned"
    assert load_program(target).name in ("big_old", "big_new")
    assert program_to_bytes(load_program(target)) == target.read_bytes()
