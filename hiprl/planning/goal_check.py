"""Whether a problem's goal already holds in its initial state, decided without a planner.

A controller that replans after every change asks, at the end of each of its
runs, for a plan from a state where the goal already holds: an empty plan. A
planner answers that only after translating (grounding) the whole task, which
costs as much as a real plan. The goal can instead be evaluated on the initial
state directly, under PDDL's closed-world semantics: a fact not listed in
`:init` is false.

`goal_holds_initially` answers True or False only when the answer is certain:
it gives None (let the planner decide) for goals over derived predicates or
numbers, predicates or types the domain does not declare, and any construct
it does not read. Texts are normalised ones (`hiprl.planning.pddl`): lower
case, sections in order.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Iterable

from hiprl.planning.pddl import typed_names
from hiprl.planning.sexpr import Atom, PddlError, SExpr, SList, parse

#: One fact of `:init`: a numeric assignment `(= (f a b) 3)` whole, or an atom.
INIT_FACT = re.compile(r"\(\s*=\s*\([^()]*\)\s*[^()\s]+\s*\)|\([^()]*\)")
_QUANTIFIERS = ("forall", "exists")


class _Undecided(Exception):
    """The goal uses something whose truth the initial state alone does not settle here."""


@functools.lru_cache(maxsize=8)
def _domain_facts(domain: str) -> tuple[dict[str, str], dict[str, str], frozenset[str]] | None:
    """(type -> parent type, constant -> type, predicates whose truth the init lists), or None
    when the domain cannot be read this simply."""
    try:
        root = parse(domain, "<domain>")
    except PddlError:
        return None
    parents: dict[str, str] = {}
    constants: dict[str, str] = {}
    predicates: set[str] = set()
    derived: set[str] = set()
    for block in root[2:]:
        if not isinstance(block, SList):
            continue
        head = block.head()
        if head == ":types":
            if any(isinstance(item, SList) for item in block[1:]):
                return None  # (either ...) types
            parents.update(_typed(block[1:]))
        elif head == ":constants":
            constants.update(_typed(block[1:]))
        elif head == ":predicates":
            predicates.update(p.head() for p in block[1:] if isinstance(p, SList) and p.head())
        elif head == ":derived" and len(block) > 1 and isinstance(block[1], SList):
            derived.add(block[1].head())
    return parents, constants, frozenset(predicates - derived)


def _typed(items: Iterable[SExpr]) -> dict[str, str]:
    """name -> type of a typed list's atoms (`object` where no type is given)."""
    return dict(typed_names([item.text for item in items if isinstance(item, Atom)]))


def _section(text: str, key: str) -> str | None:
    """The text of the `(key ...)` section, parentheses balanced, or None."""
    start = text.find(f"({key}")
    if start < 0:
        return None
    depth = 0
    for index in range(start, len(text)):
        if text[index] == "(":
            depth += 1
        elif text[index] == ")":
            depth -= 1
            if depth == 0:
                return text[start : index + 1]
    return None


def goal_holds_initially(domain: str, problem: str) -> bool | None:
    """True or False when the goal's truth in the initial state is certain; None otherwise."""
    facts = _domain_facts(domain)
    # A normalised problem's sections come in order, so :init ends where :goal starts: no need to
    # match the parentheses of its thousands of facts.
    init_start, goal_start = problem.find("(:init"), problem.find("(:goal")
    goal_text = _section(problem, ":goal")
    if facts is None or goal_text is None or not 0 <= init_start < goal_start:
        return None
    parents, constants, predicates = facts
    objects_text = _section(problem, ":objects")
    try:
        goal = parse(goal_text, "<goal>")
        declared = dict(constants)
        if objects_text is not None:
            declared.update(_typed(parse(objects_text, "<objects>")[1:]))
    except PddlError:
        return None
    init_text = problem[init_start + len("(:init") : goal_start]
    if len(goal) != 2 or "(not" in init_text:
        return None
    init = {tuple(fact[1:-1].split()) for fact in INIT_FACT.findall(init_text)
            if not fact.startswith("(=")}
    evaluator = _Evaluator(init, declared, parents, predicates)
    try:
        return evaluator.holds(goal[1], {})
    except _Undecided:
        return None


class _Evaluator:
    def __init__(self, init: set[tuple[str, ...]], objects: dict[str, str], parents: dict[str, str],
                 predicates: frozenset[str]):
        self.init, self.objects, self.parents, self.predicates = init, objects, parents, predicates
        self._of_type: dict[str, list[str]] = {}

    def holds(self, formula: SExpr, binding: dict[str, str]) -> bool:
        if not isinstance(formula, SList) or not formula or not isinstance(formula[0], Atom):
            raise _Undecided
        head, args = formula[0].text, formula[1:]
        if head == "and":
            return all(self.holds(part, binding) for part in args)
        if head == "or":
            return any(self.holds(part, binding) for part in args)
        if head == "not" and len(args) == 1:
            return not self.holds(args[0], binding)
        if head == "imply" and len(args) == 2:
            return not self.holds(args[0], binding) or self.holds(args[1], binding)
        if head in _QUANTIFIERS and len(args) == 2 and isinstance(args[0], SList):
            variables = list(_typed(args[0]).items())
            combine = all if head == "forall" else any
            return combine(self.holds(args[1], extended) for extended in self._bindings(variables, binding))
        if any(isinstance(arg, SList) for arg in args):
            raise _Undecided  # numeric comparisons and anything else with nested terms
        values = tuple(self._value(arg.text, binding) for arg in args)
        if head == "=" and len(values) == 2:
            return values[0] == values[1]
        if head not in self.predicates:
            raise _Undecided  # derived, or not declared: the planner's to judge
        return (head, *values) in self.init

    def _value(self, term: str, binding: dict[str, str]) -> str:
        if term.startswith("?"):
            if term not in binding:
                raise _Undecided  # a free variable
            return binding[term]
        return term

    def _bindings(self, variables: list[tuple[str, str]], binding: dict[str, str]):
        if not variables:
            yield binding
            return
        (name, type_name), rest = variables[0], variables[1:]
        for obj in self._objects_of(type_name):
            yield from self._bindings(rest, {**binding, name: obj})

    def _objects_of(self, type_name: str) -> list[str]:
        if type_name not in self._of_type:
            if type_name != "object" and type_name not in self.parents:
                raise _Undecided
            self._of_type[type_name] = [obj for obj, declared in self.objects.items()
                                        if self._is_subtype(declared, type_name)]
        return self._of_type[type_name]

    def _is_subtype(self, type_name: str, ancestor: str) -> bool:
        seen = set()
        while type_name not in seen:
            if type_name == ancestor:
                return True
            seen.add(type_name)
            type_name = self.parents.get(type_name, "object")
        return ancestor == "object"
