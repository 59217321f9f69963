"""An independent, slow reference: every checked pair at very finely spaced states."""

from __future__ import annotations

import numpy as np


def brute_force_contacts(world, path, step: float, depth: float = 1e-4, allowed=frozenset()):
    """{(body/link a, body/link b): (first time, last time)} of contacts deeper than `depth`,
    looking at states `step` s apart (joints linear between samples)."""
    found: dict = {}
    for time in np.arange(path.t[0], path.t[-1] + 0.5 * step, step):
        world.set_joints(path.at(min(time, path.t[-1])))
        for prox in world.closest(0.0, allowed):
            if prox.distance < -depth:
                key = (prox.pair.a.label, prox.pair.b.label)
                first, _ = found.get(key, (time, time))
                found[key] = (first, time)
    return found
