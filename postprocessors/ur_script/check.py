"""What URScript cannot say, or says differently from the simulation: collected as Issues."""

from __future__ import annotations

from functools import singledispatch

from olp.post.api import Issue
from olp.post.checking import CheckContext
from olp.program.instructions import Circ, Lin, Ptp, SetOutput, Spline, WaitInput
from olp.postprocessors.ur_script.language import signal_functions


def check_program(program, cell, options, robot) -> list[Issue]:
    issues: list[Issue] = []
    ctx = CheckContext(program, cell, options, issues)
    ctx.robot_fits(robot, "URScript", "joint positions and poses")
    ctx.each(_check)
    moves = [ins for _, ins in program.moves()]
    if any(ins.acceleration is None for ins in moves):
        ctx.add("info", "speed", "moves without an acceleration are written without a=: the controller's "
                "defaults apply (movej 1.4 rad/s^2, movel/movec/movep 1.2 m/s^2), the simulation used the "
                "robot's axis limits (PTP) and 2 m/s^2 (path moves): the timing differs, the path does not")
    used = {ins.signal for ins in program.instructions if isinstance(ins, (SetOutput, WaitInput))}
    signals = sorted({(s.direction, s.number, s.name) for s in cell.signals if s.name in used})
    if signals:
        ctx.add("info", "signals", "signals are written by number (0..7 standard, 8..15 configurable 0..7, "
                "16..17 tool 0..1): " + ", ".join(f"{name} = {d}put {n}" for d, n, name in signals))
    placement = cell.robot(program.robot)
    if placement.external_mechanisms:
        ctx.add("error", "not_expressible", f"URScript moves the arm alone: the external axes of "
                f"{', '.join(placement.external_mechanisms)} cannot be written (the poses would be taken where the "
                "axes stand at home); export to KUKA KRL, ABB RAPID or FANUC TP, or program the axes on their own "
                "controller")
    base = placement.base
    if base != base.identity() and any(
            getattr(t, "frame", None) is not None for ins in moves for t in program.resolved_targets(ins)):
        ctx.add("info", "controller_data", "the robot does not stand at the cell's origin: poses are written "
                "relative to features (pose_trans) in the robot's base frame, a cell frame as a feature of its "
                "name and the cell's world as the feature 'world'")
    ctx.grippers("switch the gripper with set_digital_out (or set the 'gripper' template); the payload is not "
                 "changed")
    return issues


@singledispatch
def _check(ins, i, ctx: CheckContext) -> None:
    pass


@_check.register(Ptp)
def _(ins, i, ctx) -> None:
    ctx.zone_percent(ins, i, "UR blends are radii", "r={} m")


@_check.register(Lin)
def _(ins, i, ctx) -> None:
    ctx.path_targets(ins, i, "pose", "the feature of its last point")
    ctx.orientation(ins, i, "movel always interpolates the orientation; orientation {orientation} is not "
                    "expressible")


@_check.register(Circ)
def _(ins, i, ctx) -> None:
    ctx.path_targets(ins, i, "pose", "the feature of its last point")
    ctx.circle_angle(ins, i, "movec")
    ctx.orientation(ins, i, "movec mode=0 interpolates the orientation from the start to the end pose (mode=1 "
                    "keeps it to the arc's tangent); orientation {orientation} is not expressible")


@_check.register(Spline)
def _(ins, i, ctx) -> None:
    ctx.path_targets(ins, i, "pose", "the feature of its last point")
    blend = float(ctx.options.settings["spline_blend"])
    ctx.add("info", "approximated", f"{ctx.where(i)}: URScript has no spline motion; it is written as movep "
            f"segments through its points (constant tool speed) blended with r={blend:g} m", i, once="spline")
    ctx.orientation(ins, i, "orientation {orientation} is not expressible with movep")


@_check.register(SetOutput)
def _(ins, i, ctx) -> None:
    _check_signal(ins.signal, "out", i, ctx)


@_check.register(WaitInput)
def _(ins, i, ctx) -> None:
    _check_signal(ins.signal, "in", i, ctx)
    if ins.timeout is not None:
        ctx.add("info", "timeout", f"{ctx.where(i)}: URScript has no wait with a timeout; it is written as a "
                "loop over sync() that counts get_steptime() and goes on after the timeout (as the simulation "
                "does), without an error", i, once="timeout")


def _check_signal(name: str, direction: str, i: int, ctx: CheckContext) -> None:
    try:
        number = ctx.cell.signal(name).number
    except KeyError:
        return
    if signal_functions(number, direction) is None:
        ctx.add("error", "not_expressible", f"{ctx.where(i)}: signal {name!r} has number {number}; a UR "
                f"controller has digital {direction}puts 0..7 (standard), 8..15 (configurable 0..7) and 16..17 "
                "(tool 0..1) in olp's numbering: renumber the signal in the cell", i)


def flag_warnings(program, solution) -> list[Issue]:
    """URScript has no configuration flags: movej gets the simulated joints, movel/movec/movep keep the
    configuration the robot is in (reported by configuration_changes)."""
    return []
