#!/usr/bin/env python3
"""Build the demo cells (cell.xml) and their programs through olp's Python API.

Every Cartesian point is taught the way a pendant would: the generator solves the robot's IK for
it (nearest to the previous point), stores that joint vector as the point's joints hint and its
branch as the configuration, and refuses to write a point that is unreachable within the joint
limits (with a margin). Geometry (torch TCP, seams, heights) comes from make_meshes.py.

    python cells/make_meshes.py && python cells/make_demo_cells.py
"""

from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT.parent))  # run from a checkout without installing olp
sys.path.insert(0, str(ROOT))

import make_meshes as geo  # noqa: E402

from olp import load_robot  # noqa: E402
from olp.cell import (  # noqa: E402
    AllowedCollision,
    Box,
    Cell,
    Cylinder,
    Frame,
    Mesh,
    Part,
    RobotPlacement,
    Signal,
    Tool,
    save_cell,
)
from olp.geometry import Pose  # noqa: E402
from olp.program import JointTarget, Program, save_program  # noqa: E402

LIMIT_MARGIN = math.radians(5.0)


def mm(x: float, y: float, z: float, a: float = 0.0, b: float = 0.0, c: float = 0.0) -> Pose:
    return Pose.from_kuka_abc(x, y, z, a, b, c)


def tool_pose(position_mm, z_axis, x_hint) -> Pose:
    """A TCP pose whose z axis (the tool's working direction) is `z_axis`."""
    z = np.asarray(z_axis, float) / np.linalg.norm(z_axis)
    x = np.asarray(x_hint, float) - z * (z @ x_hint)
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])
    return _rounded(Pose.from_rotation(R, np.asarray(position_mm, float) / 1000.0))


def _rounded(pose: Pose) -> Pose:
    # Taught points hold 0.01 mm and 0.001 deg, like a pendant display; keeps the files readable.
    x, y, z, a, b, c = pose.to_kuka_abc()
    return Pose.from_kuka_abc(*(round(v, 2) for v in (x, y, z)), *(round(v, 3) for v in (a, b, c)))


class Teacher:
    """Teaches points into a program, checking each with the robot's IK."""

    def __init__(self, cell: Cell, program: Program, tool: str) -> None:
        self.cell = cell
        self.program = program
        placement = cell.robot(program.robot)
        self.robot = load_robot(placement.model)
        self.base = placement.base
        self.tcp = cell.tool(tool).tcp
        self.q = np.asarray(self.robot.home, float)

    def solve(self, pose: Pose, frame: str, near=None) -> np.ndarray | None:
        flange = self.base.inv() @ self.cell.frame_pose(frame) @ pose @ self.tcp.inv()
        result = self.robot.ik(flange, near=self.q if near is None else near)
        for q in result.solutions:
            if self.robot.within_limits(q, margin=LIMIT_MARGIN):
                return q
        return None

    def point(self, name: str, pose: Pose, frame: str):
        q = self.solve(pose, frame)
        if q is None:
            raise SystemExit(f"{self.program.name}: point {name} is not reachable")
        self.q = q
        return self.program.point(
            name, pose, frame=frame, branch=self.robot.branch(q), joints_hint=tuple(_round_q(q))
        )

    def joints(self, name: str, degrees) -> object:
        target = JointTarget.from_degrees(*degrees)
        self.q = np.asarray(target.joints)
        return self.program.point(name, target)


def _round_q(q) -> list[float]:
    return [math.radians(round(math.degrees(v), 3)) for v in q]


# -- (a) arc welding -----------------------------------------------------------------------------


def welding_cell() -> Cell:
    tcp, tilt = geo.torch_tcp()
    return Cell(
        name="kuka_arc_welding",
        description=(
            "KUKA KR 6 R900 sixx on a riser welds a T-joint (two fillet seams) and half of the "
            "seam around a pipe stub on a welding table."
        ),
        robots=(RobotPlacement("r1", "kuka_kr6_r900_sixx", mm(0, 0, 400)),),
        tools=(
            Tool(
                "torch",
                tcp=mm(round(tcp[0], 2), 0, round(tcp[2], 2), 0, tilt, 0),
                mass=1.9,
                cog=(0.012, 0.0, 0.19),
                shape=Mesh("meshes/torch.stl", "mm"),
                colour="#c8a040",
                number=1,
            ),
        ),
        frames=(
            Frame("table", mm(750, 0, geo.TABLE_HEIGHT), number=1),
            Frame("workpiece", mm(-150, 0, 0, 0, 0, 0), parent="table", number=2),
        ),
        parts=(
            Part("pedestal", Mesh("meshes/pedestal.stl", "mm"), mm(0, 0, 400), colour="#404850",
                 kind="fixture"),
            Part("welding_table", Mesh("meshes/welding_table.stl", "mm"), frame="table",
                 colour="#5a6470", kind="fixture"),
            Part("weldment", Mesh("meshes/workpiece.stl", "mm"), frame="workpiece",
                 colour="#9aa4ae", kind="fixture"),
            Part("seams", Mesh("meshes/seams.stl", "mm"), frame="workpiece", colour="#e07020",
                 kind="fixture"),
        ),
        signals=(
            Signal("torch_on", "out", 1),
            Signal("gas_on", "out", 2),
            Signal("arc_ok", "in", 1),
        ),
        allowed_collisions=(
            AllowedCollision("torch", "seams"),
            AllowedCollision("r1", "pedestal"),
            AllowedCollision("weldment", "welding_table"),
            AllowedCollision("seams", "weldment"),
        ),
    )


def _best_roll(teacher: Teacher, frames: list[tuple[np.ndarray, np.ndarray, np.ndarray]], frame: str):
    """The rotation of the torch about its own axis that keeps a seam's points well reachable.

    frames: (position mm, torch direction, travel direction) along the seam; returns the x hint
    function to use for all of them.
    """
    best = None
    home = np.asarray(teacher.robot.home)
    for roll in range(0, 360, 15):
        def x_hint(d, t, roll=math.radians(roll)):
            side = np.cross(d, t)
            return math.cos(roll) * t + math.sin(roll) * side
        cost, q = 0.0, teacher.q
        for p, d, t in frames:
            q = teacher.solve(tool_pose(p, d, x_hint(d, t)), frame, near=q)
            if q is None:
                break
            cost += float(np.sum((q - home) ** 2)) + (10.0 if abs(q[4]) < math.radians(15) else 0.0)
        else:
            if best is None or cost < best[0]:
                best = (cost, x_hint)
    if best is None:
        raise SystemExit("no torch roll reaches the whole seam")
    return best[1]


def weld_program(cell: Cell) -> Program:
    prog = Program("weld_seams", robot="r1", description="Weld the T-joint fillets and the pipe stub.")
    prog.defaults(tool="torch", frame="workpiece")
    t = Teacher(cell, prog, "torch")
    home = t.joints("home", (0, -90, 90, 0, 30, 0))
    prog.comment("Arc welding: two fillet seams along the web plate, then half of the pipe seam")
    prog.set_output("torch_on", False).set_output("gas_on", False)
    prog.ptp(home, velocity=100)
    travel_angle = math.radians(10.0)  # push the torch slightly ahead (forehand welding)
    standoff = 60.0  # mm, approach and retract distance along the torch axis
    for side, (start, end) in geo.seam_lines().items():
        tvec = (end - start) / np.linalg.norm(end - start)
        away = np.array([0.0, -1.0 if side == "left" else 1.0, 0.0])  # from the web outwards
        d = -away / math.sqrt(2) + np.array([0, 0, -1]) / math.sqrt(2)  # 45 deg work angle
        d = math.cos(travel_angle) * d + math.sin(travel_angle) * tvec
        seam = [(start - standoff * d, d, tvec), (start, d, tvec), (end, d, tvec),
                (end - standoff * d, d, tvec)]
        x_hint = _best_roll(t, seam, "workpiece")
        tag = side[0].upper()
        approach, first, last, retract = (
            t.point(f"{tag}{name}", tool_pose(p, dd, x_hint(dd, tt)), "workpiece")
            for name, (p, dd, tt) in zip(("_approach", "_start", "_end", "_retract"), seam)
        )
        prog.comment(f"fillet seam {side} of the web")
        prog.ptp(approach, velocity=60, zone=20)
        prog.lin(first, speed=150, zone=None)
        _arc_on(prog)
        prog.lin(last, speed=8, zone=None)
        _arc_off(prog)
        prog.lin(retract, speed=150, zone=10)
    # Pipe stub: a fillet all around; the robot welds the half away from the web (phi 150..330 deg)
    # in two arcs, the torch tilted 45 deg outwards and turning with the seam. The other half is
    # welded after the part has been turned.
    cx, cy = geo.PIPE_CENTRE
    z = geo.PLATE[2]

    def on_pipe(phi_deg: float, lift: float = 0.0):
        phi = math.radians(phi_deg)
        n = np.array([math.cos(phi), math.sin(phi), 0.0])
        tvec = np.array([-math.sin(phi), math.cos(phi), 0.0])
        d = (-n + np.array([0.0, 0.0, -1.0])) / math.sqrt(2)
        root = np.array([cx, cy, z]) + geo.PIPE_RADIUS * n
        return root - lift * d, d, tvec

    arc = [on_pipe(150, standoff)] + [on_pipe(phi) for phi in (150, 195, 240, 285, 330)]
    arc.append(on_pipe(330, standoff))
    x_hint = _best_roll(t, arc, "workpiece")
    names = ("C_approach", "C_start", "C_aux1", "C_mid", "C_aux2", "C_end", "C_retract")
    refs = [t.point(n, tool_pose(p, d, x_hint(d, tv)), "workpiece") for n, (p, d, tv) in zip(names, arc)]
    prog.comment("pipe stub, the half away from the web: two arcs of 90 deg")
    prog.ptp(refs[0], velocity=60, zone=20)
    prog.lin(refs[1], speed=150, zone=None)
    _arc_on(prog)
    prog.circ(refs[2], refs[3], speed=8, zone=2)
    prog.circ(refs[4], refs[5], speed=8, zone=None)
    _arc_off(prog)
    prog.lin(refs[6], speed=150, zone=10)
    prog.ptp(home, velocity=100, zone=None)
    return prog


def _arc_on(prog: Program) -> None:
    prog.set_output("gas_on", True).wait(0.3)  # gas pre-flow
    prog.set_output("torch_on", True).wait_input("arc_ok", True, timeout=2.0)


def _arc_off(prog: Program) -> None:
    prog.set_output("torch_on", False).wait(0.5)  # crater fill and gas post-flow
    prog.set_output("gas_on", False)


# -- (b) pick and place --------------------------------------------------------------------------

PART_SIZE = (50.0, 50.0, 40.0)
PICK_X = (290.0, 220.0, 150.0)  # conveyor frame: the first part lies against the end stop
PLACE_X = (-90.0, 0.0, 90.0)  # pallet frame


def pick_cell() -> Cell:
    belt_z = geo.CONVEYOR_HEIGHT
    parts = [
        Part("robot_stand", Mesh("meshes/robot_stand.stl", "mm"), mm(0, 0, 500), colour="#3c4048",
             kind="fixture"),
        Part("conveyor_belt", Mesh("meshes/conveyor.stl", "mm"), frame="conveyor", colour="#30343a",
             kind="fixture"),
        Part("pallet_table", Box((0.4, 0.4, 0.45)), mm(300, -320, 225), colour="#707880",
             kind="fixture"),
        Part("pallet_deck", Mesh("meshes/pallet.stl", "mm"), frame="pallet", colour="#c89858",
             kind="fixture"),
    ]
    for i, x in enumerate(PICK_X, 1):
        size = tuple(v / 1000.0 for v in PART_SIZE)
        parts.append(Part(f"box_{i}", Box(size), mm(x, 0, PART_SIZE[2] / 2), frame="conveyor",
                          colour=("#d04030", "#3070c0", "#40a050")[i - 1]))
    return Cell(
        name="abb_pick_and_place",
        description=(
            "ABB IRB 120 with a vacuum cup picks boxes from the end of a belt conveyor and places "
            "them on a pallet."
        ),
        robots=(RobotPlacement("r1", "abb_irb120", mm(0, 0, 500)),),
        tools=(
            Tool("vacuum", tcp=mm(0, 0, geo.CUP_LENGTH), mass=0.45, cog=(0.0, 0.0, 0.035),
                 shape=Mesh("meshes/vacuum_gripper.stl", "mm"), colour="#e0e0e0", number=1),
        ),
        frames=(
            # the conveyor runs towards -x: its frame is turned half a turn so +x points to the stop
            Frame("conveyor", mm(350, 340, belt_z, 180, 0, 0), number=1),
            Frame("pallet", mm(300, -320, 450 + geo.PALLET[2]), number=2),
        ),
        parts=tuple(parts),
        signals=(
            Signal("vacuum_on", "out", 1),
            Signal("blow_off", "out", 2),
            Signal("part_present", "in", 1),
            Signal("vacuum_ok", "in", 2),
        ),
        allowed_collisions=(
            AllowedCollision("r1", "robot_stand"),
            AllowedCollision("pallet_deck", "pallet_table"),
        )
        + tuple(AllowedCollision(f"box_{i}", "conveyor_belt") for i in (1, 2, 3))
        + tuple(AllowedCollision("vacuum", f"box_{i}") for i in (1, 2, 3)),
    )


def pick_program(cell: Cell) -> Program:
    prog = Program("pick_and_place", robot="r1", description="Move three boxes from the conveyor to the pallet.")
    prog.defaults(tool="vacuum")
    t = Teacher(cell, prog, "vacuum")
    home = t.joints("home", (0, 0, 0, 0, 30, 0))
    prog.ptp(home, velocity=100)
    lift = 80.0
    h = PART_SIZE[2]
    for i, (px, qx) in enumerate(zip(PICK_X, PLACE_X), 1):
        # cup pointing down onto the box top; in the turned conveyor frame that is A=0, B=180
        above = t.point(f"pick{i}_above", mm(px, 0, h + lift, 0, 180, 0), "conveyor")
        pick = t.point(f"pick{i}", mm(px, 0, h, 0, 180, 0), "conveyor")
        drop_above = t.point(f"place{i}_above", mm(qx, 0, h + lift, 0, 180, 0), "pallet")
        drop = t.point(f"place{i}", mm(qx, 0, h, 0, 180, 0), "pallet")
        prog.comment(f"box {i}")
        prog.ptp(above, velocity=80, zone=30)
        prog.wait_input("part_present", True, timeout=10.0)
        prog.lin(pick, speed=200, zone=None)
        prog.set_output("vacuum_on", True).wait_input("vacuum_ok", True, timeout=1.0)
        prog.grip(f"box_{i}")
        prog.lin(above, speed=400, zone=20)
        prog.ptp(drop_above, velocity=80, zone=30)
        prog.lin(drop, speed=200, zone=None)
        prog.set_output("vacuum_on", False).release(f"box_{i}")
        prog.set_output("blow_off", True).wait(0.1).set_output("blow_off", False)
        prog.lin(drop_above, speed=400, zone=20)
    prog.ptp(home, velocity=100)
    return prog


# -- (c) collision demo --------------------------------------------------------------------------


def collision_cell() -> Cell:
    return Cell(
        name="collision_demo",
        description=(
            "ABB IRB 2600 with a deburring spindle between two castings; a building pillar "
            "stands between them. The bundled program's straight move hits the pillar."
        ),
        robots=(RobotPlacement("r1", "abb_irb2600", mm(0, 0, 0)),),
        tools=(
            Tool("spindle", tcp=mm(0, 0, geo.SPINDLE_LENGTH), mass=6.5, cog=(0.0, 0.0, 0.08),
                 shape=Mesh("meshes/spindle.stl", "mm"), colour="#d0d4d8", number=1),
        ),
        frames=(
            Frame("stand_left", mm(800, 900, 700), number=1),
            Frame("stand_right", mm(800, -900, 700), number=2),
        ),
        parts=(
            Part("pillar", Cylinder(0.2, 3.0), mm(900, 0, 1500), colour="#b0a898", kind="fixture"),
            Part("fence", Mesh("meshes/fence.stl", "mm"), mm(300, 0, 0), colour="#e8c02060",
                 kind="fixture"),
            Part("table_left", Box((0.5, 0.5, 0.7)), mm(0, 0, -350), frame="stand_left",
                 colour="#707880", kind="fixture"),
            Part("table_right", Box((0.5, 0.5, 0.7)), mm(0, 0, -350), frame="stand_right",
                 colour="#707880", kind="fixture"),
            Part("casting_left", Cylinder(0.12, 0.1), mm(0, 0, 50), frame="stand_left",
                 colour="#8a8f96"),
            Part("casting_right", Cylinder(0.12, 0.1), mm(0, 0, 50), frame="stand_right",
                 colour="#8a8f96"),
        ),
        signals=(Signal("spindle_on", "out", 1),),
        allowed_collisions=(
            AllowedCollision("spindle", "casting_left"),  # the burr works on the casting's edge
            AllowedCollision("spindle", "casting_right"),
            AllowedCollision("casting_left", "table_left"),
            AllowedCollision("casting_right", "table_right"),
        ),
    )


def collision_program(cell: Cell) -> Program:
    prog = Program("deburr_naive", robot="r1",
                   description="Deburr two castings; the move between them is deliberately naive.")
    prog.defaults(tool="spindle")
    t = Teacher(cell, prog, "spindle")
    home = t.joints("home", (0, -60, 20, 0, 90, 0))  # arm drawn back, clear of the pillar
    down = dict(a=0, b=180, c=0)
    pts = {}
    for side in ("left", "right"):
        frame = f"stand_{side}"
        pts[side] = (
            t.point(f"{side}_above", mm(0, 0, 250, **down), frame),
            t.point(f"{side}_edge", mm(120, 0, 100, **down), frame),
            t.point(f"{side}_aux", mm(0, 120, 100, **down), frame),
            t.point(f"{side}_edge2", mm(-120, 0, 100, **down), frame),
        )
    prog.ptp(home, velocity=100)
    for i, side in enumerate(("left", "right")):
        above, edge, aux, edge2 = pts[side]
        if i == 1:
            prog.comment(
                "NAIVE MOVE: this LIN goes straight from the left casting to the right one and cuts "
                "through the pillar (x = 900 mm, y = 0). The collision check must report it; the "
                "fix is a PTP via a point in front of the pillar (x < 500 mm)."
            )
            prog.lin(above, speed=500, zone=None)
        else:
            prog.ptp(above, velocity=80, zone=None)
        prog.lin(edge, speed=200, zone=None)
        prog.set_output("spindle_on", True)
        prog.circ(aux, edge2, speed=50, zone=None)
        prog.set_output("spindle_on", False)
        prog.lin(above, speed=200, zone=None)
    prog.ptp(home, velocity=100)
    return prog


def main() -> None:
    for make_cell, make_program in (
        (welding_cell, weld_program),
        (pick_cell, pick_program),
        (collision_cell, collision_program),
    ):
        cell = make_cell()
        folder = ROOT / cell.name
        folder.mkdir(exist_ok=True)
        save_cell(cell, folder)
        cell = replace(cell, folder=folder)
        program = make_program(cell)
        (folder / "programs").mkdir(exist_ok=True)
        save_program(program, folder / "programs" / f"{program.name}.xml")
        print(f"{cell.name}: {len(program.points)} points, {len(program.instructions)} instructions")


if __name__ == "__main__":
    main()
