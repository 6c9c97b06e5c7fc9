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

import numpy as np

from hiprl.planning.sas import Operator, SasTask

#: Plan checks (full executions of a candidate plan) one improvement may spend.
DEFAULT_MAX_CHECKS = 300
_BLOCK_LENGTHS = (1, 2, 3)
_REVERSE, _MOVE, _DROP = 0, 1, 2  # kinds of neighbour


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
        # [a, b]: the cost of the move from stop a's end to stop b's start; column n is "nothing
        # after a" (free).
        self._edge_matrix = np.array([[self._move_cost(a, b) for b in stops] + [0.0] for a in stops])
        self._operator_costs = np.array([float(sum(op.cost for op in stop.operators)) for stop in stops])
        # The run of the current order's plan where each stop's operators begin: (state, whether
        # its derived variables are up to date). A candidate is run only from where it departs
        # from the current order to where it rejoins it in the same state (`_valid`).
        self._starts = self._run_from(self.order, 1, [(task.evaluate_axioms(state), True)])
        self._candidate_starts: list[tuple[list[int], bool]] = []

    def _move_cost(self, a: _Stop, b: _Stop) -> float:
        if a.end == b.start:
            return 0.0
        move = self.route.moves.get((a.end, b.start))
        return float("inf") if move is None else move.cost

    def run(self) -> None:
        while self.checks_left > 0:
            with np.errstate(invalid="ignore"):  # inf - inf where no move links two stops: no candidate
                deltas, moves = self._candidates()
            for index in np.argsort(deltas, kind="stable"):  # best first; ties in scan order
                if self.checks_left <= 0:
                    return
                self.checks_left -= 1
                order = self._moved(tuple(int(v) for v in moves[index]))
                if self._valid(order):
                    self.order, self._saved = order, self._saved - float(deltas[index])
                    self._starts = self._candidate_starts
                    break
            else:
                return

    def _moved(self, move: tuple[int, ...]) -> list[int]:
        """The order after `move`: (REVERSE, i, j, ...) reverses stops i..j, (MOVE, i, j, p, flipped)
        moves them after stop p of the rest (reversed if flipped), (DROP, i, ...) drops stop i."""
        order = self.order
        kind, i, j, p, flipped = move
        if kind == _REVERSE:
            return [*order[:i], *reversed(order[i : j + 1]), *order[j + 1 :]]
        if kind == _MOVE:
            rest, block = [*order[:i], *order[j + 1 :]], order[i : j + 1]
            return [*rest[: p + 1], *(block[::-1] if flipped else block), *rest[p + 1 :]]
        return [*order[:i], *order[i + 1 :]]

    def _candidates(self) -> tuple[np.ndarray, np.ndarray]:
        """(cost changes, moves as rows of `_moved`'s integers) of every improving neighbour, in a
        fixed scan order: reversals by (i, j), then block moves by length, start and place (as
        they are, then reversed), then drops. Computed over the edge matrix at once (a tour of a
        few hundred stops has some 10^5 neighbours); costs are whole numbers, so every sum is
        exact and the result is the same on any machine."""
        edges = self._edge_matrix
        order = np.asarray(self.order)
        n, after_last = len(order), len(self.stops)
        at = np.append(order, after_last)  # at[n]: "after the last stop" (a free edge)
        forward = np.concatenate([[0.0], np.cumsum(edges[order[:-1], order[1:]])])
        backward = np.concatenate([[0.0], np.cumsum(edges[order[1:], order[:-1]])])
        deltas, moves = [], []

        def keep(delta: np.ndarray, kind: int, *fields) -> None:
            wanted = delta < 0
            if wanted.any():
                columns = [np.broadcast_to(np.asarray(v), delta.shape)[wanted] for v in (kind, *fields)]
                deltas.append(delta[wanted])
                moves.append(np.stack(columns, axis=1))

        # Reverse the block i..j.
        i, j = np.triu_indices(n, k=1)
        i, j = i[i >= 1], j[i >= 1]
        old = edges[at[i - 1], at[i]] + forward[j] - forward[i] + edges[at[j], at[j + 1]]
        new = edges[at[i - 1], at[j]] + backward[j] - backward[i] + edges[at[i], at[j + 1]]
        keep(np.where(new < old, new - old, 0.0), _REVERSE, i, j, 0, 0)
        # Move the block i..j (1 to 3 stops) to after place p of the rest, as it is or reversed:
        # every (start, place) pair of one length at once.
        for length in _BLOCK_LENGTHS:
            if n - length < 1:
                continue
            starts = np.arange(1, n - length + 1)
            ends = starts + length - 1
            inner = forward[ends] - forward[starts]
            inner_reversed = backward[ends] - backward[starts]
            removed = edges[at[starts - 1], at[starts]] + edges[at[ends], at[ends + 1]] - edges[at[starts - 1], at[ends + 1]]
            places = np.arange(n - length)
            # rest[s, p]: the p-th stop once the block starting at starts[s] is taken out.
            index = places[None, :] + np.where(places[None, :] >= starts[:, None], length, 0)
            rest = order[index]
            after = np.where(places[None, :] + 1 < n - length,
                             order[np.minimum(index + 1 + np.where(places[None, :] + 1 == starts[:, None], length, 0), n - 1)],
                             after_last)
            gap = edges[rest, after]
            first, last = order[starts][:, None], order[ends][:, None]
            inner, inner_reversed, removed = inner[:, None], inner_reversed[:, None], removed[:, None]
            as_is = edges[rest, first] + inner + edges[last, after] - gap - inner - removed
            skip = places[None, :] == starts[:, None] - 1  # putting it back where it was
            as_is = np.where(skip, 0.0, as_is)
            s_index = np.broadcast_to(starts[:, None], as_is.shape)
            e_index = np.broadcast_to(ends[:, None], as_is.shape)
            p_index = np.broadcast_to(places[None, :], as_is.shape)
            if length == 1:
                keep(as_is.ravel(), _MOVE, s_index.ravel(), e_index.ravel(), p_index.ravel(), 0)
                continue
            flipped = edges[rest, last] + inner_reversed + edges[first, after] - gap - inner - removed
            flipped = np.where(skip, 0.0, flipped)
            both = np.stack([as_is, flipped], axis=2)  # scan order: as it is, then reversed
            keep(both.ravel(), _MOVE, np.repeat(s_index.ravel(), 2), np.repeat(e_index.ravel(), 2),
                 np.repeat(p_index.ravel(), 2), np.tile([0, 1], as_is.size))
        # Drop stop i and what the plan does there.
        i = np.arange(1, n)
        drop = (edges[at[i - 1], at[i + 1]] - edges[at[i - 1], at[i]] - edges[at[i], at[i + 1]]
                - self._operator_costs[order[i]])
        keep(drop, _DROP, i, 0, 0, 0)
        if not deltas:
            return np.zeros(0), np.zeros((0, 5), dtype=np.int64)
        return np.concatenate(deltas), np.concatenate(moves)

    def plan(self, order: list[int] | None = None) -> list[Operator]:
        order = self.order if order is None else order
        operators = list(self.stops[order[0]].operators)
        for previous, stop in pairwise(order):
            operators.extend(self._link(previous, stop))
            operators.extend(self.stops[stop].operators)
        return operators

    def _link(self, previous: int, stop: int) -> list[Operator]:
        """The move from stop `previous`'s end to stop `stop`'s start (none where they meet)."""
        end, start = self.stops[previous].end, self.stops[stop].start
        return [] if end == start else [self.route.moves[(end, start)]]

    def _valid(self, order: list[int]) -> bool:
        """Whether `order`'s plan is valid from the search's state: the same answer as running it
        whole (`task.plan_cost(self.plan(order), state) is not None`), found faster. The stops
        before the first one that differs run as in the current plan, so the run starts from
        the checkpoint there; once the candidate reaches the start of the stops it shares to the
        end with the current order, in the state the current run has there, the rest runs as
        that valid plan runs, so it is valid. Leaves the candidate's checkpoints for `run`."""
        current, starts = self.order, self._starts
        first = next((k for k, (a, b) in enumerate(zip(order, current)) if a != b), min(len(order), len(current)))
        shared = 0  # how many stops the two orders end with in common, after `first`
        while shared < min(len(order), len(current)) - first and order[-1 - shared] == current[-1 - shared]:
            shared += 1
        rejoin = (len(order) - shared, starts[len(current) - shared]) if shared else None
        candidate = self._run_from(order, first, starts[:first], rejoin)
        if candidate is None:
            return False
        if len(candidate) < len(order):  # rejoined: the rest is the current plan's
            candidate.extend(starts[len(current) - shared:])
        self._candidate_starts = candidate
        return True

    def _run_from(self, order: list[int], position: int, starts: list[tuple[list[int], bool]],
                  rejoin: tuple[int, tuple[list[int], bool]] | None = None) -> list | None:
        """Run `order`'s plan on from the start of stop `position - 1` (the last of `starts`, the
        checkpoints so far), adding each later stop's checkpoint. None if a step does not apply
        or the goal does not hold at the end. With `rejoin` = (position, checkpoint), stops when
        the run reaches that position in that state (its checkpoint not added)."""
        starts = list(starts)
        state, settled = starts[-1]
        progress = self.task.advance(list(state), settled, self.stops[order[position - 1]].operators)
        for index in range(position, len(order)):
            if progress is None:
                return None
            progress = self.task.advance(progress[0], progress[1], self._link(order[index - 1], order[index]))
            if progress is None:
                return None
            checkpoint = (list(progress[0]), progress[1])
            if rejoin is not None and index == rejoin[0] and checkpoint == rejoin[1]:
                return starts
            starts.append(checkpoint)
            progress = self.task.advance(progress[0], progress[1], self.stops[order[index]].operators)
        if progress is None:
            return None
        state, settled, _ = progress
        if not self.task.is_goal(state if settled else self.task.evaluate_axioms(state)):
            return None
        return starts

    def cost(self, original: int) -> int:
        return self.task.plan_cost(self.plan(), self.state) if self._saved else original
