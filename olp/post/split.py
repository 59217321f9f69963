"""Cutting a long program into parts a controller can load, each called from a main routine.

A part holds at most `max_moves` moves. Where possible a cut goes after an exact-stop move
(zone None) in the last quarter of the part, so no approximated corner is split between two
routines and a part ends where the robot stands still anyway.
"""

from __future__ import annotations

from olp.program.instructions import MOVES


def split_points(instructions, max_moves: int) -> list[range]:
    """Ranges of instruction indices, one per part; a single range when no split is needed."""
    n = len(instructions)
    if max_moves < 1:
        raise ValueError(f"max_moves must be at least 1, not {max_moves}")
    parts: list[range] = []
    start, moves, last_stop = 0, 0, None
    for i, ins in enumerate(instructions):
        if not isinstance(ins, MOVES):
            continue
        if moves == max_moves:
            cut = last_stop if last_stop is not None else i
            parts.append(range(start, cut))
            start = cut
            moves = sum(isinstance(x, MOVES) for x in instructions[start:i])
            last_stop = None
        moves += 1
        if getattr(ins, "zone", None) is None and getattr(ins, "zone_fraction", None) is None:
            if moves >= max_moves - max_moves // 4:
                last_stop = i + 1
    if start < n or not parts:
        parts.append(range(start, n))
    return parts
