"""URScript values: writing poses, joint lists and numbers; reading expressions back into a small
tree (numbers, names, True/False, strings, p[...] poses, [...] lists, calls with keyword arguments).
Anything else (operators, indexing) is an `ExpressionError`: the reader says it is not imported."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from olp.geometry import Pose
from olp.post.numbers import fixed, fixed_rows
from olp.postprocessors.ur_script.language import CODEC

NUM_DECIMALS = 9  # speeds, times, radii: 1e-9 keeps a 0.001 fraction of pi rad/s to 1e-6 relative


def num(value: float, decimals: int = NUM_DECIMALS) -> str:
    return fixed(value, decimals)


def joints(q, decimals: int = 6) -> str:
    return "[" + ", ".join(fixed(float(v), decimals) for v in q) + "]"


def joints_rows(rows, decimals: int = 6) -> list[str]:
    """joints() of each row of an (N, dof) array, all numbers formatted at once (fixed_rows)."""
    rows = np.asarray(rows, dtype=float)
    if not len(rows):
        return []
    width = rows.shape[1]
    return ["[" + ", ".join(text) + "]" for text in fixed_rows(rows, (decimals,) * width, (0,) * width)]


def pose_text(text: tuple[str, ...]) -> str:
    return "p[" + ", ".join(text) + "]"


def pose_of(pose: Pose | None) -> str:
    """p[...] of a pose as the codec writes it (None: the zero pose)."""
    if pose is None:
        return "p[0, 0, 0, 0, 0, 0]"
    values = CODEC.encode(np.array([pose.position]), np.array([pose.quaternion]))
    return pose_text(fixed_rows(values, CODEC.decimals, CODEC.min_decimals)[0])


# -- reading ----------------------------------------------------------------------------------

class ExpressionError(ValueError):
    pass


@dataclass(frozen=True)
class Node:
    kind: str  # num, name, bool, str, pose, list, call
    value: object = None  # float, name, bool, text; the call's function name
    items: tuple = ()  # pose/list items; call's positional arguments
    keywords: tuple = ()  # call's (name, Node)
    text: str = ""  # the number as written


_TOKEN = re.compile(r"""\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)
                        |(?P<str>"[^"]*"|'[^']*')|(?P<punct>[\[\](),=\-+])|(?P<other>\S))""", re.X)
MAX_DEPTH = 16
MAX_ITEMS = 64


def parse(text: str) -> Node:
    tokens = []
    for m in _TOKEN.finditer(text):
        if m.lastgroup is None:
            continue
        if m.lastgroup == "other":
            raise ExpressionError(f"an expression ({m.group('other')!r} is not read)")
        tokens.append((m.lastgroup, m.group(m.lastgroup)))
    if not tokens:
        raise ExpressionError("no value")
    node, end = _value(tokens, 0, 0)
    if end != len(tokens):
        raise ExpressionError(f"an expression ({tokens[end][1]!r} after the value is not read)")
    return node


def _value(tokens, i: int, depth: int):
    if depth > MAX_DEPTH:
        raise ExpressionError(f"values nested more than {MAX_DEPTH} deep")
    if i >= len(tokens):
        raise ExpressionError("the value ends too early")
    kind, text = tokens[i]
    if kind == "punct" and text in "-+":
        if i + 1 < len(tokens) and tokens[i + 1][0] == "num":
            number = tokens[i + 1][1]
            return Node("num", float(text + number), text=(text + number).lstrip("+")), i + 2
        raise ExpressionError("an expression (a sign before something that is not a number)")
    if kind == "num":
        return Node("num", float(text), text=text), i + 1
    if kind == "str":
        return Node("str", text[1:-1]), i + 1
    if kind == "name":
        if text in ("True", "False"):
            return Node("bool", text == "True"), i + 1
        if text == "p" and i + 1 < len(tokens) and tokens[i + 1] == ("punct", "["):
            items, j = _sequence(tokens, i + 2, "]", depth)
            return Node("pose", items=tuple(items)), j
        if i + 1 < len(tokens) and tokens[i + 1] == ("punct", "("):
            items, j = _sequence(tokens, i + 2, ")", depth, keywords=True)
            args = tuple(x for x in items if not isinstance(x, tuple))
            kws = tuple(x for x in items if isinstance(x, tuple))
            return Node("call", text, items=args, keywords=kws), j
        return Node("name", text), i + 1
    if (kind, text) == ("punct", "["):
        items, j = _sequence(tokens, i + 1, "]", depth)
        return Node("list", items=tuple(items)), j
    raise ExpressionError(f"an expression ({text!r} is not read)")


def _sequence(tokens, i: int, close: str, depth: int, keywords: bool = False):
    items: list = []
    if i < len(tokens) and tokens[i] == ("punct", close):
        return items, i + 1
    while True:
        if len(items) >= MAX_ITEMS:
            raise ExpressionError(f"more than {MAX_ITEMS} values in one bracket")
        if keywords and i + 1 < len(tokens) and tokens[i][0] == "name" and tokens[i + 1] == ("punct", "="):
            name = tokens[i][1]
            node, i = _value(tokens, i + 2, depth + 1)
            items.append((name, node))
        else:
            node, i = _value(tokens, i, depth + 1)
            items.append(node)
        if i >= len(tokens):
            raise ExpressionError(f"a bracket is not closed (no {close!r})")
        kind, text = tokens[i]
        if (kind, text) == ("punct", close):
            return items, i + 1
        if (kind, text) != ("punct", ","):
            raise ExpressionError(f"an expression ({text!r} where ',' or {close!r} belongs)")
        i += 1
