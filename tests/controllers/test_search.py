import numpy as np
import pytest

from hiprl.controllers.search import AHEAD, UNREACHABLE, astar, step_distances

MAZE = """
.....
.###.
.#...
.#.##
...#.
"""


def grid(text: str) -> np.ndarray:
    """Rows are x (array index a), columns z (index b); '#' is blocked."""
    return np.array([[c == "." for c in line] for line in text.strip().splitlines()])


def replay(traversable, start, actions):
    a, b, h = start
    for action in actions:
        if action == "MoveAhead":
            a, b = a + AHEAD[h][0], b + AHEAD[h][1]
            assert 0 <= a < traversable.shape[0] and 0 <= b < traversable.shape[1]
            assert traversable[a, b], f"path walks into blocked cell {(a, b)}"
        else:
            h = (h + (1 if action == "RotateRight" else -1)) % 4
    return a, b, h


def test_straight_line_is_moves_only():
    free = np.ones((4, 4), dtype=bool)
    assert astar(free, (0, 0, 0), (0, 3, 0)) == ["MoveAhead"] * 3
    assert astar(free, (0, 0, 0), (0, 0, 2)) in (["RotateRight"] * 2, ["RotateLeft"] * 2)


def test_maze_path_is_valid_and_shortest():
    free = grid(MAZE)
    start, goal = (0, 0, 0), (2, 2, 1)
    path = astar(free, start, goal)
    assert replay(free, start, path) == goal
    # By hand: 4 moves along a = 0, a turn, 2 moves down b = 4, a turn, 2 moves back to b = 2, a turn: 11.
    # Round the other side (down a = 0, along a = 4, up b = 2) takes 13.
    assert len(path) == 11


def test_unreachable_goal_gives_none():
    free = grid(MAZE)
    free[3, 4] = False  # (4, 4) is now enclosed
    assert astar(free, (0, 0, 0), (4, 4, 0)) is None
    assert astar(free, (0, 0, 0), (1, 1, 0)) is None  # a blocked goal
    with pytest.raises(ValueError, match="outside the map"):
        astar(free, (0, 0, 0), (9, 9, 0))


def test_astar_and_the_distance_sweep_agree_everywhere():
    rng = np.random.default_rng(0)
    for _ in range(5):
        free = rng.random((7, 6)) > 0.25
        free[0, 0] = True
        start = (0, 0, int(rng.integers(4)))
        field = step_distances(free, [start])[0]
        for a, b, h in zip(*np.nonzero(free), rng.integers(0, 4, size=free.sum())):
            path = astar(free, start, (a, b, h))
            expected = UNREACHABLE if path is None else len(path)
            assert field[h, a, b] == expected
            if path is not None:
                assert replay(free, start, path) == (a, b, h)


def test_distance_sweep_handles_many_starts_at_once():
    free = grid(MAZE)
    starts = [(0, 0, 0), (2, 2, 1), (4, 0, 3)]
    together = step_distances(free, starts)
    for i, start in enumerate(starts):
        np.testing.assert_array_equal(together[i], step_distances(free, [start])[0])
    assert together[0, 0, 0, 0] == 0 and together[0, 1, 0, 0] == 1 and together[0, 2, 0, 0] == 2
