"""Built Worlds kept between checks, so that checking again does not build PyBullet bodies again.

The GUI re-checks after every edit, test suites and CI loops check many programs of one cell: a
World of the same cell, robot and tools is taken from here when one was built before. The key is
the cell's content (an edited cell is another key) with its folder, the robot, the tools, and the
modification time and size of every file the World reads (meshes of tools, parts and fixtures;
the URDFs and meshes of the robots): a changed file means a new World. A World is lent to one
check at a time (taken out while in use), and comes back reset: parts where the cell puts them,
none gripped.
"""

from __future__ import annotations

import os
import threading
from collections import OrderedDict
from contextlib import contextmanager

MAX_WORLDS = 4  # kept worlds (each holds a PyBullet client); the least recently used is closed

_WORLDS: OrderedDict = OrderedDict()  # key -> World
_LOCK = threading.Lock()


@contextmanager
def world_for(cell, robot: str | None = None, tools=None, *, loaded=None):
    """A World of `cell` (as `World(cell, robot, tools)`), built or kept from before. `loaded`:
    robot model name -> its Robot, as the caller has just loaded it (not looked up again)."""
    from olp.sim.world import World

    key = _key(cell, robot, tools, loaded or {})
    with _LOCK:
        world = _WORLDS.pop(key, None)
    if world is None or world.client is None:
        world = World(cell, robot, tools=tools)
    else:
        world.reset()
    try:
        yield world
    except BaseException:
        world.close()  # it may be half way through anything: not worth keeping
        raise
    with _LOCK:
        _WORLDS[key] = world
        while len(_WORLDS) > MAX_WORLDS:
            _, old = _WORLDS.popitem(last=False)
            old.close()


def clear() -> None:
    """Close every kept World."""
    with _LOCK:
        worlds = list(_WORLDS.values())
        _WORLDS.clear()
    for world in worlds:
        world.close()


def _key(cell, robot, tools, loaded: dict) -> tuple:
    from olp.robot.library import load_robot

    files = []
    for item in (*cell.tools, *cell.parts):
        if item.shape is not None and hasattr(item.shape, "file"):
            files.append(cell.mesh_path(item.shape))
    for placement in cell.robots:
        model = loaded.get(placement.model)
        urdf = (model if model is not None else load_robot(placement.model)).urdf
        files.append(urdf.path)
        files += [g.filename for link in urdf.links.values() for g in link.collisions if g.kind == "mesh"]
    return (cell, str(cell.folder), cell.robot(robot).name, None if tools is None else tuple(tools),
            tuple(_stamp(f) for f in files))


def _stamp(path) -> tuple:
    try:
        stat = os.stat(path)
    except OSError:
        return (str(path), None, None)
    return (str(path), stat.st_mtime_ns, stat.st_size)
