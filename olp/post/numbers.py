"""Numbers as controller files hold them: fixed-point, '.' as decimal mark, never NaN or inf.

Python's format() ignores the locale, so a German Windows gives the same text as Linux. A value
that is not finite is a bug upstream: writing it would make the controller refuse the file (or,
worse, read a 0), so it raises at once.
"""

from __future__ import annotations

import math
from functools import lru_cache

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
    k's digits less its trailing zeros (down to the minimum decimals) with the point placed (the
    digits fixed() writes: rounding to fewer places cannot move a value already that close to a
    multiple of them), all values laid out as characters at once (`_digit_texts`), and the number
    read back is k / 10^d (a correctly rounded division, as float() of the text is)."""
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
    # (k < 1e9 with at most 9 decimals: the digits' layout stays within int64)
    exact = (np.abs(scaled - k) < 0.5 - 1e-6) & (np.abs(scaled) < 1e9) & (places <= 9)
    digits = np.abs(np.where(exact, k, 0.0)).astype(np.int64)
    # decimals written: d less the trailing zeros, down to the minimum (k divisible by 10^j is
    # divisible by every lower power: the zeros are the count of such j up to d - the minimum)
    room = places - least
    zeros = np.zeros(values.shape, dtype=np.int64)
    for j in range(1, int(np.max(room, initial=0)) + 1):
        zeros += (digits % _POWERS[j] == 0) & (room >= j)
    shown = places - zeros
    digits //= _POWERS[zeros]
    zero = digits == 0
    shown[zero] = least[zero]  # 0 with the least decimals, and never '-0'
    shown[~exact] = 0  # (written by fixed())
    numbers = (k / scale + 0.0).ravel()  # + 0.0: -0.0 reads back as 0.0, as the text '0' does
    texts = _digit_texts(digits.ravel(), shown.ravel(), (exact & (k < 0)).ravel())
    for r in np.flatnonzero(~exact.ravel()).tolist():  # near a half, or large: through fixed()
        row, column = divmod(r, width)
        texts[r] = fixed(float(values[row, column]), int(places[row, column]), int(min_decimals[column]))
        numbers[r] = float(texts[r])
    return list(zip(*[iter(texts)] * width)), numbers.reshape(n, width)


_POWERS = 10 ** np.arange(19, dtype=np.int64)


def _digit_texts(digits: np.ndarray, shown: np.ndarray, negative: np.ndarray) -> list[str]:
    """The texts of M numbers given as their digits (int64 >= 0), the decimals `shown` (the point
    that many places from the right, '0.' in front where the digits are fewer) and a sign: laid
    out in one character grid with the points in one column, a column of all numbers at a time,
    and split at the spaces around them."""
    m = len(digits)
    places = int(shown.max(initial=0))
    whole, fraction = np.divmod(digits * _POWERS[places - shown], _POWERS[places])  # all with `places` decimals
    count = np.maximum(np.searchsorted(_POWERS, whole, side="right"), 1)  # digits before the point ('0': 1)
    left = int(count.max(initial=1))
    grid = np.empty((m, left + places + 3), dtype=np.uint8)  # sign and digits, point, decimals, a space
    grid[:, -1] = ord(" ")
    for i in range(places, 0, -1):  # the i-th decimal, the last first
        fraction, digit = np.divmod(fraction, 10)
        grid[:, left + 1 + i] = np.where(i <= shown, digit + ord("0"), ord(" "))
    grid[:, left + 1] = np.where(shown > 0, ord("."), ord(" "))
    minus = np.where(negative, ord("-"), ord(" "))
    for j in range(left):  # the j-th digit left of the point, or the sign just before the first
        whole, digit = np.divmod(whole, 10)
        grid[:, left - j] = np.where(j < count, digit + ord("0"), np.where(j == count, minus, ord(" ")))
    grid[:, 0] = np.where(count == left, minus, ord(" "))
    return grid.tobytes().decode("ascii").split()
