"""Fast Downward's SAS+ task format, read and executed in Python.

What the search binary reads (the translator's `output.sas`): finite-domain
variables, an initial state, a goal, operators with prevail conditions,
(conditional) effects and costs, and axioms for derived variables. This module
parses that text and runs plans on it: which operators apply, what state they
lead to, whether a plan reaches the goal and what it costs. The plan improver
(improve.py) and translation reuse (sas_reuse.py) both work on it, so that what
they do holds for any PDDL domain the translator accepts, not just ours.

Axioms follow Fast Downward's semantics: a derived variable takes its default
(initial-state) value unless a rule for it fires; rules are evaluated layer by
layer, each layer to a fixpoint.
"""

from __future__ import annotations

from dataclasses import dataclass

Condition = tuple[int, int]  # (variable, value)


@dataclass(frozen=True)
class Effect:
    conditions: tuple[Condition, ...]  # the effect applies only where these hold
    var: int
    pre: int  # required value before the operator, -1 for any
    post: int


@dataclass(frozen=True)
class Operator:
    name: str  # "(gotolocation agent0 a b)", as plans name it
    prevail: tuple[Condition, ...]
    effects: tuple[Effect, ...]
    cost: int

    @property
    def preconditions(self) -> tuple[Condition, ...]:
        return self.prevail + tuple((e.var, e.pre) for e in self.effects if e.pre >= 0)


@dataclass(frozen=True)
class Rule:
    conditions: tuple[Condition, ...]
    var: int
    post: int


class SasTask:
    """A parsed SAS+ task: `value_names[v][i]` is the fact variable v = i stands for."""

    def __init__(self, text: str):
        lines = text.split("\n")
        self._lines = lines
        self.uses_costs = lines[lines.index("begin_metric") + 1].strip() == "1"
        self.value_names: list[list[str]] = []
        self.layer: list[int] = []
        index = lines.index("end_metric") + 1
        for _ in range(int(lines[index])):
            index = lines.index("begin_variable", index)
            layer, size = int(lines[index + 2]), int(lines[index + 3])
            self.layer.append(layer)
            self.value_names.append(lines[index + 4 : index + 4 + size])
            index += 4 + size
        self.state_begin = lines.index("begin_state", index)
        self.state_end = lines.index("end_state", self.state_begin)
        self.init = [int(v) for v in lines[self.state_begin + 1 : self.state_end]]
        goal_at = lines.index("begin_goal", self.state_end)
        goal_count = int(lines[goal_at + 1])
        self.goal = tuple(_pair(lines[goal_at + 2 + i]) for i in range(goal_count))
        index = goal_at + 3 + goal_count  # the operator count, then the operators
        self.operators: list[Operator] = []
        count, index = int(lines[index]), index + 1
        for _ in range(count):
            operator, index = _read_operator(lines, index, self.uses_costs)
            self.operators.append(operator)
        self.rules: list[Rule] = []
        count, index = int(lines[index]), index + 1
        for _ in range(count):
            rule, index = _read_rule(lines, index)
            self.rules.append(rule)
        self.by_name = {op.name: op for op in self.operators}
        self.derived = [layer >= 0 for layer in self.layer]
        self._layers = sorted({layer for layer in self.layer if layer >= 0})
        self._rules_by_layer = {
            layer: [r for r in self.rules if self.layer[r.var] == layer] for layer in self._layers
        }
        self._defaults = [self.init[v] if d else None for v, d in enumerate(self.derived)]
        self._derived_vars = [v for v, d in enumerate(self.derived) if d]
        # A layer whose rules read only lower layers is settled in one pass.
        self._recursive = {
            layer: any(self.layer[v] == layer for r in rules for v, _ in r.conditions)
            for layer, rules in self._rules_by_layer.items()
        }
        # Operators whose conditions read derived variables: only before these (and the goal) are
        # the axioms evaluated while a plan runs.
        self._reads_derived = {
            op.name
            for op in self.operators
            if any(self.derived[v] for v, _ in op.preconditions)
            or any(self.derived[v] for e in op.effects for v, _ in e.conditions)
        }
        self._steps: dict[str, tuple] = {}  # operator name -> (preconditions, effects), made as plans run
        self._rules_for: dict[int, list[Rule]] = {}
        for rule in self.rules:
            self._rules_for.setdefault(rule.var, []).append(rule)
        self._lazy_axioms = not any(self._recursive.values())
        # A derived value depends only on the basic variables its rules read (transitively):
        # memoised on their values, since plans revisit the same few combinations.
        self._depends: dict[int, tuple[int, ...]] = {}
        self._memo: dict[int, dict[tuple[int, ...], int]] = {v: {} for v in self._derived_vars}
        if self._lazy_axioms:
            for var in self._derived_vars:
                self._depends[var] = tuple(sorted(self._basic_inputs(var)))

    def with_init(self, state: list[int]) -> str:
        """The task's text with another initial state."""
        return "\n".join(
            [*self._lines[: self.state_begin + 1], *map(str, state), *self._lines[self.state_end :]]
        )

    def evaluate_axioms(self, state: list[int]) -> list[int]:
        """The state with its derived variables computed from the others."""
        state = list(state)
        self._settle(state)
        return state

    def _settle(self, state: list[int]) -> None:
        """Compute the derived variables of `state` in place."""
        if not self.rules:
            return
        defaults = self._defaults
        for var in self._derived_vars:
            state[var] = defaults[var]
        for layer in self._layers:
            rules = self._rules_by_layer[layer]
            changed = True
            while changed:
                changed = False
                for rule in rules:
                    if state[rule.var] != rule.post and all(state[v] == x for v, x in rule.conditions):
                        state[rule.var] = rule.post
                        changed = self._recursive[layer]

    def apply(self, state: list[int], operator: Operator) -> list[int]:
        """The successor (derived variables evaluated) of an evaluated state."""
        return self.evaluate_axioms(successor(state, operator))

    def is_goal(self, state: list[int]) -> bool:
        return all(state[v] == x for v, x in self.goal)

    def run(self, plan, state: list[int] | None = None) -> tuple[list[int], int] | None:
        """(final state, cost) of executing `plan` (operators) from `state` (default: the initial
        state), or None if some step does not apply."""
        progress = self.advance(self.evaluate_axioms(self.init if state is None else state), True, plan)
        if progress is None:
            return None
        state, settled, cost = progress
        if not settled:
            self._settle(state)
        return state, cost

    def advance(self, state: list[int], settled: bool, plan) -> tuple[list[int], bool, int] | None:
        """Go on executing operators from a point of a run: `state` (which it may change) and
        whether its derived variables are up to date there. (state, settled, cost of `plan`) where
        they end, or None if some step does not apply. A run is `advance` from the initial state,
        evaluated, then settling the derived variables at the end; cut anywhere, it goes on the same."""
        cost = 0
        steps = self._steps
        for operator in plan:
            step = steps.get(operator.name)
            if step is None:  # flat tuples to test and apply: the improver runs plans thousands of times
                step = steps[operator.name] = (
                    operator.preconditions, tuple((e.conditions, e.var, e.post) for e in operator.effects)
                )
            preconditions, effects = step
            if not settled and operator.name in self._reads_derived:
                if self._lazy_axioms:  # only the derived values this operator reads
                    derived: dict[int, int] = {}
                    for var, _ in preconditions:
                        state[var] = self._derived_value(state, var, derived)
                    for conditions, _, _ in effects:
                        for var, _ in conditions:
                            state[var] = self._derived_value(state, var, derived)
                else:
                    self._settle(state)
                    settled = True
            for var, value in preconditions:
                if state[var] != value:
                    return None
            state, settled = _successor(state, effects), not self.rules
            cost += operator.cost
        return state, settled, cost

    def _basic_inputs(self, var: int) -> set[int]:
        found: set[int] = set()
        for rule in self._rules_for.get(var, ()):
            for v, _ in rule.conditions:
                found |= self._basic_inputs(v) if self.derived[v] else {v}
        return found

    def _derived_value(self, state: list[int], var: int, known: dict[int, int]) -> int:
        """The value of `var` in `state`, evaluating only the rules it depends on (non-recursive
        axioms; `known` memoises derived values of this state)."""
        if not self.derived[var]:
            return state[var]
        value = known.get(var)
        if value is not None:
            return value
        key = tuple([state[v] for v in self._depends[var]])
        value = self._memo[var].get(key)
        if value is None:
            value = self._defaults[var]
            for rule in self._rules_for.get(var, ()):
                if all(self._derived_value(state, v, known) == x for v, x in rule.conditions):
                    value = rule.post
                    break
            self._memo[var][key] = value
        known[var] = value
        return value

    def plan_cost(self, plan, state: list[int] | None = None) -> int | None:
        """The cost of a valid plan (operators) from `state` (default: the initial state), None if it
        is not one."""
        outcome = self.run(plan, state)
        if outcome is None or not self.is_goal(outcome[0]):
            return None
        return outcome[1]


def successor(state: list[int], operator: Operator) -> list[int]:
    """The state `operator` leads to from `state`, its derived variables left as they were; the
    effects' conditions read `state` as it is (derived variables included)."""
    return _successor(state, [(e.conditions, e.var, e.post) for e in operator.effects])


def _successor(state: list[int], effects) -> list[int]:
    """`successor` over effects as (conditions, var, post) tuples."""
    new = list(state)
    for conditions, var, post in effects:
        for condition_var, value in conditions:
            if state[condition_var] != value:
                break
        else:
            new[var] = post
    return new


def _pair(line: str) -> Condition:
    var, value = line.split()
    return int(var), int(value)


def _read_operator(lines: list[str], index: int, uses_costs: bool) -> tuple[Operator, int]:
    """The operator whose `begin_operator` line is at `index`, and the index after its `end_operator`."""
    name = f"({lines[index + 1].strip()})"
    prevail_count = int(lines[index + 2])
    prevail = tuple(_pair(lines[index + 3 + i]) for i in range(prevail_count))
    index += 3 + prevail_count
    effects = []
    for i in range(int(lines[index])):
        numbers = [int(n) for n in lines[index + 1 + i].split()]
        count = numbers[0]
        conditions = tuple(zip(numbers[1 : 1 + 2 * count : 2], numbers[2 : 2 + 2 * count : 2]))
        var, pre, post = numbers[1 + 2 * count :]
        effects.append(Effect(conditions, var, pre, post))
    index += 1 + len(effects)
    cost = int(lines[index]) if uses_costs else 1
    return Operator(name, prevail, tuple(effects), cost), index + 2


def _read_rule(lines: list[str], index: int) -> tuple[Rule, int]:
    count = int(lines[index + 1])
    conditions = tuple(_pair(lines[index + 2 + i]) for i in range(count))
    var, _pre, post = (int(n) for n in lines[index + 2 + count].split())
    return Rule(conditions, var, post), index + 4 + count
