"""Chaining edges into polylines: a small graph walk, so no graph library is needed.

Nodes are integers (mesh vertex ids, or ids given to section end points). A chain runs through
nodes where exactly two of the chosen edges meet and stops at ends and junctions; a chain that
comes back to its start is closed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Chain:
    """`nodes` in path order (a closed chain repeats its first node at the end); `edges` are the
    indices of the input edges between them, one fewer than nodes."""

    nodes: tuple[int, ...]
    edges: tuple[int, ...]
    closed: bool


def adjacency(edges: np.ndarray) -> dict[int, list[int]]:
    """node -> indices of the edges that touch it."""
    touching: dict[int, list[int]] = {}
    for k, (a, b) in enumerate(np.asarray(edges, dtype=int).reshape(-1, 2)):
        touching.setdefault(int(a), []).append(k)
        touching.setdefault(int(b), []).append(k)
    return touching


def other_end(edges: np.ndarray, edge: int, node: int) -> int:
    a, b = int(edges[edge][0]), int(edges[edge][1])
    return b if a == node else a


def chain_edges(edges) -> list[Chain]:
    """Every maximal chain of the edges (E, 2); each edge ends up in exactly one chain."""
    edges = np.asarray(edges, dtype=int).reshape(-1, 2)
    touching = adjacency(edges)
    used = np.zeros(len(edges), dtype=bool)
    chains: list[Chain] = []
    # open chains first: start at every end or junction
    for node, incident in touching.items():
        if len(incident) == 2:
            continue
        for edge in incident:
            if not used[edge]:
                chains.append(_walk(edges, touching, used, node, edge))
    # what is left are closed loops through nodes of degree two
    for edge in range(len(edges)):
        if not used[edge]:
            chains.append(_walk(edges, touching, used, int(edges[edge][0]), edge))
    return chains


def _walk(edges, touching, used, start: int, edge: int) -> Chain:
    nodes, path = [start], []
    node = start
    while True:
        used[edge] = True
        path.append(edge)
        node = other_end(edges, edge, node)
        nodes.append(node)
        if node == start or len(touching[node]) != 2:
            break
        nxt = [e for e in touching[node] if e != edge]
        if not nxt or used[nxt[0]]:
            break
        edge = nxt[0]
    return Chain(tuple(nodes), tuple(path), closed=nodes[0] == nodes[-1] and len(path) > 1)


def weld_points(points: np.ndarray, tolerance: float) -> np.ndarray:
    """Node ids for points (M, 3): points within `tolerance` of each other get the same id
    (section segments meet in end points that differ by rounding)."""
    from scipy.spatial import cKDTree

    points = np.asarray(points, dtype=float).reshape(-1, 3)
    parent = np.arange(len(points))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in cKDTree(points).query_pairs(tolerance):
        ra, rb = root(a), root(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    roots = np.array([root(i) for i in range(len(points))], dtype=int)
    _, ids = np.unique(roots, return_inverse=True)
    return ids.ravel()
