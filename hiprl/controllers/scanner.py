"""The Scanner: three full turns at horizons +30, 0 and -30, running the
Object Detector every 90 degrees."""

from __future__ import annotations

from collections.abc import Iterator

from hiprl.controllers.acting import Actor, BudgetExhausted, ControllerResult
from hiprl.controllers.observer import Observer

SCAN_HORIZONS: tuple[int, ...] = (30, 0, -30)
STOPS_PER_TURN = 4


def scan_stops(actor: Actor, horizons: tuple[int, ...] = SCAN_HORIZONS) -> Iterator[None]:
    """Moves the agent through the scan, yielding at every stop (before each 90-degree turn).

    The first stop at each horizon is where the previous turn ended, so a full
    turn at one horizon is four stops and four RotateRight steps."""
    for horizon in horizons:
        while actor.pose.horizon != horizon:
            actor.step("LookDown" if horizon > actor.pose.horizon else "LookUp")
        for _ in range(STOPS_PER_TURN):
            yield
            actor.step("RotateRight")


class Scanner:
    def __init__(self, actor: Actor, observer: Observer, horizons: tuple[int, ...] = SCAN_HORIZONS):
        self.actor = actor
        self.observer = observer
        self.horizons = tuple(horizons)

    def run(self) -> ControllerResult:
        start = self.actor.steps
        try:
            for _ in scan_stops(self.actor, self.horizons):
                self.observer.look()
        except BudgetExhausted as stop:
            return ControllerResult("budget_exhausted", self.actor.steps - start, str(stop))
        return ControllerResult("done", self.actor.steps - start)
