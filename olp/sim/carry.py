"""Parts carried by the gripper: the phases of a path between gripper events, and what a part may
rest on while it is picked up or set down.

A part touches what it is picked from (while the first move after the grip lifts it off) and
what it is placed on (during the last move before the release). Those pairs may touch, but not
penetrate deeper than `rest_depth`; everything else the carried part meets is a collision.
"""

from __future__ import annotations

from olp.program.instructions import MOVES
from olp.sim.path import JointPath
from olp.sim.sweep import MEMO_SIZE, Phase
from olp.sim.world import World

REST_GAP = 0.001  # m: a part this close above a surface rests on it


def carry_phases(world: World, path: JointPath, program, rest_depth: float) -> list[Phase]:
    """Contiguous phases from the path's start to its end; the world is left reset. Kept on the
    World for what they depend on (the path's samples, events and segments, which instructions
    are moves, `rest_depth`): a warm check of the same path reads them."""
    key = ("carry", path.digest(), path.events, path.segments,
           tuple(isinstance(ins, MOVES) for ins in program.instructions), rest_depth)
    kept = world.memo.get(key)
    if kept is None:
        if len(world.memo) > MEMO_SIZE:
            world.memo.clear()
        kept = world.memo[key] = tuple(_phases(world, path, program, rest_depth))  # (leaves it reset)
    else:
        world.reset()
    return list(kept)


def _phases(world: World, path: JointPath, program, rest_depth: float) -> list[Phase]:
    t_start, t_end = float(path.t[0]), float(path.t[-1])
    windows = []  # (t0, t1, {part, support})
    moved: dict[int, list[str]] = {}  # event number -> the parts it grips or releases
    world.reset()
    for number, event in enumerate(path.events):
        world.set_joints(path.at(event.time))
        parts = [event.part] if event.part else list(world.gripped) if event.action == "open" else []
        moved[number] = []
        for part in parts:
            if event.action == "close":
                world.grip(part)
                window = (event.time, _end_of_next_move(path, program, event.instruction, t_end))
            elif part in world.gripped:
                window = (_start_of_previous_move(path, program, event.instruction, t_start), event.time)
            else:
                continue
            moved[number].append(part)
            windows += [(*window, frozenset((part, body))) for body in _resting_on(world, part, rest_depth)]
            if event.action == "open":
                world.release(part)
    world.reset()
    cuts = sorted({t_start, t_end, *(e.time for e in path.events), *(w[0] for w in windows),
                   *(w[1] for w in windows)})
    cuts = [c for c in cuts if t_start <= c <= t_end]
    phases = []
    for t0, t1 in zip(cuts, cuts[1:]):
        now = [n for n, e in enumerate(path.events) if e.time == t0]
        middle = 0.5 * (t0 + t1)
        phases.append(Phase(
            t0, t1,
            grip=tuple(p for n in now if path.events[n].action == "close" for p in moved[n]),
            release=tuple(p for n in now if path.events[n].action == "open" for p in moved[n]),
            resting=frozenset(w[2] for w in windows if w[0] <= middle <= w[1]),
        ))
    return phases or [Phase(t_start, t_end)]  # events at the very end change nothing that moves


def _resting_on(world: World, part: str, rest_depth: float) -> list[str]:
    """Fixtures and parts the (gripped) part touches now, not deeper than rest_depth."""
    out = []
    for pair in world.pairs():
        if pair.a.body == part and pair.b.kind in ("fixture", "part"):
            near = world.closest_points(pair, REST_GAP)
            if near is not None and -rest_depth <= near.distance <= REST_GAP:
                out.append(pair.b.body)
    return out


def _end_of_next_move(path: JointPath, program, index: int, default: float) -> float:
    for i in range(index + 1, len(program.instructions)):
        span = path.span(i)
        if isinstance(program.instructions[i], MOVES) and span is not None:
            return span[1]
    return default


def _start_of_previous_move(path: JointPath, program, index: int, default: float) -> float:
    for i in range(index - 1, -1, -1):
        span = path.span(i)
        if isinstance(program.instructions[i], MOVES) and span is not None:
            return span[0]
    return default
