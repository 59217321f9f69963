"""A malformed or inconsistent URDF gives one clear message with file and line; the CLI exits 2."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from olp.errors import OlpError
from olp.robot.library import load_robot
from olp.robot.urdf import read_urdf

GOOD = """<?xml version="1.0"?>
<robot name="two_axis">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2">
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="0" velocity="2"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="0" velocity="2"/>
  </joint>
  <joint name="joint_2-tool0" type="fixed">
    <parent link="link_2"/>
    <child link="tool0"/>
    <origin xyz="0.2 0 0"/>
  </joint>
</robot>
"""

# (name, text to replace, replacement, words the message must contain, line it must point to)
BROKEN = [
    ("malformed", '<link name="link_1"/>', '<link name="link_1">', "malformed XML", None),
    ("missing parent", '<parent link="link_1"/>', '<parent link="link_9"/>', "link_9", 17),
    ("nan", 'xyz="0.5 0 0"', 'xyz="0.5 nan 0"', "NaN", 19),
    ("zero axis", '<axis xyz="0 1 0"/>', '<axis xyz="0 0 0"/>', "zero axis", 20),
    ("unknown mesh", '<box size="0.1 0.1 0.1"/>', '<mesh filename="meshes/nowhere.stl"/>', "nowhere.stl", 6),
    ("unsupported type", 'name="joint_2" type="revolute"', 'name="joint_2" type="floating"', "floating", 16),
    ("cycle", '<parent link="base_link"/>', '<parent link="link_2"/>', "cycle", None),
    ("two parents", '<child link="link_2"/>', '<child link="link_1"/>', "two parents", 16),
    ("lower above upper", 'lower="-2" upper="2"', 'lower="2" upper="-2"', "lower limit", 21),
    ("no tool0", '<child link="tool0"/>\n    <origin xyz="0.2 0 0"/>', '<child link="tool0"/>', None, None),
]


def write(tmp_path: Path, text: str) -> Path:
    folder = tmp_path / "two_axis"
    folder.mkdir(exist_ok=True)
    (folder / "robot.urdf").write_text(text)
    return folder


def test_good_urdf_loads_with_defaults(tmp_path):
    robot = load_robot(str(write(tmp_path, GOOD)))
    assert robot.joint_names == ["joint_1", "joint_2"]
    assert robot.solver == "numeric"
    assert list(robot.home) == [0.0, 0.0]
    assert robot.fk([0, 0]).p.tolist() == pytest.approx([0.7, 0, 0.3])


@pytest.mark.parametrize("name, old, new, words, line", [b for b in BROKEN if b[3]], ids=[b[0] for b in BROKEN if b[3]])
def test_broken_urdf_names_file_and_line(tmp_path, name, old, new, words, line):
    assert old in GOOD
    folder = write(tmp_path, GOOD.replace(old, new))
    with pytest.raises(OlpError) as info:
        load_robot(str(folder))
    err = info.value
    assert err.file and err.file.endswith("robot.urdf")
    assert words in err.message
    if line is not None:
        assert err.line == line
    else:
        assert err.line is not None
    assert "\n" not in err.message


def test_missing_flange_link(tmp_path):
    text = GOOD.replace('<link name="tool0"/>', "").replace(
        '<joint name="joint_2-tool0" type="fixed">\n    <parent link="link_2"/>\n    <child link="tool0"/>\n'
        '    <origin xyz="0.2 0 0"/>\n  </joint>\n', "")
    with pytest.raises(OlpError, match="tool0"):
        load_robot(str(write(tmp_path, text)))


def test_doctype_with_entities_is_refused(tmp_path):
    text = GOOD.replace('<?xml version="1.0"?>', '<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY x "0.5">]>')
    with pytest.raises(OlpError, match="DOCTYPE"):
        read_urdf(write(tmp_path, text) / "robot.urdf")


def test_bad_controller_data_points_to_the_line(tmp_path):
    folder = write(tmp_path, GOOD)
    (folder / "robot.toml").write_text('format = 1\n[axes]\nnames = ["A1", "A2"]\n[home]\naxes_deg = [0, 200]\n')
    with pytest.raises(OlpError) as info:
        load_robot(str(folder))
    assert info.value.line == 5 and "outside its limits" in info.value.message


def test_unknown_robot_lists_the_known_ones():
    with pytest.raises(OlpError) as info:
        load_robot("kuka_kr6")
    assert "kuka_kr6_r900_sixx" in str(info.value)


def test_cli_exits_2_without_traceback(tmp_path):
    folder = write(tmp_path, GOOD.replace('xyz="0.5 0 0"', 'xyz="0.5 nan 0"'))
    proc = subprocess.run([sys.executable, "-m", "olp", "robot", str(folder)], capture_output=True, text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "robot.urdf:19" in proc.stderr and "NaN" in proc.stderr
