"""Shortest paths over (cell, heading) states with AI2-THOR's primitive moves.

A state is (a, b, h): array indices of a cell and a heading index h
(rotation / 90: 0 faces +z, 1 faces +x, 2 faces -z, 3 faces -x). MoveAhead
goes one cell the way the agent faces, RotateRight turns h + 1, RotateLeft
h - 1; every action costs one primitive step.

`astar` finds one path (the Navigator); `step_distances` gives, with one
vectorised breadth-first sweep, the distances from many start states to every
state at once (the Planner's distance table, the Explorer's costs).
"""

from __future__ import annotations

import heapq

import numpy as np

HEADINGS = 4
#: array-index step of MoveAhead for each heading
AHEAD: tuple[tuple[int, int], ...] = ((0, 1), (1, 0), (0, -1), (-1, 0))
UNREACHABLE = np.iinfo(np.int32).max

State = tuple[int, int, int]


def heading_of(rotation: int) -> int:
    return (round(rotation / 90)) % HEADINGS


def _turns(h: int, goal_h: int) -> int:
    d = (goal_h - h) % HEADINGS
    return min(d, HEADINGS - d)


def astar(traversable: np.ndarray, start: State, goal: State) -> list[str] | None:
    """The shortest action sequence from `start` to `goal`, or None when there is none.

    The goal must be a traversable cell; the start need not be (the agent stands
    there, whatever the map says). The heuristic (cells apart, plus the
    turns still needed once there) never overestimates, so the path is shortest.
    """
    shape = traversable.shape
    for name, (a, b, _) in (("start", start), ("goal", goal)):
        if not (0 <= a < shape[0] and 0 <= b < shape[1]):
            raise ValueError(f"{name} cell {(a, b)} is outside the map {shape}")
    if not traversable[goal[0], goal[1]]:
        return None

    def heuristic(state: State) -> int:
        da, db = abs(goal[0] - state[0]), abs(goal[1] - state[1])
        return da + db + (_turns(state[2], goal[2]) if da == db == 0 else 0)

    best = {start: 0}
    parent: dict[State, tuple[State, str]] = {}
    queue = [(heuristic(start), 0, start)]
    while queue:
        _, cost, state = heapq.heappop(queue)
        if state == goal:
            actions = []
            while state != start:
                state, action = parent[state]
                actions.append(action)
            return actions[::-1]
        if cost > best[state]:
            continue
        a, b, h = state
        da, db = AHEAD[h]
        successors = [((a, b, (h + 1) % HEADINGS), "RotateRight"), ((a, b, (h - 1) % HEADINGS), "RotateLeft")]
        if 0 <= a + da < shape[0] and 0 <= b + db < shape[1] and traversable[a + da, b + db]:
            successors.append(((a + da, b + db, h), "MoveAhead"))
        for nxt, action in successors:
            if cost + 1 < best.get(nxt, UNREACHABLE):
                best[nxt] = cost + 1
                parent[nxt] = (state, action)
                heapq.heappush(queue, (cost + 1 + heuristic(nxt), cost + 1, nxt))
    return None


def shift_cells(array: np.ndarray, da: int, db: int) -> np.ndarray:
    """`array` moved by (da, db) cells along its last two spatial axes, zero-filled."""
    out = np.zeros_like(array)
    nx, nz = array.shape[-2:]
    src_a = slice(max(-da, 0), nx - max(da, 0))
    dst_a = slice(max(da, 0), nx - max(-da, 0))
    src_b = slice(max(-db, 0), nz - max(db, 0))
    dst_b = slice(max(db, 0), nz - max(-db, 0))
    out[..., dst_a, dst_b] = array[..., src_a, src_b]
    return out


def step_distances(traversable: np.ndarray, starts: list[State]) -> np.ndarray:
    """(len(starts), HEADINGS, nx, nz) int32 primitive-step distances from each start
    to every state; UNREACHABLE where there is no path. Like `astar`, paths may leave
    a start on a blocked cell but never enter one."""
    traversable = np.asarray(traversable, dtype=bool)
    n = len(starts)
    dist = np.full((n, HEADINGS) + traversable.shape, UNREACHABLE, dtype=np.int32)
    frontier = np.zeros(dist.shape, dtype=bool)
    for i, (a, b, h) in enumerate(starts):
        frontier[i, h, a, b] = True  # a start is where someone stands, whatever the map says
    reached = frontier.copy()
    step = 0
    while frontier.any():
        dist[frontier] = step
        step += 1
        grown = np.roll(frontier, 1, axis=1) | np.roll(frontier, -1, axis=1)
        for h, (da, db) in enumerate(AHEAD):
            grown[:, h] |= shift_cells(frontier[:, h], da, db) & traversable
        frontier = grown & ~reached
        reached |= frontier
    return dist
