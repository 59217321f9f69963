"""Differences between two programs, with tolerances for what a file rounds.

Used by the round-trip tests and by the fidelity check: export -> import must give the same
program up to the decimals the controller file holds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from olp.program.program import Program
from olp.program.targets import CartesianTarget, JointTarget, PointRef


@dataclass(frozen=True)
class Tolerances:
    position: float = 2e-6  # m
    angle: float = 2e-5  # rad, orientations
    joint: float = 5e-6  # rad, joint targets
    hint: float = 2e-4  # rad, joints_hint (re-solved from a rounded pose)
    value: float = 1e-6  # relative, speeds, zones, times


def differences(
    expected: Program, actual: Program, tol: Tolerances = Tolerances(), *, names: bool = True,
    description: bool = True,
) -> list[str]:
    out: list[str] = []
    if names and expected.name != actual.name:
        out.append(f"program name {expected.name!r} != {actual.name!r}")
    if description and expected.description != actual.description:
        out.append(f"description {expected.description!r} != {actual.description!r}")
    if names and set(expected.points) != set(actual.points):
        out.append(f"points {sorted(expected.points)} != {sorted(actual.points)}")
    if len(expected.instructions) != len(actual.instructions):
        out.append(f"{len(expected.instructions)} instructions != {len(actual.instructions)}")
    for i, (a, b) in enumerate(zip(expected.instructions, actual.instructions)):
        where = f"instruction {i + 1} ({type(a).__name__})"
        if type(a) is not type(b):
            out.append(f"{where}: became {type(b).__name__}")
            continue
        for f in fields(a):
            if f.name == "source":
                continue
            va, vb = getattr(a, f.name), getattr(b, f.name)
            if f.name in ("target", "via"):
                out += [f"{where} {f.name}: {d}" for d in _target(expected, actual, va, vb, tol, names)]
            elif f.name == "targets":
                if len(va) != len(vb):
                    out.append(f"{where}: {len(va)} points != {len(vb)}")
                for k, (ta, tb) in enumerate(zip(va, vb)):
                    out += [f"{where} point {k + 1}: {d}" for d in _target(expected, actual, ta, tb, tol, names)]
            elif not _same_value(va, vb, tol.value):
                out.append(f"{where}: {f.name} {va!r} != {vb!r}")
    return out


def _same_value(a, b, rel: float) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=rel, abs_tol=rel * 1e-3)
    return a == b


def _target(pa: Program, pb: Program, a, b, tol: Tolerances, names: bool) -> list[str]:
    if names and isinstance(a, PointRef) != isinstance(b, PointRef):
        return [f"{_show(a)} != {_show(b)}"]
    if names and isinstance(a, PointRef) and a.name != b.name:
        return [f"point {a.name!r} != {b.name!r}"]
    return target_differences(pa.resolve(a), pb.resolve(b), tol)


def _show(t) -> str:
    return f"point {t.name!r}" if isinstance(t, PointRef) else f"inline {type(t).__name__}"


def target_differences(a, b, tol: Tolerances = Tolerances()) -> list[str]:
    if type(a) is not type(b):
        return [f"{type(a).__name__} became {type(b).__name__}"]
    if isinstance(a, JointTarget):
        if len(a.joints) != len(b.joints):
            return [f"{len(a.joints)} joints != {len(b.joints)}"]
        gap = max(abs(x - y) for x, y in zip(a.joints, b.joints))
        return [f"joints differ by {math.degrees(gap):.6f} deg"] if gap > tol.joint else []
    assert isinstance(a, CartesianTarget)
    out = []
    if a.frame != b.frame:
        out.append(f"frame {a.frame!r} != {b.frame!r}")
    dp, da = a.pose.distance(b.pose)
    if dp > tol.position or da > tol.angle:
        out.append(f"pose differs by {dp * 1000:.6f} mm, {math.degrees(da):.6f} deg")
    if a.branch is not None and a.branch != b.branch:
        out.append(f"branch {a.branch} != {b.branch}")
    if a.joints_hint is not None:
        if b.joints_hint is None:
            out.append("joints_hint lost")
        elif np.max(np.abs(np.subtract(a.joints_hint, b.joints_hint))) > tol.hint:
            gap = np.degrees(np.max(np.abs(np.subtract(a.joints_hint, b.joints_hint))))
            out.append(f"joints_hint differs by {gap:.4f} deg")
    return out
