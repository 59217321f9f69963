"""Session tests work on copies of the demo cells, with the config folder in a temporary place."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CELLS = REPO / "cells"


@pytest.fixture(autouse=True)
def config_dir(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "config"
    monkeypatch.setenv("OLP_CONFIG_DIR", str(folder))
    return folder


@pytest.fixture
def cell_copy(tmp_path):
    """copy('kuka_arc_welding') -> path of a private copy of that demo cell."""

    def copy(name: str) -> Path:
        target = tmp_path / "cells" / name
        shutil.copytree(CELLS / name, target)
        return target

    return copy


@pytest.fixture
def weld_doc(cell_copy):
    from olp.session import Document

    return Document.open(cell_copy("kuka_arc_welding"), "weld_seams")
