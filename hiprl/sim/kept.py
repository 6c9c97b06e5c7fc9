"""Built simulators kept by scene, for runs that go from room to room."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable

from hiprl.sim.interface import Simulator

#: All of a kitchen split (the seen one has 25 rooms) and then some: a room's simulator holds
#: about 12 MB, and building one costs 0.3 to 0.7 s, more than a hierarchical step.
SIMULATORS_KEPT = 30


class KeptSimulators:
    """`kept(scene)`: the scene's simulator, built by `build(scene)` on first use and kept,
    the least recently used one closed once more than `capacity` are built.

    Keeping them changes no result: a simulator's episode does not depend on the episodes it
    ran before (the `Simulator` contract, held by tests/sim/test_simulator_contract.py)."""

    def __init__(self, build: Callable[[str], Simulator], capacity: int = SIMULATORS_KEPT):
        if capacity < 1:
            raise ValueError(f"capacity must be at least 1, got {capacity}")
        self._build = build
        self.capacity = capacity
        self._built: OrderedDict[str, Simulator] = OrderedDict()

    def __call__(self, scene: str) -> Simulator:
        if scene in self._built:
            self._built.move_to_end(scene)
        else:
            if len(self._built) >= self.capacity:
                self._built.popitem(last=False)[1].close()
            self._built[scene] = self._build(scene)
        return self._built[scene]

    def close(self) -> None:
        """Close every simulator built so far."""
        while self._built:
            self._built.popitem(last=False)[1].close()
