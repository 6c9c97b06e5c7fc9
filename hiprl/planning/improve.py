"""Plan improvement on the SAS+ task: reorder a plan's visits so that it travels less.

Greedy searches find a first plan fast, but on tour-like problems (visit every
receptacle that could hold a mug) their routes are one and a half to three
times the cheapest. This step improves such a plan by local search, the way
route optimisers improve a tour, without knowing the domain:

- The *route variable* is found from the task: the variable that the most
  operators move from one given value to another and change nothing else
  with a precondition ("move" operators: GotoLocation here, drive or fly in
  other domains). Tasks without one are returned unchanged.
- The plan is cut into *stops* at its move operators: each stop is where the
  route variable has a value and what the plan does there.
- Stops are reordered (a block of stops reversed, a block of one to three
  stops moved elsewhere) or dropped, and the moves between them relinked
  with the cheapest move operator for each pair. A candidate is kept only
  if it is cheaper and the SAS task confirms it is a plan: every operator
  applies in turn and the goal holds at the end.

The search is deterministic, bounded by a number of plan checks rather than by
time, so the same plan and task always give the same result on any machine.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise
from weakref import WeakKeyDictionary

from hiprl.planning.sas import Operator, SasTask

#: Plan checks (full executions of a candidate plan) one improvement may spend.
DEFAULT_MAX_CHECKS = 300
_BLOCK_LENGTHS = (1, 2, 3)


@dataclass(frozen=True)
class _Route:
    var: int
    moves: dict[tuple[int, int], Operator]  # (from, to) -> the cheapest move operator


@dataclass(frozen=True)
class _Stop:
    start: int  # the route variable's value when the stop begins ...
    end: int  # ... and when its operators are done
    operators: tuple[Operator, ...]


def improve_plan(
    task: SasTask, plan: Sequence[str], max_checks: int = DEFAULT_MAX_CHECKS, state: list[int] | None = None
) -> tuple[tuple[str, ...], int] | None:
    """(plan, cost) at most as costly as `plan` (operator names) and valid for `task` from `state`
    (default: the task's initial state); None when `plan` itself is not a valid plan there."""
    start = list(task.init if state is None else state)
    operators = [task.by_name.get(name) for name in plan]
    if any(op is None for op in operators):
        return None
    cost = task.plan_cost(operators, start)
    if cost is None:
        return None
    route = route_of(task)
    if route is None or max_checks <= 0:
        return tuple(plan), cost
    stops = _stops(task, route, operators, start)
    if len(stops) < 3:
        return tuple(plan), cost
    search = _TourSearch(task, route, stops, max_checks, start)
    search.run()
    return tuple(op.name for op in search.plan()), search.cost(cost)


def route_of(task: SasTask) -> _Route | None:
    """The task's route variable and its move operators (kept while the task lives)."""
    if task in _ROUTES:
        return _ROUTES[task]
    moves: dict[int, dict[tuple[int, int], Operator]] = {}
    for op in task.operators:
        constrained = [e for e in op.effects if e.pre >= 0]
        if len(constrained) != 1:
            continue
        effect = constrained[0]
        if effect.conditions or effect.pre == effect.post or task.derived[effect.var]:
            continue
        pairs = moves.setdefault(effect.var, {})
        key = (effect.pre, effect.post)
        if key not in pairs or op.cost < pairs[key].cost:
            pairs[key] = op
    route = None
    if moves:
        var = max(moves, key=lambda v: (len(moves[v]), -v))
        values = {value for pair in moves[var] for value in pair}
        if len(moves[var]) >= 3 and len(values) >= 3:
            route = _Route(var, moves[var])
    _ROUTES[task] = route
    return route


_ROUTES: WeakKeyDictionary[SasTask, _Route | None] = WeakKeyDictionary()


def _stops(task: SasTask, route: _Route, operators: list[Operator], start_state: list[int]) -> list[_Stop]:
    state = task.evaluate_axioms(start_state)
    stops: list[_Stop] = []
    start, current = state[route.var], []
    for op in operators:
        before = state[route.var]
        state = task.apply(state, op)
        after = state[route.var]
        if route.moves.get((before, after)) is op:
            stops.append(_Stop(start, before, tuple(current)))
            start, current = after, []
        else:
            current.append(op)
    stops.append(_Stop(start, state[route.var], tuple(current)))
    return stops


class _TourSearch:
    """Best-improvement local search over the order of stops; stop 0 (where the plan starts) stays
    first. Edge (a, b): the move from stop a's end to stop b's start."""

    def __init__(self, task: SasTask, route: _Route, stops: list[_Stop], max_checks: int, state: list[int]):
        self.task, self.route, self.stops, self.state = task, route, stops, state
        self.order = list(range(len(stops)))
        self.checks_left = max_checks
        self._saved = 0
        # _edges[a][b]: the cost of the move from stop a's end to stop b's start; column n is
        # "nothing after a" (free).
        self._edges = [[self._move_cost(a, b) for b in stops] + [0.0] for a in stops]

    def _move_cost(self, a: _Stop, b: _Stop) -> float:
        if a.end == b.start:
            return 0.0
        move = self.route.moves.get((a.end, b.start))
        return float("inf") if move is None else move.cost

    def edge(self, a: int, b: int | None) -> float:
        return self._edges[a][len(self.stops) if b is None else b]

    def run(self) -> None:
        while self.checks_left > 0:
            candidates = sorted(self._candidates(), key=lambda c: c[0])
            for delta, move in candidates:
                if self.checks_left <= 0:
                    return
                self.checks_left -= 1
                order = self._moved(move)
                if self._valid(order):
                    self.order, self._saved = order, self._saved - delta
                    break
            else:
                return

    def _moved(self, move: tuple) -> list[int]:
        """The order after `move`, one of ("reverse", i, j), ("move", i, j, p, reversed), ("drop", i)."""
        order = self.order
        if move[0] == "reverse":
            _, i, j = move
            return [*order[:i], *reversed(order[i : j + 1]), *order[j + 1 :]]
        if move[0] == "move":
            _, i, j, p, flipped = move
            rest, block = [*order[:i], *order[j + 1 :]], order[i : j + 1]
            return [*rest[: p + 1], *(block[::-1] if flipped else block), *rest[p + 1 :]]
        _, i = move
        return [*order[:i], *order[i + 1 :]]

    def _candidates(self):
        """(cost change, move) for every improving neighbour, in a fixed scan order; a move is
        described, not built (`_moved`), since only the few that get checked need their order."""
        order, edge = self.order, self.edge
        n = len(order)
        at = [*order, None]  # at[n] is "after the last stop"
        forward = [0.0] * n  # forward[i]: the cost of order[0..i] as travelled
        backward = [0.0] * n  # backward[i]: the same stops travelled in reverse
        for i in range(1, n):
            forward[i] = forward[i - 1] + edge(order[i - 1], order[i])
            backward[i] = backward[i - 1] + edge(order[i], order[i - 1])
        found = []
        # Reverse the block i..j.
        for i in range(1, n - 1):
            for j in range(i + 1, n):
                old = edge(at[i - 1], at[i]) + forward[j] - forward[i] + edge(at[j], at[j + 1])
                new = edge(at[i - 1], at[j]) + backward[j] - backward[i] + edge(at[i], at[j + 1])
                if new < old:
                    found.append((new - old, ("reverse", i, j)))
        # Move the block i..j (1 to 3 stops) to after stop p, as it is or reversed.
        for length in _BLOCK_LENGTHS:
            for i in range(1, n - length + 1):
                j = i + length - 1
                inner, inner_reversed = forward[j] - forward[i], backward[j] - backward[i]
                removed = edge(at[i - 1], at[i]) + edge(at[j], at[j + 1]) - edge(at[i - 1], at[j + 1])
                rest = [*order[:i], *order[j + 1 :]]
                block = order[i : j + 1]  # read, not copied into candidates
                for p in range(len(rest)):
                    if p == i - 1:
                        continue
                    after = rest[p + 1] if p + 1 < len(rest) else None
                    gap = edge(rest[p], after)
                    forward_gain = edge(rest[p], block[0]) + inner + edge(block[-1], after) - gap
                    if forward_gain - inner - removed < 0:
                        found.append((forward_gain - inner - removed, ("move", i, j, p, False)))
                    if length > 1:
                        backward_gain = (
                            edge(rest[p], block[-1]) + inner_reversed + edge(block[0], after) - gap
                        )
                        if backward_gain - inner - removed < 0:
                            found.append((backward_gain - inner - removed, ("move", i, j, p, True)))
        # Drop stop i and what the plan does there.
        for i in range(1, n):
            ops_cost = sum(op.cost for op in self.stops[order[i]].operators)
            delta = edge(at[i - 1], at[i + 1]) - edge(at[i - 1], at[i]) - edge(at[i], at[i + 1]) - ops_cost
            if delta < 0:
                found.append((delta, ("drop", i)))
        return found

    def plan(self, order: list[int] | None = None) -> list[Operator]:
        order = self.order if order is None else order
        operators = list(self.stops[order[0]].operators)
        for previous, stop in pairwise(order):
            end, start = self.stops[previous].end, self.stops[stop].start
            if end != start:
                operators.append(self.route.moves[(end, start)])
            operators.extend(self.stops[stop].operators)
        return operators

    def _valid(self, order: list[int]) -> bool:
        return self.task.plan_cost(self.plan(order), self.state) is not None

    def cost(self, original: int) -> int:
        return self.task.plan_cost(self.plan(), self.state) if self._saved else original
