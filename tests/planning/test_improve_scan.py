"""The route improver's neighbourhood scan, computed over the edge matrix at once, finds exactly
the neighbours (cost changes and moves, in scan order) that scanning them one by one finds."""

from __future__ import annotations

import numpy as np
import pytest

from hiprl.planning.improve import _BLOCK_LENGTHS, _DROP, _MOVE, _REVERSE, _TourSearch


def scanned_one_by_one(edges: np.ndarray, operator_costs: np.ndarray, order: list[int]) -> list[tuple]:
    """The neighbourhood by its definition: every reversal, block move and drop, one at a time."""
    stops = len(edges)

    def edge(a, b):
        return edges[a][stops if b is None else b]

    n, at = len(order), [*order, None]
    forward, backward = [0.0] * n, [0.0] * n
    for i in range(1, n):
        forward[i] = forward[i - 1] + edge(order[i - 1], order[i])
        backward[i] = backward[i - 1] + edge(order[i], order[i - 1])
    found = []
    for i in range(1, n - 1):
        for j in range(i + 1, n):
            old = edge(at[i - 1], at[i]) + forward[j] - forward[i] + edge(at[j], at[j + 1])
            new = edge(at[i - 1], at[j]) + backward[j] - backward[i] + edge(at[i], at[j + 1])
            if new < old:
                found.append((new - old, (_REVERSE, i, j, 0, 0)))
    for length in _BLOCK_LENGTHS:
        for i in range(1, n - length + 1):
            j = i + length - 1
            inner, inner_reversed = forward[j] - forward[i], backward[j] - backward[i]
            removed = edge(at[i - 1], at[i]) + edge(at[j], at[j + 1]) - edge(at[i - 1], at[j + 1])
            rest, block = [*order[:i], *order[j + 1:]], order[i:j + 1]
            for p in range(len(rest)):
                if p == i - 1:
                    continue
                after = rest[p + 1] if p + 1 < len(rest) else None
                gap = edge(rest[p], after)
                as_is = edge(rest[p], block[0]) + inner + edge(block[-1], after) - gap - inner - removed
                if as_is < 0:
                    found.append((as_is, (_MOVE, i, j, p, 0)))
                if length > 1:
                    flipped = edge(rest[p], block[-1]) + inner_reversed + edge(block[0], after) - gap - inner - removed
                    if flipped < 0:
                        found.append((flipped, (_MOVE, i, j, p, 1)))
    for i in range(1, n):
        delta = edge(at[i - 1], at[i + 1]) - edge(at[i - 1], at[i]) - edge(at[i], at[i + 1]) - operator_costs[order[i]]
        if delta < 0:
            found.append((delta, (_DROP, i, 0, 0, 0)))
    return found


@pytest.mark.parametrize("stops, seed", [(2, 0), (3, 1), (5, 2), (12, 3), (40, 4)])
def test_the_scan_over_the_matrix_is_the_scan_one_by_one(stops, seed):
    rng = np.random.default_rng(seed)
    edges = rng.integers(0, 30, size=(stops, stops)).astype(float)
    np.fill_diagonal(edges, 0.0)
    edges[rng.random((stops, stops)) < 0.1] = np.inf  # pairs no move links
    edges = np.hstack([edges, np.zeros((stops, 1))])
    operator_costs = rng.integers(0, 3, size=stops).astype(float)
    order = [0, *rng.permutation(np.arange(1, stops)).tolist()]
    search = object.__new__(_TourSearch)
    search.stops, search.order = [None] * stops, order
    search._edge_matrix, search._operator_costs = edges, operator_costs
    with np.errstate(invalid="ignore"):  # inf - inf: a pair no move links, never a neighbour
        deltas, moves = search._candidates()
        expected = scanned_one_by_one(edges, operator_costs, order)
    assert [(float(d), tuple(int(v) for v in m)) for d, m in zip(deltas, moves)] == [
        (float(d), m) for d, m in expected]
