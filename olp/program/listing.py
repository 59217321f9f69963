"""A program as a pendant lists it: one numbered line per instruction, in mm, deg and percent.

    3  LIN P2  v=250 mm/s  zone=5 mm  tool=torch  base=table
"""

from __future__ import annotations

import math

from olp.cell.xmlfile import fmt
from olp.program.instructions import (
    Circ,
    Comment,
    Gripper,
    Instruction,
    Lin,
    Ptp,
    SetOutput,
    Spline,
    Wait,
    WaitInput,
    keyword,
    targets_of,
)
from olp.program.program import Program
from olp.program.targets import CartesianTarget, JointTarget, PointRef, Target, TargetLike


def listing(program: Program) -> list[str]:
    """Numbered lines (from 1), right-aligned numbers."""
    width = len(str(len(program.instructions)))
    return [
        f"{i:>{width + 2}}  {instruction_text(program, ins)}"
        for i, ins in enumerate(program.instructions, 1)
    ]


def instruction_text(program: Program, ins: Instruction) -> str:
    word = keyword(ins)
    if isinstance(ins, Comment):
        return f"; {ins.text}"
    if isinstance(ins, Wait):
        return f"WAIT {fmt(ins.seconds)} s"
    if isinstance(ins, SetOutput):
        return f"OUT {ins.signal} = {_bool(ins.value)}"
    if isinstance(ins, WaitInput):
        timeout = "" if ins.timeout is None else f"  timeout={fmt(ins.timeout)} s"
        return f"WAIT FOR {ins.signal} = {_bool(ins.value)}{timeout}"
    if isinstance(ins, Gripper):
        part = "" if ins.part is None else f"  part={ins.part}"
        return f"GRIPPER {ins.action.upper()}  tool={ins.tool}{part}"
    names = " ".join(_target_name(t) for t in targets_of(ins))
    fields = [f"{word} {names}"]
    if isinstance(ins, Ptp):
        fields.append(f"v={fmt(ins.speed * 100)} %")
    else:
        fields.append(f"v={fmt(ins.speed * 1000)} mm/s")
    if isinstance(ins, Circ) and ins.angle is not None:
        fields.append(f"CA={fmt(math.degrees(ins.angle))} deg")
    fields.append(f"zone={_zone(ins)}")
    fields.append(f"tool={ins.tool}")
    frames = sorted({t.frame for t in program.resolved_targets(ins) if isinstance(t, CartesianTarget)})
    if frames:
        fields.append(f"base={','.join(frames)}")
    if isinstance(ins, (Lin, Circ, Spline)) and ins.orientation != "slerp":
        fields.append(f"ori={ins.orientation}")
    return "  ".join(fields)


def _target_name(target: TargetLike) -> str:
    if isinstance(target, PointRef):
        return target.name
    return target_text(target)


def target_text(target: Target) -> str:
    """Inline target: {A1 0, A2 -90, ...} (deg) or {X .., Y .., Z .., A .., B .., C ..} (mm, deg)."""
    if isinstance(target, JointTarget):
        return "{" + ", ".join(f"A{i} {fmt(round(d, 3))}" for i, d in enumerate(target.degrees, 1)) + "}"
    values = target.pose.to_kuka_abc()
    return "{" + ", ".join(f"{n} {fmt(round(v, 3))}" for n, v in zip("XYZABC", values)) + "}"


def _zone(ins) -> str:
    if isinstance(ins, Ptp) and ins.zone_fraction is not None:
        return f"{fmt(ins.zone_fraction * 100)} %"
    return "fine" if ins.zone is None else f"{fmt(ins.zone * 1000)} mm"


def _bool(value: bool) -> str:
    return "TRUE" if value else "FALSE"
