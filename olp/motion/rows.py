"""Reductions over the short rows of 2-D arrays (a sample's joints, a TCP position), column by column.

numpy reduces over a short last axis row by row, slowly; over a column of rows it runs at full
speed. Maxima and minima come out the same whatever the order (NaN included). For sums, numpy
adds a row of fewer than 8 numbers in order (its pairwise summation starts at 8), so adding the
columns in order gives its numbers too: `row_norms` is np.linalg.norm(x, axis=1) to the bit.
"""

from __future__ import annotations

import numpy as np


def row_norms(x: np.ndarray) -> np.ndarray:
    """np.linalg.norm(x, axis=1) of a 2-D x."""
    if x.shape[1] >= 8:
        return np.linalg.norm(x, axis=1)
    sq = x * x
    total = sq[:, 0]
    for j in range(1, x.shape[1]):
        total = total + sq[:, j]
    return np.sqrt(total)


def row_max(x: np.ndarray) -> np.ndarray:
    """x.max(axis=1) of a 2-D x."""
    out = x[:, 0]
    for j in range(1, x.shape[1]):
        out = np.maximum(out, x[:, j])
    return out


def row_min(x: np.ndarray) -> np.ndarray:
    """x.min(axis=1) of a 2-D x."""
    out = x[:, 0]
    for j in range(1, x.shape[1]):
        out = np.minimum(out, x[:, j])
    return out
