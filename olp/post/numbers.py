"""Numbers as controller files hold them: fixed-point, '.' as decimal mark, never NaN or inf.

Python's format() ignores the locale, so a German Windows gives the same text as Linux. A value
that is not finite is a bug upstream: writing it would make the controller refuse the file (or,
worse, read a 0), so it raises at once.
"""

from __future__ import annotations

import math
from functools import lru_cache
from operator import itemgetter

import numpy as np


class NonFiniteNumber(ValueError):
    """A NaN or infinite value was about to be written to a controller file."""


def fixed(value: float, decimals: int, min_decimals: int = 0) -> str:
    """`value` with at most `decimals` decimals, trailing zeros dropped down to `min_decimals`.

    fixed(500, 3, 1) -> '500.0', fixed(0.15, 5) -> '0.15', fixed(-0.0001, 3) -> '0'.
    Kept per value: a program writes the same speeds and zones over and over (equal values give
    equal text; -0.0 and 0.0 both give '0')."""
    return _fixed(value, decimals, min_decimals)


@lru_cache(maxsize=4096)
def _fixed(value: float, decimals: int, min_decimals: int) -> str:
    if value != value or value in (math.inf, -math.inf):
        raise NonFiniteNumber(f"{value!r} cannot be written to a controller file")
    text = f"{value:.{decimals}f}"
    if decimals > min_decimals:
        text = text.rstrip("0")
        shown = len(text) - text.index(".") - 1
        if shown < min_decimals:
            text += "0" * (min_decimals - shown)
        elif shown == 0:
            text = text[:-1]
    if text[0] == "-" and not text.strip("-0."):
        text = text[1:]  # -0.000 is 0
    return text


def significant(value: float, digits: int = 6) -> str:
    """KUKA pendant style: `digits` significant digits with trailing zeros (100.000, 2.00000).

    Tiny values fall back to fixed-point: KRL data lists never hold exponents here. Kept per
    value, as fixed() (equal values give equal text)."""
    return _significant(value, digits)


@lru_cache(maxsize=4096)
def _significant(value: float, digits: int) -> str:
    if value != value or value in (math.inf, -math.inf):
        raise NonFiniteNumber(f"{value!r} cannot be written to a controller file")
    if value == 0:
        return "0.0"
    if abs(value) < 10.0 ** -(digits - 2) or abs(value) >= 10.0**digits:
        return fixed(value, digits, 1)
    text = f"{value:#.{digits}g}"
    return text[1:] if text[0] == "-" and not text.strip("-0.") else text


def integer(value: float) -> str:
    if value != value or value in (math.inf, -math.inf):
        raise NonFiniteNumber(f"{value!r} cannot be written to a controller file")
    return str(int(round(value)))


def fixed_rows(values, decimals, min_decimals) -> list[tuple[str, ...]]:
    """fixed() for every row of an (N, m) array, column j with decimals[j] / min_decimals[j]."""
    return fixed_rows_read(values, decimals, min_decimals)[0]


def fixed_rows_read(values, decimals, min_decimals) -> tuple[list[tuple[str, ...]], np.ndarray]:
    """fixed_rows() and the numbers a reader gets back from those texts (float of each), (N, m).

    Each value's decimal digits are found as an integer k = round(value * 10^d), exact unless the
    product lies within 1e-6 of a half (those few go through fixed() one by one): the text is then
    the value written with d minus k's trailing zeros decimals (the same digits: rounding to fewer
    places cannot move a value already that close to a multiple of them), all values of one
    precision in one %-format call, and the number read back is k / 10^d (a correctly rounded
    division, as float() of the text is)."""
    values = np.asarray(values, dtype=float)
    if values.size and not np.all(np.isfinite(values)):
        raise NonFiniteNumber(f"{values[~np.isfinite(values)][0]!r} cannot be written to a controller file")
    if not len(values) or values.ndim != 2 or not values.shape[1]:
        return [()] * len(values), np.zeros(values.shape)
    n, width = values.shape
    places = np.broadcast_to(np.asarray(decimals, dtype=np.int64), values.shape)
    least = np.broadcast_to(np.minimum(np.asarray(min_decimals, dtype=np.int64), places[0]), values.shape)
    scale = 10.0 ** places
    scaled = values * scale
    k = np.rint(scaled)
    exact = (np.abs(scaled - k) < 0.5 - 1e-6) & (np.abs(scaled) < 1e9)
    digits = np.abs(np.where(exact, k, 0.0)).astype(np.int64)
    shown = places.copy()  # decimals written: d less the trailing zeros, down to the minimum
    for _ in range(int(np.max(places - least, initial=0))):
        drop = (digits % 10 == 0) & (shown > least)
        shown -= drop
        digits = np.where(drop, digits // 10, digits)
    zero = exact & (k == 0)
    shown[zero] = least[zero]  # 0 with the least decimals, and never '-0'
    written = np.where(zero, 0.0, values).ravel()
    numbers = (k / scale + 0.0).ravel()  # + 0.0: -0.0 reads back as 0.0, as the text '0' does
    group = np.where(exact, shown, -1).ravel()  # -1: near a half, through fixed()
    order = np.argsort(group, kind="stable")
    ends = np.append(np.flatnonzero(np.diff(group[order])) + 1, len(order)).tolist()
    pieces: list[str] = []
    start = 0
    for end in ends:
        where = order[start:end]
        d = int(group[where[0]])
        if d >= 0:
            pieces += ((f"%.{d}f\n" * len(where)) % tuple(written[where].tolist())).split("\n")[:-1]
        else:
            for r in where.tolist():
                row, column = divmod(r, width)
                pieces.append(fixed(float(values[row, column]), int(places[row, column]), int(min_decimals[column])))
                numbers[r] = float(pieces[-1])
        start = end
    back = np.empty_like(order)
    back[order] = np.arange(len(order))
    flat = itemgetter(*back.tolist())(pieces) if len(pieces) > 1 else tuple(pieces)
    return list(zip(*[iter(flat)] * width)), numbers.reshape(n, width)
