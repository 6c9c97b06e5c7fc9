"""KeptSimulators builds a scene's simulator once and closes the least recently used beyond its
capacity, and nothing it has not closed."""

from __future__ import annotations

import pytest

from hiprl.sim.kept import KeptSimulators


class _Built:
    def __init__(self, scene: str):
        self.scene, self.closed = scene, False

    def close(self) -> None:
        self.closed = True


def test_a_scene_is_built_once_and_the_least_recently_used_is_closed_first():
    built = []
    kept = KeptSimulators(lambda scene: built.append(_Built(scene)) or built[-1], capacity=2)
    a, b = kept("A"), kept("B")
    assert kept("A") is a and len(built) == 2  # kept, not rebuilt; A is now the most recent
    c = kept("C")  # over capacity: B, the least recently used, goes
    assert b.closed and not a.closed and not c.closed
    assert kept("B") is not b and a.closed  # rebuilt, and A went this time
    kept.close()
    assert all(simulator.closed for simulator in built)


def test_a_capacity_below_one_is_refused():
    with pytest.raises(ValueError, match="capacity must be at least 1"):
        KeptSimulators(_Built, capacity=0)
