"""RAPID data: writing tooldata, wobjdata, speeddata, zonedata, robtargets, jointtargets; and
reading any aggregate ([[1,2,3],[1,0,0,0]]) back into nested lists."""

from __future__ import annotations

import json
import re
from functools import lru_cache

from olp.geometry import Pose
from olp.post.numbers import fixed
from olp.postprocessors.abb_rapid.language import EXTERNAL, SPEED_REST

JOINT_DECIMALS = 4


def num(value: float, decimals: int = 3) -> str:
    return fixed(value, decimals)


def pose_data(pose: Pose) -> str:
    (x, y, z), q = pose.to_abb()
    return f"[[{num(x)},{num(y)},{num(z)}],[{','.join(num(v, 9) for v in q)}]]"


EXTERNAL_DECIMALS = 3  # eax_a..eax_f: mm for a linear axis, degrees for a rotary one


def extjoint(values=()) -> str:
    """[eax_a,...,eax_f]: the robot's additional axes (mm or deg), 9E+09 for the unused ones."""
    if not values:
        return EXTERNAL
    return "[" + ",".join([fixed(v, EXTERNAL_DECIMALS) for v in values] + ["9E+09"] * (6 - len(values))) + "]"


def robtarget(text: tuple[str, ...], cf: tuple[int, int, int, int], ext=()) -> str:
    x, y, z, q1, q2, q3, q4 = text
    return f"[[{x},{y},{z}],[{q1},{q2},{q3},{q4}],{_confdata(tuple(cf))},{extjoint(ext) if ext else EXTERNAL}]"


@lru_cache(maxsize=1024)  # a program writes the same few over and over
def _confdata(cf: tuple[int, ...]) -> str:
    return f"[{','.join(str(c) for c in cf)}]"


def jointtarget(degrees, ext=()) -> str:
    return f"[[{','.join(fixed(v, JOINT_DECIMALS) for v in degrees)}],{extjoint(ext)}]"


def tooldata(tcp: Pose, mass: float, cog_mm) -> str:
    cog = ",".join(num(v) for v in cog_mm)
    return f"[TRUE,{pose_data(tcp)},[{num(mass)},[{cog}],[1,0,0,0],0,0,0]]"


def wobjdata(uframe: Pose, ufmec: str = "") -> str:
    """A fixed work object (uframe in world), or one moved by mechanical unit `ufmec` (a
    positioner: ufprog FALSE, uframe in the unit's turning plate, coordinated with it)."""
    ufprog = "FALSE" if ufmec else "TRUE"
    return f'[FALSE,{ufprog},"{ufmec}",{pose_data(uframe)},[[0,0,0],[1,0,0,0]]]'


def speeddata(v_tcp: float) -> str:
    return "[" + ",".join([num(v_tcp)] + [num(v) for v in SPEED_REST]) + "]"


def zonedata(mm: float) -> str:
    """A zone like the predefined ones: orientation zone 1.5x the TCP zone, angles 0.15x."""
    values = (mm, 1.5 * mm, 1.5 * mm, 0.15 * mm, 1.5 * mm, 0.15 * mm)
    return "[FALSE," + ",".join(num(v) for v in values) + "]"


# -- reading ----------------------------------------------------------------------------------

_TOKEN = re.compile(r'\s*(?:(?P<str>"[^"]*")|(?P<punct>[\[\],])|(?P<atom>[^\s\[\],"]+))')


class AggregateError(ValueError):
    pass


MAX_NESTING = 8  # a robtarget nests 2 deep, a tooldata 3


def _depth(text: str) -> int:
    depth = deepest = 0
    for ch in text:
        if ch == "[":
            depth += 1
            deepest = max(deepest, depth)
        elif ch == "]":
            depth -= 1
    return deepest


def parse(text: str):
    """'[[1,2,3],[1,0,0,0]]' -> [[1.0, 2.0, 3.0], [1.0, 0.0, 0.0, 0.0]]; TRUE/FALSE bools, strings
    without quotes, other words as text."""
    if _depth(text) > MAX_NESTING:
        raise AggregateError(f"brackets nested more than {MAX_NESTING} deep")
    try:  # numbers only: RAPID's aggregate syntax is JSON's, and json is fast
        return json.loads(text)
    except ValueError:
        pass
    tokens = [m for m in _TOKEN.finditer(text) if m.group().strip()]
    if not tokens:
        raise AggregateError("empty value")
    value, end = _value(tokens, 0)
    if end != len(tokens):
        raise AggregateError(f"unexpected {tokens[end].group().strip()!r}")
    return value


def _value(tokens, i):
    if i >= len(tokens):
        raise AggregateError("the value ends too early")
    token = tokens[i]
    if token.group("punct") == "[":
        items, i = [], i + 1
        while i < len(tokens) and tokens[i].group("punct") != "]":
            item, i = _value(tokens, i)
            items.append(item)
            if i < len(tokens) and tokens[i].group("punct") == ",":
                i += 1
        if i >= len(tokens):
            raise AggregateError("a '[' is not closed")
        return items, i + 1
    if token.group("str") is not None:
        return token.group("str")[1:-1], i + 1
    atom = token.group("atom")
    if atom is None:
        raise AggregateError(f"unexpected {token.group().strip()!r}")
    if atom.upper() in ("TRUE", "FALSE"):
        return atom.upper() == "TRUE", i + 1
    try:
        return float(atom), i + 1
    except ValueError:
        return atom, i + 1
