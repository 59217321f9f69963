"""Settings: JSON in the config folder (overridable by $OLP_CONFIG_DIR), recent files, bad files."""

from __future__ import annotations

import json

from olp.session import Settings
from olp.session import config_dir as find_config_dir


def test_config_dir_follows_the_environment(config_dir):
    assert find_config_dir() == config_dir


def test_round_trip_and_recent_files(config_dir, cell_copy):
    folder = cell_copy("abb_pick_and_place")
    program = folder / "programs" / "pick_and_place.xml"
    settings = Settings()
    assert settings.path.parent == config_dir
    settings["override_percent"] = 50
    settings.add_recent(folder, program)
    settings.add_recent(folder, None)
    settings.add_recent(folder, program)  # again: moves to the top, no duplicate
    settings.save()
    again = Settings()
    assert again["override_percent"] == 50
    assert [r.program for r in again.recent] == [program.resolve(), None]
    assert again.recent[0].exists and again.recent[0].label.startswith("pick_and_place.xml")


def test_broken_file_gives_defaults(config_dir):
    config_dir.mkdir(parents=True)
    (config_dir / "settings.json").write_text("{not json")
    settings = Settings()
    assert settings.load_error and settings["autosave_interval_s"] == 30.0
    settings.save()
    assert json.loads((config_dir / "settings.json").read_text()) == {}
