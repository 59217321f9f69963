"""External-axis rules stated in the program (fixed, follow the TCP, keep the seam flat), SPLINE
with moving external axes and zones that blend coordinated moves (issue 21). Small programs on
the two demo cells, so the coordinated moves plan in a fraction of a second."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from olp.cell import load_cell
from olp.errors import OlpError
from olp.geometry import Pose
from olp.motion.external_rules import resolve_external, rule_tangent
from olp.motion.options import MotionOptions
from olp.motion.planner import plan
from olp.program import JointTarget, Program, load_program, save_program
from olp.program.external_rules import ExternalRule, is_rule_line, rule_lines
from olp.program.instructions import Lin
from olp.program.targets import CartesianTarget, ExternalValues
from olp.robot.library import load_robot

ROOT = Path(__file__).resolve().parents[2]
WELDING = ROOT / "cells" / "positioner_welding"
TRACK = ROOT / "cells" / "track_handling"
FLAT = ExternalRule("seam_flat", frame="pipe", seam="circle", axis="z")
RADIUS = 0.1  # m, the demo pipe


@pytest.fixture(scope="module")
def welding():
    return load_cell(WELDING)


@pytest.fixture(scope="module")
def track():
    return load_cell(TRACK)


def seam_pose(phi_deg: float, lift: float = 0.0) -> Pose:
    """The torch on the demo pipe's seam at angle phi in frame pipe (as cells/positioner_welding/make_cell.py)."""
    phi = math.radians(phi_deg)
    n = np.array([math.cos(phi), math.sin(phi), 0.0])
    m = np.eye(4)
    m[:3, :3] = np.column_stack([[0.0, 0.0, 1.0], np.cross(-n, [0.0, 0.0, 1.0]), -n])
    m[:3, 3] = (RADIUS + lift) * n
    return Pose.from_matrix(m)


def _on_pipe(name: str, *points, rule=FLAT) -> Program:
    """A program on the positioner cell: the given (name, phi_deg, lift) points in frame pipe."""
    program = Program(name, robot="r1")
    program.external_rules.append(rule)
    for point, phi, lift in points:
        program.point(point, CartesianTarget(seam_pose(phi, lift), "pipe"))
    return program


def _torch_and_seam(cell, pose_in_pipe: np.ndarray, ext) -> tuple[float, float]:
    """(deg of the torch from straight down, deg of the seam tangent from level) in world."""
    tree = cell.kinematics()
    frame = tree.frame_matrix("pipe", tree.axes_of("r1", ext))
    torch = frame[:3, :3] @ pose_in_pipe[:3, 2]
    tangent = frame[:3, :3] @ rule_tangent(FLAT, pose_in_pipe[:3, 3])
    return math.degrees(math.acos(np.clip(-torch[2], -1, 1))), math.degrees(math.asin(abs(tangent[2])))


# -- the program format --------------------------------------------------------------------------


def test_rules_round_trip_in_format_2_and_are_refused_in_format_1(tmp_path, welding):
    program = _on_pipe("rules", ("a", -90, 0.05))
    program.external_rules.append(ExternalRule("fixed"))
    program.ptp("a", velocity=50, zone=None)
    path = save_program(program, tmp_path / "rules.xml")
    text = path.read_text()
    assert 'format="2"' in text and '<external_rule kind="seam_flat" frame="pipe" seam="circle" axis="z"/>' in text
    again = load_program(path, welding)
    assert again.external_rules == program.external_rules
    assert again.external_rules[0].source.line == text.splitlines().index(
        next(line for line in text.splitlines() if "seam_flat" in line)) + 1
    (tmp_path / "old.xml").write_text(text.replace('format="2"', 'format="1"', 1))
    with pytest.raises(OlpError) as err:
        load_program(tmp_path / "old.xml")
    assert "format 2" in err.value.message and err.value.line is not None


def test_a_rule_naming_an_unknown_frame_is_refused_at_its_line(tmp_path, welding):
    program = _on_pipe("rules", ("a", -90, 0.05), rule=replace(FLAT, frame="nowhere"))
    program.ptp("a", velocity=50, zone=None)
    path = save_program(program, tmp_path / "rules.xml")
    with pytest.raises(OlpError) as err:
        load_program(path, welding)
    line = next(n for n, text in enumerate(path.read_text().splitlines(), 1) if "<external_rule" in text)
    assert "nowhere" in err.value.message and err.value.line == line
    with pytest.raises(ValueError, match="frame"):
        ExternalRule("seam_flat")
    with pytest.raises(ValueError, match="offset"):
        ExternalRule("seam_flat", frame="pipe", offset=0.1)


def test_a_rule_the_robot_cannot_use_is_refused_with_the_rules_line(welding):
    program = _on_pipe("rules", ("a", -90, 0.05), rule=ExternalRule("follow_tcp"))
    program.ptp("a", velocity=50, zone=None)
    with pytest.raises(OlpError, match="stands on no track"):
        resolve_external(program, welding, welding.robot("r1"))
    assert resolve_external(program, welding, welding.robot("r1"), strict=False).at_move  # reach checks go on


def test_the_posts_comment_line_of_a_rule_is_not_the_description():
    lines = rule_lines(_on_pipe("rules"))
    assert lines == ["external-axis rule: keep the seam flat (torch down, seam level), seam in frame pipe: "
                     "a circle round its z axis"]
    assert is_rule_line(" " + lines[0]) and not is_rule_line("Weld the pipe")


# -- follow the TCP ---------------------------------------------------------------------------------


def test_follow_tcp_puts_the_track_level_with_the_tcp_in_the_demo(track):
    program = load_program(TRACK / "programs" / "serve_stations.xml", track)
    assert [r.kind for r in program.external_rules] == ["follow_tcp"]
    schedule = resolve_external(program, track, track.robot("r1"))
    by_point = {program.instructions[i].target.name: round(float(v[0]) * 1000, 6)
                for i, v in schedule.at_move.items()}
    assert by_point == {"home": 500.0, "above_a": 500.0, "pick": 500.0, "above_b": 3500.0, "place": 3500.0,
                        "middle": 2000.0}
    assert schedule.issues == []
    shifted = replace(program, external_rules=[ExternalRule("follow_tcp", offset=-0.3)])
    values = resolve_external(shifted, track, track.robot("r1")).at_move
    middle = next(i for i, ins in enumerate(program.instructions) if getattr(ins, "target", None)
                  and ins.target.name == "middle")
    assert values[middle][0] == pytest.approx(2.3)  # the base 300 mm ahead of the TCP


def test_follow_tcp_clamps_at_the_travel_with_one_warning_at_the_move(track):
    program = Program("far", robot="r1")
    program.external_rules.append(ExternalRule("follow_tcp", offset=-0.8))
    program.point("home", JointTarget(JointTarget.from_degrees(90, 0, 0, 0, 45, 0).joints, ExternalValues.of("3500mm")))
    program.point("over_b", CartesianTarget(Pose.from_kuka_abc(0, 0, 320, 0, 180, 0), "station_b"))
    program.ptp("home", velocity=100, zone=None, tool="vacuum").ptp("over_b", velocity=100, zone=None, tool="vacuum")
    schedule = resolve_external(program, track, track.robot("r1"))
    assert schedule.at_move[1][0] == pytest.approx(4.0)
    (issue,) = schedule.issues
    assert (issue.kind, issue.instruction) == ("external_rule", 1)
    assert "4300.0 mm" in issue.message and "clamped to 4000.0 mm" in issue.message
    traj = plan(program, track)
    assert [w.kind for w in traj.warnings] == ["external_rule"]
    assert traj.ext[-1][0] == pytest.approx(4.0)


def test_a_target_that_gives_its_values_keeps_them(track):
    program = Program("given", robot="r1")
    program.external_rules.append(ExternalRule("follow_tcp"))
    program.point("over_a", CartesianTarget(Pose.from_kuka_abc(0, 0, 320, 0, 180, 0), "station_a",
                                            ext=ExternalValues.of("900mm")))
    program.point("down_a", CartesianTarget(Pose.from_kuka_abc(0, 0, 200, 0, 180, 0), "station_a"))
    program.ptp("over_a", velocity=100, zone=None, tool="vacuum").lin("down_a", speed=200, zone=None, tool="vacuum")
    schedule = resolve_external(program, track, track.robot("r1"))
    assert schedule.at_move[0][0] == pytest.approx(0.9) and schedule.at_move[1][0] == pytest.approx(0.5)


# -- keep the seam flat -------------------------------------------------------------------------------


def test_seam_flat_turns_the_demo_pipe_so_the_torch_points_down_with_the_seam_level(welding):
    program = load_program(WELDING / "programs" / "weld_pipe.xml", welding)
    schedule = resolve_external(program, welding, welding.robot("r1"))
    assert schedule.issues == []
    values = {program.instructions[i].target.name: tuple(np.round(np.degrees(v), 6))
              for i, v in schedule.at_move.items() if hasattr(program.instructions[i], "target")}
    values.update({f"{program.instructions[i].targets[-1].name}": tuple(np.round(np.degrees(v), 6))
                   for i, v in schedule.at_move.items() if hasattr(program.instructions[i], "targets")})
    assert values == {"home": (0, 0), "above": (90, -180), "start": (90, -180), "half": (90, 0), "end": (90, 180),
                      "retract": (90, 180)}
    for i, ext in schedule.at_move.items():
        target = program.resolve(program.instructions[i].targets[-1] if hasattr(program.instructions[i], "targets")
                                 else program.instructions[i].target)
        if isinstance(target, CartesianTarget):
            down, level = _torch_and_seam(welding, target.pose.matrix, ext)
            assert down < 1e-6 and level < 1e-6


def test_seam_flat_takes_the_turn_the_seam_runs(welding):
    """With the seam point phi at the top E2 is 90 deg - phi: from the top (E2 0) the seam's far
    side is reached by E2 +180 or -180 deg; the CIRC that runs there decides (the seam stays flat
    on the way only turning with it)."""
    for via, turn in ((0, 180.0), (180, -180.0)):
        program = _on_pipe("turn", ("top", 90, 0.0), ("aux", via, 0.0), ("bottom", -90, 0.0))
        program.ptp("top", velocity=50, zone=None, tool="torch").circ("aux", "bottom", speed=50, zone=None,
                                                                      tool="torch", orientation="constant")
        schedule = resolve_external(program, welding, welding.robot("r1"))
        assert np.degrees(schedule.at_move[0]) == pytest.approx([90, 0], abs=1e-6)
        assert np.degrees(schedule.at_move[1]) == pytest.approx([90, turn], abs=1e-6)


def test_seam_flat_reports_a_point_it_cannot_make_flat_at_its_move(welding):
    program = _on_pipe("tilted", ("ok", -90, 0.05))
    dragged = seam_pose(-90).matrix @ Pose.from_kuka_abc(0, 0, 0, 0, 0, 90).matrix  # the torch along the seam
    program.point("along", CartesianTarget(Pose.from_matrix(dragged), "pipe"))
    program.ptp("ok", velocity=50, zone=None, tool="torch").ptp("along", velocity=50, zone=None, tool="torch")
    schedule = resolve_external(program, welding, welding.robot("r1"))
    (issue,) = schedule.issues
    assert (issue.kind, issue.instruction) == ("external_rule", 1)
    assert "keep the seam flat" in issue.message and "the seam 90.0 deg from level" in issue.message
    traj = plan(program, welding)  # the plan carries it to the check (a planning warning at PTP #2)
    assert [(w.kind, w.instruction) for w in traj.warnings] == [("external_rule", 1)]


# -- SPLINE with moving external axes ------------------------------------------------------------------


def _in_pipe(cell, traj, tool: str = "torch") -> np.ndarray:
    """The TCP in frame pipe at every sample (the positioner cell's robot stands fixed)."""
    from olp.robot.batch import flange_poses

    tree = cell.kinematics()
    robot = load_robot(cell.robot("r1").model)
    world = tree.robot_base("r1") @ flange_poses(robot.chain, traj.q) @ cell.tool(tool).tcp.matrix
    frames = np.array([tree.frame_matrix("pipe", tree.axes_of("r1", e)) for e in traj.ext])
    return np.linalg.inv(frames) @ world


def test_a_spline_on_the_moving_positioner_keeps_the_tcp_on_the_workpiece_spline(welding):
    """A SPLINE through three seam points while the rule turns the pipe under the torch: relative
    to the pipe the TCP stays on the spline through the points within 0.1 mm, E2 passes the
    middle point's rule value there and the torch points down at every point."""
    from olp.motion.spline import SplinePath

    program = _on_pipe("spline", ("p0", -90, 0.0), ("p1", -60, 0.0), ("p2", -30, 0.0), ("p3", 0, 0.0))
    program.ptp("p0", velocity=50, zone=None, tool="torch").spline(["p1", "p2", "p3"], speed=150, zone=None,
                                                                  tool="torch", orientation="slerp")
    traj = plan(program, welding)
    sel = traj.instruction == 1
    assert np.degrees(traj.ext[sel][-1]) == pytest.approx([90, 90], abs=1e-6)
    poses = _in_pipe(welding, traj)[sel]
    reference = SplinePath(np.stack([program.points[p].pose.matrix for p in ("p0", "p1", "p2", "p3")]), "slerp")
    curve = reference.positions(np.linspace(0, 1, 4001))
    off = np.min(np.linalg.norm(poses[:, None, :3, 3] - curve[None], axis=2), axis=1)
    assert off.max() < 1e-4
    assert np.allclose(poses[-1][:3, 3], curve[-1], atol=1e-6)
    for name, phi in (("p1", -60), ("p2", -30)):  # the TCP passes the point where the axes have its value
        k = int(np.argmin(np.linalg.norm(poses[:, :3, 3] - program.points[name].pose.position, axis=1)))
        assert math.degrees(traj.ext[sel][k][1]) == pytest.approx(90 - phi, abs=0.5)
        down, _ = _torch_and_seam(welding, poses[k], traj.ext[sel][k])
        assert down < 0.5


def test_a_spline_point_in_a_frame_off_the_positioner_is_refused_at_the_move(welding):
    program = _on_pipe("spline", ("p0", -90, 0.0), ("p1", -60, 0.0))
    program.point("fixed", CartesianTarget(Pose.from_kuka_abc(1000, 0, 900, 0, 180, 0), "world"))
    program.ptp("p0", velocity=50, zone=None, tool="torch").spline(["fixed", "p1"], speed=40, zone=None, tool="torch")
    with pytest.raises(OlpError, match="SPLINE point") as err:
        plan(program, welding)
    assert err.value.instruction == 1


# -- zones on coordinated moves --------------------------------------------------------------------------


def _two_arcs(zone):
    program = _on_pipe("arcs", ("a", -90, 0.0), ("b", -60, 0.0), ("c", -30, 0.0), ("d", 0, 0.0), ("e", 30, 0.0))
    program.ptp("a", velocity=50, zone=None, tool="torch")
    program.circ("b", "c", speed=150, zone=zone, tool="torch", orientation="slerp")
    program.circ("d", "e", speed=150, zone=None, tool="torch", orientation="slerp")
    return program


def test_a_zone_between_coordinated_arcs_rounds_the_corner_on_the_workpiece(welding):
    """The corner between two CIRCs that turn the positioner is blended: no stop, the blend
    relative to the pipe inside the zone's sphere round the corner, the axes cross-faded with it
    (continuous), the posts get the corner's own axis values."""
    blended = plan(_two_arcs(10), welding)
    exact = plan(_two_arcs(None), welding)
    assert not [w for w in blended.warnings if w.kind.startswith("zone")]
    (blend,) = blended.blends
    assert blend.instruction == 1 and blend.end > blend.start
    assert blended.duration < exact.duration
    poses = _in_pipe(welding, blended)
    corner = seam_pose(-30).position
    inside = (blended.t >= blend.start) & (blended.t <= blend.end)
    assert np.linalg.norm(poses[inside][:, :3, 3] - corner, axis=1).max() <= 0.010 + 1e-6
    assert np.linalg.norm(poses[:, :3, 3] - corner, axis=1).min() > 1e-4  # the corner itself is cut
    step = np.abs(np.diff(blended.ext, axis=0)).max()
    assert math.degrees(step) < 1.0  # no jump of the axes
    speed = np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1) / np.diff(blended.t)
    assert speed[inside[1:]].min() > 0.5 * 0.15  # it runs on through the corner
    assert np.degrees(blended.target_ext[1]) == pytest.approx([90, 120], abs=1e-6)


def test_a_zone_into_a_lin_the_track_follows_rounds_the_corner_in_world(track):
    """On the track the TCP's path is in world (a fixed frame): a LIN that stands still blends into
    the LIN along which the rule moves the track, the corner rounded inside the zone's sphere."""
    program = Program("glide", robot="r1")
    program.external_rules.append(ExternalRule("follow_tcp"))
    program.point("home", JointTarget(JointTarget.from_degrees(90, 0, 0, 0, 45, 0).joints, ExternalValues.of("500mm")))
    program.point("over_a", CartesianTarget(Pose.from_kuka_abc(0, 0, 320, 0, 180, 0), "station_a"))
    program.point("down_a", CartesianTarget(Pose.from_kuka_abc(0, 0, 220, 0, 180, 0), "station_a"))
    program.point("over_m", CartesianTarget(Pose.from_kuka_abc(300, 0, 320, 0, 180, 0), "station_a"))
    program.ptp("home", velocity=100, zone=None, tool="vacuum").lin("down_a", speed=800, zone=None, tool="vacuum")
    program.lin("over_a", speed=800, zone=50, tool="vacuum").lin("over_m", speed=800, zone=None, tool="vacuum")
    from olp.motion.options import MotionOptions

    traj = plan(program, track, options=MotionOptions(dt=0.012))  # a coarser sampling: a faster test
    assert not [w for w in traj.warnings if w.kind.startswith("zone")]
    (blend,) = traj.blends
    assert blend.instruction == 2
    inside = (traj.t >= blend.start) & (traj.t <= blend.end)
    corner = (track.kinematics().frame_matrix("station_a") @ program.points["over_a"].pose.matrix)[:3, 3]
    assert np.linalg.norm(traj.tcp[inside][:, :3, 3] - corner, axis=1).max() <= 0.050 + 1e-6
    assert traj.ext[-1][0] == pytest.approx(0.8) and traj.target_ext[2][0] == pytest.approx(0.5)


def _three_ptps(zone):
    program = _on_pipe("ptps", ("a", -90, 0.05), ("b", -45, 0.05), ("c", 0, 0.05))
    program.ptp("a", velocity=50, zone=None, tool="torch").ptp("b", velocity=50, zone=zone, tool="torch")
    program.ptp("c", velocity=50, zone=None, tool="torch")
    return program


def test_a_zone_between_synchronised_ptps_blends_arm_and_axes_in_joint_space(welding):
    """Two PTPs that turn the positioner, joined by a zone: one joint-space motion of the arm and
    the external axes, the corner cross-faded inside the zone's sphere (relative to the pipe),
    faster than stopping there; the corner keeps its own axis values for the posts."""
    blended, exact = plan(_three_ptps(20), welding), plan(_three_ptps(None), welding)
    assert not blended.warnings and [b.instruction for b in blended.blends] == [1]
    assert blended.duration < exact.duration
    (blend,) = blended.blends
    inside = (blended.t >= blend.start) & (blended.t <= blend.end)
    corner = seam_pose(-45, 0.05).position
    assert np.linalg.norm(_in_pipe(welding, blended)[inside][:, :3, 3] - corner, axis=1).max() <= 0.020 + 1e-6
    assert math.degrees(np.abs(np.diff(blended.ext, axis=0)).max()) < 1.0
    assert np.degrees(blended.target_ext[1]) == pytest.approx([90, 135], abs=1e-6)
    assert np.degrees(blended.ext[-1]) == pytest.approx([90, 90], abs=1e-6)


def test_a_zone_from_a_coordinated_ptp_into_a_lin_says_why_it_stops_exactly(welding):
    program = _on_pipe("mixed", ("a", -90, 0.05), ("b", 0, 0.05), ("c", 0, 0.0))
    program.ptp("a", velocity=50, zone=None, tool="torch").ptp("b", velocity=50, zone=20, tool="torch")
    program.lin("c", speed=100, zone=None, tool="torch")
    traj = plan(program, welding)
    (warning,) = [w for w in traj.warnings if w.kind == "zone_ignored"]
    assert warning.instruction == 1 and "a PTP and a LIN do not blend" in warning.message
    assert "stops exactly" in warning.message and not traj.blends


# -- export and import --------------------------------------------------------------------------------------


@pytest.mark.parametrize("post, style", [("kuka_krl", "plain"), ("abb_rapid", "module")])
def test_a_rule_program_exports_the_resolved_values_and_comes_back_with_them(track, post, style):
    """The posts write the rule as a comment and the values the rule chose at every point; read
    back, each move's target has exactly those values and the description is the program's."""
    from olp.post import ExportOptions, export_program, load_post

    program = Program("follow", robot="r1", description="Follow the TCP")
    program.external_rules.append(ExternalRule("follow_tcp"))
    program.point("home", JointTarget(JointTarget.from_degrees(90, 0, 0, 0, 45, 0).joints, ExternalValues.of("500mm")))
    program.point("over_a", CartesianTarget(Pose.from_kuka_abc(0, 0, 320, 0, 180, 0), "station_a"))
    program.point("over_m", CartesianTarget(Pose.from_kuka_abc(900, 0, 320, 0, 180, 0), "station_a"))
    program.ptp("home", velocity=100, zone=None, tool="vacuum").ptp("over_a", velocity=100, zone=None, tool="vacuum")
    program.lin("over_m", speed=500, zone=None, tool="vacuum")
    result = export_program(program, track, post, ExportOptions(style=style))
    text = "\n".join(result.files.values())
    assert rule_lines(program)[0] in text
    back = load_post(post).import_(result.files, cell=track, main=result.main)
    assert not [str(i) for i in back.issues if i.severity != "info"]
    assert back.program.description == "Follow the TCP"
    expected = resolve_external(program, track, track.robot("r1")).at_move
    got = [back.program.resolve(ins.target).ext for _, ins in back.program.moves()]
    assert [round(e.values[0] * 1000, 3) for e in got] == [round(expected[i][0] * 1000, 3) for i in sorted(expected)]
    assert got[-1].values[0] == pytest.approx(1.4)  # non-zero: the track followed 900 mm
    assert isinstance(back.program.instructions[-1], Lin)


def test_a_spline_that_moves_the_positioner_writes_each_points_own_values(welding):
    """KRL's SPL points each carry the E values where the path passes them (planned: the
    trajectory's slot_ext; without a plan the rule's values), not the last point's."""
    import re

    from olp.post import ExportOptions, export_program

    program = _on_pipe("spline", ("p0", -90, 0.0), ("p1", -60, 0.0), ("p2", -30, 0.0), ("p3", 0, 0.0))
    program.ptp("p0", velocity=50, zone=None, tool="torch").spline(["p1", "p2", "p3"], speed=150, zone=None,
                                                                  tool="torch")
    traj = plan(program, welding)
    assert np.degrees(traj.slot_ext[(1, 0)]) == pytest.approx([90, 150], abs=1e-6)
    for trajectory in (traj, None):
        result = export_program(program, welding, "kuka_krl", ExportOptions(style="plain"), trajectory=trajectory)
        dat = next(text for name, text in result.files.items() if name.endswith(".dat"))
        e2 = {m.group(1): float(m.group(2)) for m in re.finditer(r"DECL E6POS X?(p\d)=\{[^}]*,E2 ([-\d.]+),", dat)}
        assert e2 == {"p0": 180.0, "p1": 150.0, "p2": 120.0, "p3": 90.0}


# -- the joints at every target slot ------------------------------------------------------------------


def _pipe_tcp(cell, q, ext, tool: str = "torch") -> np.ndarray:
    """The TCP of arm joints q in frame pipe, the positioner at ext (4x4)."""
    tree = cell.kinematics()
    robot = load_robot(cell.robot("r1").model)
    world = tree.robot_base("r1") @ robot.fk_matrix(q) @ cell.tool(tool).tcp.matrix
    return np.linalg.inv(tree.frame_matrix("pipe", tree.axes_of("r1", ext))) @ world


def _passes(cell, traj, in_pipe, i: int, slot: int, point: np.ndarray) -> None:
    """Slot `slot` of move i has the joints where the trajectory passes `point` (a position in pipe;
    in_pipe: the TCP in pipe at every sample): near the joints of the sample closest to it, and with
    the configuration code of those joints."""
    robot = load_robot(cell.robot("r1").model)
    solution = traj.solution(i, slot)
    sel = np.flatnonzero(traj.instruction == i)
    k = sel[np.argmin(np.linalg.norm(in_pipe[sel][:, :3, 3] - point, axis=1))]
    assert np.abs(solution.joints - traj.q[k]).max() < math.radians(1.0)
    assert solution.code == robot.branch(solution.joints).code == robot.branch(traj.q[k]).code
    assert np.linalg.norm(_pipe_tcp(cell, solution.joints, traj.ext[k])[:3, 3] - point) < 0.003


def test_coordinated_moves_record_the_joints_at_every_target_slot(welding):
    """A SPLINE and CIRCs that turn the positioner record Trajectory.solutions at every slot, as the
    flat planner does: at a SPLINE's inner points the joints that put the TCP on the point with the
    axes where the path passes it (Trajectory.slot_ext), at a CIRC's auxiliary point the joints
    where the arc passes it, at the last slot the move's end (a blended corner: its own solution)."""
    program = _on_pipe("spline", ("p0", -90, 0.0), ("p1", -60, 0.0), ("p2", -30, 0.0), ("p3", 0, 0.0))
    program.ptp("p0", velocity=50, zone=None, tool="torch").spline(["p1", "p2", "p3"], speed=150, zone=None,
                                                                  tool="torch", orientation="slerp")
    traj = plan(program, welding, options=MotionOptions(dt=0.02))  # coarser samples: a faster test
    assert sorted(k for i, k in traj.solutions if i == 1) == [0, 1, 2]
    in_pipe = _in_pipe(welding, traj)
    for slot, name in enumerate(("p1", "p2")):
        tcp = _pipe_tcp(welding, traj.solution(1, slot).joints, traj.slot_ext[(1, slot)])
        assert np.allclose(tcp, program.points[name].pose.matrix, atol=1e-6)
        _passes(welding, traj, in_pipe, 1, slot, program.points[name].pose.position)
    assert np.allclose(traj.solution(1).joints, traj.q[-1]) and np.array_equal(traj.target_joints[1], traj.q[-1])

    for zone, corner in ((None, "c"), (10, "c")):  # each CIRC coordinated alone, then both blended
        program = _two_arcs(zone)
        traj = plan(program, welding, options=MotionOptions(dt=0.02))
        assert sorted(traj.solutions) == [(0, 0), (1, 0), (1, 1), (2, 0), (2, 1)]
        in_pipe = _in_pipe(welding, traj)
        _passes(welding, traj, in_pipe, 1, 0, program.points["b"].pose.position)
        _passes(welding, traj, in_pipe, 2, 0, program.points["d"].pose.position)
        assert np.array_equal(traj.solution(1, 1).joints, traj.target_joints[1])
        end = _pipe_tcp(welding, traj.solution(1, 1).joints, traj.target_ext[1])
        assert np.allclose(end[:3, 3], program.points[corner].pose.position, atol=1e-6)
