"""Goal relevance on the lifted domain: the actions and effects a problem's goal can need.

A predicate is relevant when the goal names it, when a derived predicate that is relevant
names it in its body, or when a precondition, or the condition of an effect, names it in an
action that changes a relevant predicate. Effects on the other predicates never enable a
relevant action nor touch the goal, so taking them out, and the actions left with no effect
on a relevant predicate, keeps every plan's relevant part a plan of the same or lower cost,
and a plan of the pruned domain is a plan of the whole one.

Fast Downward's translator finds the same on the ground task, but only after grounding
everything: in the paper's domain an IQA goal (receptacles checked) needs neither PickupObject
nor PutObject, and a VSP goal (an object in a receptacle) needs no `checked` effect, the
quantified one of every GotoLocation. Pruned before translation, an IQA task translates in
about 60% of the CPU time (a VSP task 85%) into the same SAS task, byte for byte
(tests/planning/test_relevance.py, benchmarks/planning/translation_cpu.md).

Domains this cannot reason about soundly (numeric conditions, which Fast Downward's
translator does not take either) are left as they are. The walk over actions' effects here
also tells a domain's fluents from its static predicates (`changed_predicates`), which
translation reuse keys on (backends/sas_reuse.py).
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass

from hiprl.planning.sexpr import Atom, SExpr, SList, parse, to_text

_CONNECTIVES = frozenset({"and", "or", "not", "imply", "forall", "exists", "when"})
_NUMERIC_EFFECTS = frozenset({"increase", "decrease", "assign", "scale-up", "scale-down"})
_COMPARISONS = frozenset({"<", ">", "<=", ">="})
_GOAL = re.compile(r"\(\s*:goal\b", re.IGNORECASE)
_TOKEN = re.compile(r"\(|\)|[^\s()]+")


@dataclass(frozen=True)
class RelevantDomain:
    """A domain cut down to what a goal can need (`text`, normalised PDDL), and the predicates
    cut away: whatever value their facts take, no action left depends on them."""

    text: str
    irrelevant_predicates: frozenset[str]


def relevant_domain(domain_text: str, problem_text: str) -> RelevantDomain:
    """The part of the normalised domain that `problem_text`'s goal can need."""
    return _relevant_domain(domain_text, _goal_text(problem_text))


@functools.lru_cache(maxsize=64)
def _relevant_domain(domain_text: str, goal_text: str | None) -> RelevantDomain:
    unchanged = RelevantDomain(domain_text, frozenset())
    if goal_text is None:
        return unchanged
    root = parse(domain_text, "<domain>")
    derived = [block for block in root[2:] if isinstance(block, SList) and block.head() == ":derived"]
    # Each action's precondition and basic effects, walked once.
    schemas = [(dict(_fields(action)).get(":precondition"), list(basic_effects(_effect_of(action))))
               for action in domain_actions(root)]
    goal = parse(goal_text, "<goal>")
    conditions = [goal, *(block[2] for block in derived if len(block) > 2)]
    conditions += [precondition for precondition, _ in schemas]
    conditions += [condition for _, effects in schemas for condition, _ in effects]
    if any(_is_numeric(condition) for condition in conditions):
        return unchanged

    relevant = set(_predicates(goal))
    changed = True
    while changed:
        before = len(relevant)
        for block in derived:
            if block[1].head() in relevant and len(block) > 2:
                relevant |= _predicates(block[2])
        for precondition, effects in schemas:
            needed = [condition for condition, literal in effects if effect_predicate(literal) in relevant]
            if needed:
                relevant |= _predicates(precondition)
                for condition in needed:
                    relevant |= _predicates(condition)
        changed = len(relevant) != before

    fluents = {effect_predicate(literal) for _, effects in schemas for _, literal in effects}
    irrelevant = frozenset(fluents - relevant - {None})
    if not irrelevant:
        return unchanged
    kept: list[SExpr] = []
    for block in root:
        if isinstance(block, SList) and block.head() == ":action":
            block = _pruned_action(block, relevant)
            if block is None:
                continue
        kept.append(block)
    return RelevantDomain(to_text(SList(kept)) + "\n", irrelevant)


def _goal_text(problem_text: str) -> str | None:
    """The goal formula of a problem, found without parsing its (long) initial state."""
    match = next((found for found in _GOAL.finditer(problem_text)  # not one in a comment
                  if ";" not in problem_text[problem_text.rfind("\n", 0, found.start()) + 1:found.start()]), None)
    if match is None:
        return None
    depth = 1
    start = match.end()
    for line_start, raw in _lines_from(problem_text, start):
        for token in _TOKEN.finditer(raw.split(";", 1)[0]):
            depth += {"(": 1, ")": -1}.get(token.group(), 0)
            if depth == 0:
                goal = problem_text[start:line_start + token.start()]
                return goal if goal.strip() else None
    return None


def _lines_from(text: str, start: int):
    while start < len(text):
        end = text.find("\n", start)
        end = len(text) if end < 0 else end
        yield start, text[start:end]
        start = end + 1


def domain_actions(root: SList) -> list[SList]:
    """The `(:action ...)` blocks of a parsed domain."""
    return [block for block in root[2:] if isinstance(block, SList) and block.head() == ":action"]


def _fields(action: SList) -> list[tuple[str, SExpr]]:
    items = action[2:]
    return [(key.text, value) for key, value in zip(items[::2], items[1::2]) if isinstance(key, Atom)]


def _effect_of(action: SList) -> SExpr | None:
    return dict(_fields(action)).get(":effect")


def basic_effects(effect: SExpr | None, condition: SExpr | None = None):
    """(condition or None, literal or numeric effect) for each basic effect of an action's
    effect, the conditions of nested `when`s joined."""
    if not isinstance(effect, SList) or not effect:
        return
    head = effect.head()
    if head == "and":
        for part in effect[1:]:
            yield from basic_effects(part, condition)
    elif head == "forall" and len(effect) > 2:
        yield from basic_effects(effect[2], condition)
    elif head == "when" and len(effect) > 2:
        joined = effect[1] if condition is None else SList([Atom("and", 0), condition, effect[1]])
        yield from basic_effects(effect[2], joined)
    else:
        yield condition, effect


def effect_predicate(literal: SList) -> str | None:
    """The predicate a basic effect changes; None for a numeric effect."""
    if literal.head() == "not" and len(literal) > 1 and isinstance(literal[1], SList):
        literal = literal[1]
    head = literal.head()
    return None if head in _NUMERIC_EFFECTS else head


@functools.lru_cache(maxsize=8)
def changed_predicates(domain_text: str) -> frozenset[str]:
    """The predicates some action's effect changes (the fluents); all others are static."""
    return frozenset(effect_predicate(literal) for action in domain_actions(parse(domain_text, "<domain>"))
                     for _, literal in basic_effects(_effect_of(action))) - {None}


def _predicates(expr: SExpr | None) -> set[str]:
    found: set[str] = set()
    if not isinstance(expr, SList) or not expr:
        return found
    head = expr.head()
    if head in ("forall", "exists"):
        return _predicates(expr[2]) if len(expr) > 2 else found
    if head in _CONNECTIVES:
        for part in expr[1:]:
            found |= _predicates(part)
        return found
    if head is not None and head != "=":
        found.add(head)
    return found


def _is_numeric(expr: SExpr | None) -> bool:
    """Whether a condition compares numbers (or functions), which this analysis does not follow."""
    if not isinstance(expr, SList) or not expr:
        return False
    head = expr.head()
    if head in _COMPARISONS or (head == "=" and any(isinstance(arg, SList) for arg in expr[1:])):
        return True
    if head in ("forall", "exists"):
        return len(expr) > 2 and _is_numeric(expr[2])
    return head in _CONNECTIVES and any(_is_numeric(part) for part in expr[1:])


def _pruned_action(action: SList, relevant: set[str]) -> SList | None:
    """The action with its effects on irrelevant predicates taken out; None when no effect on a
    relevant predicate is left."""
    fields = _fields(action)
    effect = dict(fields).get(":effect")
    pruned = _pruned_effect(effect, relevant)
    if pruned is None or not any(effect_predicate(literal) is not None for _, literal in basic_effects(pruned)):
        return None
    rebuilt = SList(action[:2], line=action.line)
    for key, value in fields:
        rebuilt.extend([Atom(key, 0), pruned if key == ":effect" else value])
    return rebuilt


def _pruned_effect(effect: SExpr | None, relevant: set[str]) -> SExpr | None:
    if not isinstance(effect, SList) or not effect:
        return effect
    head = effect.head()
    if head == "and":
        parts = [part for part in (_pruned_effect(part, relevant) for part in effect[1:]) if part is not None]
        return SList([effect[0], *parts]) if parts else None
    if head in ("forall", "when") and len(effect) > 2:
        inner = _pruned_effect(effect[2], relevant)
        return SList([effect[0], effect[1], inner]) if inner is not None else None
    predicate = effect_predicate(effect)
    return effect if predicate is None or predicate in relevant else None
