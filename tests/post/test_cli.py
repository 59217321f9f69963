"""`olp export`, `olp import`, `olp posts`: files, messages and exit codes (0 ok, 1 errors, 2 bad input)."""

from __future__ import annotations

import re

from olp.cli import main
from olp.program import load_program
from olp.program.io import save_program
from olp.post.compare import differences
from tests.post.conftest import CELLS, demo


def test_export_picks_the_post_processor_of_the_robot_and_writes_the_files(tmp_path, capsys):
    code = main(["export", str(CELLS / "kuka_arc_welding"), "weld_seams", "-o", str(tmp_path), "--no-plan"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert (tmp_path / "weld_seams.src").is_file() and (tmp_path / "weld_seams.dat").is_file()
    assert f"wrote {tmp_path / 'weld_seams.src'}" in out
    assert re.search(r"fidelity: \d+ Cartesian point\(s\) read back", out)
    assert "kuka_krl: 2 file(s), 0 error(s), " in out.splitlines()[-1]


def test_export_options_style_settings_and_templates(tmp_path, capsys):
    options = tmp_path / "options.toml"
    options.write_text('style = "plain"\n[templates]\nsrc_header = "&ACCESS RVO\\n;written for cell 4"\n'
                       '[settings]\ntimer = 5\n')
    code = main(["export", str(CELLS / "kuka_arc_welding"), "weld_seams", "-o", str(tmp_path / "out"), "--no-plan",
                 "--options", str(options), "--set", "kss_version=8.6.7", "--quiet"])
    assert code == 0
    src = (tmp_path / "out" / "weld_seams.src").read_bytes().decode("cp1252")
    assert src.startswith("&ACCESS RVO\r\n;written for cell 4\r\nDEF weld_seams( )")
    assert "$TIMER[5] = 0" in src and "PTP L_approach C_DIS" in src
    code = main(["export", str(CELLS / "kuka_arc_welding"), "weld_seams", "-o", str(tmp_path / "in"), "--no-plan",
                 "--set", "kss_version=8.6.7", "--quiet"])
    assert code == 0 and "%R 8.6.7," in (tmp_path / "in" / "weld_seams.src").read_text(encoding="cp1252")


def test_export_reports_errors_with_exit_code_1(tmp_path, capsys):
    cell, program = demo("collision_demo", "deburr_naive")
    from dataclasses import replace
    import math

    circ = next(i for i, ins in enumerate(program.instructions) if type(ins).__name__ == "Circ")
    bad = replace(program, instructions=list(program.instructions))
    bad.instructions[circ] = replace(bad.instructions[circ], angle=math.radians(270))
    path = save_program(bad, tmp_path / "bad.xml")
    code = main(["export", str(CELLS / "collision_demo"), str(path), "-o", str(tmp_path / "out"), "--no-plan"])
    out = capsys.readouterr().out
    assert code == 1
    assert re.search(r"error: CIRC #\d+: MoveC has no circle angle", out)


def test_bad_input_gives_exit_code_2(tmp_path, capsys):
    assert main(["export", str(CELLS / "abb_pick_and_place"), "pick_and_place", "-o", str(tmp_path),
                 "--style", "plain"]) == 2
    assert "abb_rapid has no style 'plain'" in capsys.readouterr().err
    assert main(["export", str(CELLS / "abb_pick_and_place"), "nothing_here", "-o", str(tmp_path)]) == 2
    assert main(["export", str(CELLS / "abb_pick_and_place"), "pick_and_place", "-o", str(tmp_path),
                 "--set", "no_such_setting=1"]) == 2
    (tmp_path / "t.toml").write_text('[templates]\nmovel = "MoveL @nothing;"\n')
    assert main(["export", str(CELLS / "abb_pick_and_place"), "pick_and_place", "-o", str(tmp_path),
                 "--options", str(tmp_path / "t.toml"), "--no-plan"]) == 2
    assert "template 'movel' uses @{nothing}" in capsys.readouterr().err


def test_import_writes_a_program_file_that_loads_in_the_cell(tmp_path, capsys):
    assert main(["export", str(CELLS / "abb_pick_and_place"), "pick_and_place", "-o", str(tmp_path), "--no-plan",
                 "--quiet"]) == 0
    target = tmp_path / "back.xml"
    code = main(["import", str(tmp_path / "pick_and_place.mod"), "-o", str(target), "--cell",
                 str(CELLS / "abb_pick_and_place")])
    out = capsys.readouterr().out
    assert code == 0, out
    cell, program = demo("abb_pick_and_place", "pick_and_place")
    assert f"{len(program.instructions)} instruction(s), {len(program.points)} point(s)" in out
    assert differences(program, load_program(target, cell)) == []


def test_posts_lists_the_built_in_post_processors(capsys):
    assert main(["posts", "--verbose"]) == 0
    out = capsys.readouterr().out
    assert "kuka_krl   KUKA" in out and "abb_rapid  ABB" in out
    assert "setting kss_version = '8.3.21'" in out and "templates: " in out
