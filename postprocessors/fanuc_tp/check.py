"""What TP cannot say, or says differently from the simulation: collected as Issues."""

from __future__ import annotations

from functools import singledispatch

from olp.cell.model import FLANGE, WORLD
from olp.post.api import Issue
from olp.post.checking import CheckContext, NumberRule
from olp.program.instructions import Circ, Comment, Lin, Ptp, SetOutput, Spline, Wait, WaitInput
from olp.program.targets import CartesianTarget
from olp.postprocessors.fanuc_tp.language import MAX_IO, UFRAMES, UTOOLS


def check_program(program, cell, options, robot) -> list[Issue]:
    issues: list[Issue] = []
    ctx = CheckContext(program, cell, options, issues)
    ctx.robot_fits(robot, "TP", "positions (X Y Z W P R with CONFIG, or J1..J6)")
    ctx.each(_check)
    indexed = program.moves()
    moves = [ins for _, ins in indexed]
    if any(ins.acceleration is not None for ins in moves):
        first = next(i for i, ins in program.moves() if ins.acceleration is not None)
        ctx.add("warning", "not_expressible", f"{ctx.where(first)}: accelerations are not written (TP's ACC option "
                "is a percentage of the controller's own acceleration, which olp does not know): the controller "
                "accelerates as it is tuned, the timing differs from the simulation", first, once="acc")
    if any(ins.tool == FLANGE for ins in moves):
        first = next(i for i, ins in program.moves() if ins.tool == FLANGE)
        ctx.add("warning", "numbering", f"{ctx.where(first)}: moves with the bare flange are written with "
                "UTOOL_NUM=0 (the faceplate): if the controller refuses tool 0, give the cell a tool with a zero "
                "offset and a number", first, once="flange")
    frames = sorted({t.frame for i, _ in indexed for t in ctx.targets(i)  # resolved once, by the per-move checks
                     if isinstance(t, CartesianTarget) and t.frame != WORLD})
    if frames:
        ctx.add("info", "controller_data", "user frames are selected by number (UFRAME_NUM): enter their values "
                "(listed in the export's controller_data note, in FANUC's world frame) on the controller: "
                + ", ".join(f"{f} = UFRAME[{cell.frame(f).number}]" for f in frames if cell.frame(f).number))
    ctx.grippers("switch the gripper with DO[n]=ON/OFF (or set the 'gripper' template); the payload is not "
                 "changed")
    return issues


@singledispatch
def _check(ins, i, ctx: CheckContext) -> None:
    pass


def _has(number) -> str:
    return "no number" if number is None else f"number {number}"


TOOL_NUMBERS = NumberRule(lambda n: n is not None and n in UTOOLS and n != 0,
                          lambda name, n: f"tool {name!r} has {_has(n)}; TP selects tool frames UTOOL_NUM=1..10: "
                          "give the tool a number in the cell")
FRAME_NUMBERS = NumberRule(lambda n: n is not None and n in UFRAMES and n != 0,
                           lambda name, n: f"frame {name!r} has {_has(n)}; TP selects user frames UFRAME_NUM=1..9: "
                           "give the frame a number in the cell")


def _check_move(ins, i, ctx: CheckContext) -> None:
    ctx.numbering(ins, i, TOOL_NUMBERS, FRAME_NUMBERS)


def _check_zone_mm(ins, i, ctx: CheckContext) -> None:
    if ins.zone is None:
        return
    cnt = ins.zone * 1000.0 * float(ctx.settings["cnt_per_mm"])
    if cnt > 100.0:
        ctx.add("warning", "clipped", f"{ctx.where(i)}: a zone of {ins.zone * 1000:g} mm is written as CNT100, the "
                "largest smoothing TP has", i)
    elif abs(cnt - round(cnt)) > 1e-9:
        ctx.add("info", "approximated", f"{ctx.where(i)}: CNT takes whole numbers; a zone of {ins.zone * 1000:g} mm "
                f"is written as CNT{round(cnt)}", i)
    ctx.add("info", "approximated", "TP's CNT is a smoothing level 0..100, not a distance: a zone of n mm is "
            "written as CNTn (setting cnt_per_mm) and read back so; the controller's corner differs from the "
            "simulated one", i, once="cnt")


def _check_speed_mm(ins, i, ctx: CheckContext) -> None:
    mm = ins.speed * 1000.0
    if abs(mm - round(mm)) > 1e-6 or mm < 1.0:
        ctx.add("info", "approximated", f"{ctx.where(i)}: TP speeds are whole mm/sec; {mm:g} mm/s is written as "
                f"{max(1, round(mm))}mm/sec", i)


@_check.register(Ptp)
def _(ins, i, ctx) -> None:
    _check_move(ins, i, ctx)
    pct = ins.speed * 100.0
    if abs(pct - round(pct)) > 1e-6 or pct < 1.0:
        ctx.add("info", "approximated", f"{ctx.where(i)}: J speeds are whole percents; {pct:g} % is written as "
                f"{max(1, min(100, round(pct)))}%", i)
    if ins.zone is not None and ins.zone_fraction is None:
        ctx.add("warning", "approximated", f"{ctx.where(i)}: a J move's CNT is a level, not a distance: the PTP zone "
                f"of {ins.zone * 1000:g} mm is written as CNT{min(100, round(ins.zone * 1000))} and reads back as "
                "that percentage", i)


def _check_path(ins, i, ctx: CheckContext) -> None:
    """What L, C and the L moves of a spline share: numbers, speed, CNT, the frame of the points."""
    _check_move(ins, i, ctx)
    _check_speed_mm(ins, i, ctx)
    _check_zone_mm(ins, i, ctx)
    ctx.path_targets(ins, i, "position", "the user frame of its last point")


@_check.register(Lin)
def _(ins, i, ctx) -> None:
    _check_path(ins, i, ctx)
    ctx.orientation(ins, i, "L interpolates the orientation from start to end; orientation {orientation} is not "
                    "expressible")


@_check.register(Circ)
def _(ins, i, ctx) -> None:
    _check_path(ins, i, ctx)
    ctx.circle_angle(ins, i, "C")
    ctx.orientation(ins, i, "orientation {orientation} is not expressible with C")


@_check.register(Spline)
def _(ins, i, ctx) -> None:
    _check_path(ins, i, ctx)
    ctx.add("info", "approximated", f"{ctx.where(i)}: TP has no spline motion; it is written as L moves through "
            "its points blended with CNT100 (marked with olp spline comments, read back as the spline): the "
            "controller's path is not the simulated spline", i, once="spline")


@_check.register(SetOutput)
def _(ins, i, ctx) -> None:
    _check_signal(ins.signal, "out", i, ctx)


@_check.register(Wait)
def _(ins, i, ctx) -> None:
    if abs(ins.seconds * 100 - round(ins.seconds * 100)) > 1e-6:
        ctx.add("info", "approximated", f"{ctx.where(i)}: WAIT resolves 0.01 s; {ins.seconds:g} s is written as "
                f"{round(ins.seconds, 2):.2f}(sec)", i)


@_check.register(WaitInput)
def _(ins, i, ctx) -> None:
    _check_signal(ins.signal, "in", i, ctx)
    if ins.timeout is not None:
        ctx.add("info", "timeout", f"{ctx.where(i)}: a wait with a timeout is written as $WAITTMOUT (1/100 s) and "
                "WAIT ... TIMEOUT,LBL[n] with LBL[n] right after it: the program goes on after the timeout, as the "
                "simulation does", i, once="timeout")


@_check.register(Comment)
def _(ins, i, ctx) -> None:
    longest = int(ctx.settings["comment_length"])
    if any(len(line) > longest for line in ins.text.split("\n")):
        ctx.add("info", "split", f"{ctx.where(i)}: a ! remark holds {longest} characters on the pendant; the "
                "comment is split into several remarks", i)


def _check_signal(name: str, direction: str, i: int, ctx: CheckContext) -> None:
    try:
        number = ctx.cell.signal(name).number
    except KeyError:
        return
    if not 1 <= number <= MAX_IO:
        ctx.add("error", "not_expressible", f"{ctx.where(i)}: signal {name!r} has number {number}; TP's "
                f"D{'O' if direction == 'out' else 'I'}[n] count from 1 (to {MAX_IO}): renumber the signal", i)


def flag_warnings(program, solution) -> list[Issue]:
    """The CONFIG of every Cartesian position is written; L and C keep the configuration the arm is
    in (a change along the path is reported by configuration_changes)."""
    return []


__all__ = ["check_program", "flag_warnings"]
