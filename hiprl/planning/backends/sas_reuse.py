"""Keeping what does not change between replans: Fast Downward's translated task, and the plan.

The Planner controller solves the same problem again and again, each time
after one action changed the state. Fast Downward's translator (grounding
every GotoLocation over the distance table) is almost all of a call's time,
yet between such calls only the *fluent* facts of the initial state change:
the objects, the static facts (distances, types, where receptacles stand), the
goal and the metric do not. So a translation is kept, keyed by everything but
the fluent facts, and reused by rewriting only the initial state of the SAS
task.

That is sound only for states the translated task can express. The
translator drops facts it proved unreachable from the first state and fixes
facts it proved constant, so a new state is accepted only when

- every fluent fact true in it is a value of some SAS variable, or was true
  (and constant) in the translated state already, or belongs to a variable the
  translator dropped as irrelevant to the goal (reported by the translator
  worker; no operator left depends on it);
- every fluent fact true in the translated state but not represented (a
  constant) is still true;
- every SAS variable gets exactly one value (the translator's mutex groups
  hold).

Otherwise the task is translated afresh. States reached by executing the
domain's own actions always pass; a knowledge update the domain cannot
produce (a new object, a receptacle found full) changes the static key or
fails a check, and costs one fresh translation.

Plan reuse: when the new state is exactly the state the previous plan's first
step leads to, the rest of that plan is still valid, with known cost.
"""

from __future__ import annotations

from hiprl.planning.goal_check import INIT_FACT
from hiprl.planning.sas import SasTask, successor


def split_problem(problem_text: str, fluent: frozenset[str]) -> tuple[str, frozenset[str]] | None:
    """(key of everything but the fluent initial facts, the fluent facts in SAS spelling).

    Works on normalised (lower-case, ordered) problem text; None when the
    sections cannot be found that simply."""
    start, goal = problem_text.find("(:init"), problem_text.find("(:goal")
    if start < 0 or goal < start:
        return None
    static, atoms = [], set()
    for fact in INIT_FACT.findall(problem_text, start + len("(:init"), goal):
        words = fact[1:-1].split()
        if words and words[0] in fluent:
            atoms.add(f"{words[0]}({', '.join(words[1:])})")
        else:
            static.append(" ".join(fact.split()))
    static.sort()
    key = "\n".join([problem_text[:start], *static, problem_text[goal:]])
    return key, frozenset(atoms)


class ReusableTask:
    """A translated task, split around its initial state so that the state can be replaced."""

    def __init__(self, text: str, translated_atoms: frozenset[str], irrelevant: frozenset[str] = frozenset()):
        self.sas = SasTask(text)
        self.init = self.sas.init
        #: The translator simplified the task away (empty goal, or no operator left): that
        #: used the initial state, so such a task must not be reused for another one.
        self.trivial = not self.sas.goal or not self.sas.operators
        self.derived = self.sas.derived
        self._atom_value: dict[str, tuple[int, int]] = {}
        self._default_value: list[int | None] = []
        for var, names in enumerate(self.sas.value_names):
            default = None
            for value, name in enumerate(names):
                if name.startswith("Atom "):
                    self._atom_value[name[5:]] = (var, value)
                else:  # "NegatedAtom x" or "<none of those>": the value when no atom of the var holds
                    default = value
            self._default_value.append(default)
        represented = frozenset(self._atom_value)
        # True in the translated state yet not represented: fixed by the translator as constants.
        self._constants = translated_atoms - represented - irrelevant
        self._represented = represented
        self._irrelevant = irrelevant  # may take any value: no operator left depends on them

    def state_for(self, atoms: frozenset[str]) -> list[int] | None:
        """The SAS initial state for these fluent facts, or None when the task cannot express it."""
        if not self._constants <= atoms:
            return None
        unrepresented = atoms - self._represented - self._irrelevant
        if not unrepresented <= self._constants:
            return None
        state = list(self.init)  # derived variables keep their default
        for var, derived in enumerate(self.derived):
            if not derived:
                state[var] = None
        for atom in atoms & self._represented:
            var, value = self._atom_value[atom]
            if state[var] is not None:
                return None  # two facts of one mutex group
            state[var] = value
        for var, value in enumerate(state):
            if value is None:
                if self._default_value[var] is None:
                    return None
                state[var] = self._default_value[var]
        return state

    def text(self, state: list[int]) -> str:
        return self.sas.with_init(state)

    def after(self, state: list[int], operator_name: str) -> list[int] | None:
        """The state one operator leads to (derived variables left as they are), or None if unknown."""
        operator = self.sas.by_name.get(operator_name)
        if operator is None:
            return None
        if any(self.derived[cvar] for effect in operator.effects for cvar, _ in effect.conditions):
            return None  # would need the axioms evaluated
        return successor(state, operator)

    def cost(self, operator_name: str) -> int | None:
        operator = self.sas.by_name.get(operator_name)
        return operator.cost if operator else None
