"""The shared XML layer: atomic saving under simulated crashes, number text, canonical poses."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from olp.cell import load_cell, save_cell
from olp.cell import xmlfile
from olp.cell.xmlfile import fmt, pose_from_abc, pose_text, snap
from olp.errors import OlpError
from olp.geometry import Pose
from olp.program import Program, load_program, save_program

CELLS = Path(__file__).resolve().parents[2] / "cells"


@pytest.fixture
def cell_copy(tmp_path) -> Path:
    folder = tmp_path / "kuka_arc_welding"
    shutil.copytree(CELLS / "kuka_arc_welding", folder)
    return folder


def _changed(cell):
    from dataclasses import replace

    return replace(cell, description="changed")


def _leftovers(folder: Path) -> list[str]:
    return [p.name for p in folder.iterdir() if p.name.endswith(".tmp")]


@pytest.mark.parametrize("crash_in", ["write", "fsync", "replace"])
def test_crash_mid_save_leaves_old_file_and_no_temp(cell_copy, monkeypatch, crash_in):
    path = cell_copy / "cell.xml"
    before = path.read_bytes()
    cell = load_cell(cell_copy)
    real_write = os.write

    def crash(*args, **kwargs):
        raise OSError(28, "No space left on device")

    def half_write(fd, data):  # writes part of the data, then the machine "dies"
        real_write(fd, bytes(data[: len(data) // 2]))
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(xmlfile.os, crash_in, half_write if crash_in == "write" else crash)
    with pytest.raises(OlpError, match="cannot save") as info:
        save_cell(_changed(cell), cell_copy)
    monkeypatch.undo()
    assert "old file is unchanged" in info.value.hint
    assert path.read_bytes() == before
    assert _leftovers(cell_copy) == []
    assert load_cell(cell_copy) == cell


def test_keyboard_interrupt_mid_save_cleans_up(cell_copy, monkeypatch):
    path = cell_copy / "cell.xml"
    before = path.read_bytes()

    def interrupt(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(xmlfile.os, "replace", interrupt)
    with pytest.raises(KeyboardInterrupt):
        save_cell(_changed(load_cell(cell_copy)), cell_copy)
    monkeypatch.undo()
    assert path.read_bytes() == before and _leftovers(cell_copy) == []


def test_save_replaces_and_keeps_permissions(cell_copy):
    path = cell_copy / "cell.xml"
    os.chmod(path, 0o640)
    save_cell(_changed(load_cell(cell_copy)), path)
    assert load_cell(path).description == "changed"
    assert (path.stat().st_mode & 0o777) == 0o640
    assert _leftovers(cell_copy) == []


def test_save_into_missing_folder_is_an_olp_error(tmp_path):
    with pytest.raises(OlpError, match="cannot save"):
        save_program(Program("p"), tmp_path / "no" / "such" / "p.xml")


def test_program_save_is_atomic_too(tmp_path, monkeypatch):
    path = save_program(Program("p", description="old"), tmp_path / "p.xml")
    before = path.read_bytes()
    monkeypatch.setattr(xmlfile.os, "fsync", lambda fd: (_ for _ in ()).throw(OSError(5, "EIO")))
    with pytest.raises(OlpError):
        save_program(Program("p", description="new"), path)
    monkeypatch.undo()
    assert path.read_bytes() == before and _leftovers(tmp_path) == []
    assert load_program(path).description == "old"


# -- numbers and poses --------------------------------------------------------------------------


def test_number_text():
    assert fmt(250.0) == "250"
    assert fmt(0.1 + 0.2) == "0.3"
    assert fmt(-0.0000001) == "0"
    assert fmt(-12.3456789) == "-12.345679"
    assert fmt(1e-7) == "0"
    assert snap(1 / 3) == 0.333333


def test_gimbal_lock_is_canonical():
    pose = pose_from_abc([100, 0, 0, 10, 90, 20])  # only A - C is defined at B = 90
    assert dict(pose_text(pose))["c_deg"] == "0"
    assert dict(pose_text(pose))["a_deg"] == "-10"
    assert pose.isclose(Pose.from_kuka_abc(100, 0, 0, 10, 90, 20), 1e-12, 1e-12)
    assert pose_from_abc([float(v) for _, v in pose_text(pose)]) == pose


grid_mm = st.integers(-5_000_000, 5_000_000).map(lambda i: i / 1000.0)
any_deg = st.integers(-360_000_000, 360_000_000).map(lambda i: i / 1_000_000.0)


@given(st.lists(grid_mm, min_size=3, max_size=3), st.lists(any_deg, min_size=3, max_size=3))
def test_any_file_pose_is_stable_after_one_save(position, angles):
    """Whatever angles a file holds (B beyond 90, -180, gimbal lock), loading canonicalises
    them once: saving writes back exactly what loading read, so text and object stay put."""
    values = position + angles
    pose = pose_from_abc([snap(v) for v in values])
    text = pose_text(pose)
    again = pose_from_abc([float(v) for _, v in text])
    assert again == pose
    assert pose_text(again) == text
    assert pose.isclose(Pose.from_kuka_abc(*values), 1e-9, 1e-7)


@given(st.floats(-1e4, 1e4, allow_nan=False))
def test_snap_is_idempotent(value):
    assert snap(snap(value)) == snap(value)
    assert fmt(snap(value)) == fmt(value)
