"""Reading PDDL domains and problems, and normalising the Metric-FF dialect in one place.

The paper's domain was written for Metric-FF: its cost function is called
`totalCost`, it declares no `:action-costs`, it names a type `object` (the root
type every PDDL object already has) and it relies on Metric-FF reading loose
files. Backends such as Fast Downward read only standard PDDL with action
costs, so every text goes through `normalise_domain` / `normalise_problem`
before a planner sees it:

- atoms are lower-cased (PDDL is case-insensitive) and comments dropped;
- a zero-argument cost function spelled `totalCost`, `total_cost`, ... becomes
  `total-cost`, and `:action-costs` is declared;
- a declared type `object` is dropped (it is the root type anyway);
- requirements a domain uses but does not declare are added, Metric-FF's
  `:fluents` / `:numeric-fluents` are replaced by `:action-costs` when the only
  numbers are costs;
- sections are put in the order the PDDL BNF gives;
- a problem that initialises the cost but has no metric gets
  `(:metric minimize (total-cost))`, and one with a metric gets `(= (total-cost) 0)`.

What cannot be read fails with a `PddlError` naming file, line and construct.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path

from hiprl.planning.sexpr import Atom, PddlError, SExpr, SList, parse, to_text
from hiprl.resources import DOMAINS_DIR

DOMAIN_PATH = DOMAINS_DIR / "qa_vsp_task.pddl"
COST_FUNCTION = "total-cost"
_COST_SPELLINGS = frozenset({"totalcost", "total_cost", "total-cost"})

_DOMAIN_SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions")
_DOMAIN_BODIES = (":action", ":derived")
_PROBLEM_SECTIONS = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric")
_ACTION_KEYS = (":parameters", ":precondition", ":effect")

#: What :adl already promises.
_ADL_PARTS = (
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":disjunctive-preconditions",
    ":equality",
    ":existential-preconditions",
    ":universal-preconditions",
    ":quantified-preconditions",
    ":conditional-effects",
)
_ADL_COVERS = frozenset(_ADL_PARTS)
_STANDARD_REQUIREMENTS = (*_ADL_PARTS, ":adl", ":derived-predicates", ":action-costs", ":negation")
#: Metric-FF domains declare these for their cost function alone.
_NUMERIC_REQUIREMENTS = frozenset({":fluents", ":numeric-fluents"})
_CONDITION_REQUIREMENTS = {
    "not": ":negative-preconditions",
    "or": ":disjunctive-preconditions",
    "imply": ":disjunctive-preconditions",
    "exists": ":existential-preconditions",
    "forall": ":universal-preconditions",
    "=": ":equality",
}
_EFFECT_REQUIREMENTS = {"when": ":conditional-effects", "forall": ":conditional-effects"}


def read_text(path_or_text: str | Path) -> tuple[str, str]:
    """(text, source name): a string holding '(' is PDDL text, anything else a file path."""
    if isinstance(path_or_text, str) and "(" in path_or_text:
        return path_or_text, "<text>"
    path = Path(path_or_text)
    try:
        return path.read_text(), str(path)
    except OSError as error:
        raise PddlError(str(path), None, f"cannot read file ({error.strerror})") from None


def load_domain(path_or_text: str | Path = DOMAIN_PATH) -> str:
    """The normalised text of a domain given as a file path or as PDDL text."""
    text, source = read_text(path_or_text)
    return normalise_domain(text, source)


def load_problem(path_or_text: str | Path) -> str:
    """The normalised text of a problem given as a file path or as PDDL text."""
    text, source = read_text(path_or_text)
    return normalise_problem(text, source)


@functools.lru_cache(maxsize=32)
def normalise_domain(text: str, source: str = "<domain>") -> str:
    root = parse(text, source)
    name = _header(root, "domain", source)
    sections, bodies = _split_sections(root[2:], _DOMAIN_SECTIONS, _DOMAIN_BODIES, source)
    for body in bodies:
        if body.head() == ":action":
            _check_action(body, source)
    renamed = _cost_spelling(sections.get(":functions"))
    if renamed:
        for block in [*sections.values(), *bodies]:
            _rename_atoms(block, renamed, COST_FUNCTION)
    if ":types" in sections:
        sections[":types"] = _without_root_type(sections[":types"])
    sections[":requirements"] = _requirements(
        sections.get(":requirements"), sections, bodies, has_cost=_has_cost(sections), source=source
    )
    ordered = [sections[key] for key in _DOMAIN_SECTIONS if key in sections]
    return _render(SList([Atom("define", 0), SList([Atom("domain", 0), Atom(name, 0)])]), ordered + bodies)


def normalise_problem(text: str, source: str = "<problem>") -> str:
    if _already_normal(text):
        return text.lower()
    root = parse(text, source)
    name = _header(root, "problem", source)
    sections, _ = _split_sections(root[2:], _PROBLEM_SECTIONS, (), source)
    for required in (":domain", ":init", ":goal"):
        if required not in sections:
            raise PddlError(source, root.line, f"problem has no ({required} ...) section")
    sections.pop(":requirements", None)  # a problem's requirements belong to its domain
    if ":objects" in sections:
        sections[":objects"] = _unique_objects(sections[":objects"], source)
    for block in sections.values():
        for spelling in _COST_SPELLINGS - {COST_FUNCTION}:
            _rename_atoms(block, spelling, COST_FUNCTION)
    init = sections[":init"]
    cost_initialised = any(_is_cost_assignment(fact) for fact in init[1:])
    if ":metric" not in sections and cost_initialised:
        sections[":metric"] = SList(
            [Atom(":metric", 0), Atom("minimize", 0), SList([Atom(COST_FUNCTION, 0)])]
        )
    if ":metric" in sections and not cost_initialised:
        init.append(SList([Atom("=", 0), SList([Atom(COST_FUNCTION, 0)]), Atom("0", 0)]))
    ordered = [sections[key] for key in _PROBLEM_SECTIONS if key in sections]
    return _render(SList([Atom("define", 0), SList([Atom("problem", 0), Atom(name, 0)])]), ordered)


_OTHER_COST_SPELLING = re.compile(r"\btotal_?cost\b", re.IGNORECASE)


def _already_normal(text: str) -> bool:
    """Whether a problem needs nothing but lower-casing: balanced, sections in order, standard
    cost function, metric and cost initialised. Checked with string searches only, so that
    problems written fresh at every replanning step (by hiprl's writer) cost nothing to normalise."""
    lowered = text.lower()
    if ";" in lowered or text.count("(") != text.count(")") or _OTHER_COST_SPELLING.search(lowered):
        return False
    starts = [lowered.find(f"({key}") for key in (":domain", ":objects", ":init", ":goal", ":metric")]
    if not (
        min(starts) >= 0
        and starts == sorted(starts)
        and "(:requirements" not in lowered
        and "(= (total-cost) 0)" in lowered
    ):
        return False
    names = [
        name
        for name, _ in typed_names(
            lowered[starts[1] + len("(:objects") : lowered.find(")", starts[1])].split()
        )
    ]
    return len(names) == len(set(names))


def typed_names(tokens: list[str]) -> list[tuple[str, str]]:
    """(name, type) of a typed list "a b - t c" ("object" where no type is given)."""
    typed, pending, index = [], [], 0
    while index < len(tokens):
        if tokens[index] == "-" and index + 1 < len(tokens):
            typed += [(name, tokens[index + 1]) for name in pending]
            pending, index = [], index + 2
        else:
            pending.append(tokens[index])
            index += 1
    return typed + [(name, "object") for name in pending]


def _unique_objects(objects: SList, source: str) -> SList:
    """The :objects section with each object once. Metric-FF accepts an object declared twice (as
    problems generated by other embodied-AI projects have it); Fast Downward's translator does
    not. Declared twice with two different types is an error."""
    if any(isinstance(item, SList) for item in objects[1:]):
        return objects  # e.g. (either ...) types: left for the planner to judge
    seen: dict[str, str] = {}
    for name, type_name in typed_names([atom.text for atom in objects[1:]]):
        if seen.setdefault(name, type_name) != type_name:
            raise PddlError(
                source, objects.line, f"object {name} declared as both {seen[name]} and {type_name}"
            )
    line = objects.line
    result = SList([objects[0]], line=line)
    for name, type_name in seen.items():
        if type_name != "object":
            result.extend([Atom(name, line), Atom("-", line), Atom(type_name, line)])
    result.extend(Atom(name, line) for name, type_name in seen.items() if type_name == "object")  # untyped last
    return result


def _render(header: SList, blocks: list[SList]) -> str:
    body = "\n".join("  " + to_text(block, indent=2) for block in blocks)
    return f"{to_text(header)[:-1]}\n{body}\n)\n"


def _header(root: SList, kind: str, source: str) -> str:
    if root.head() != "define":
        raise PddlError(source, root.line, f"expected '(define ({kind} NAME) ...)'")
    if (
        len(root) < 2
        or not isinstance(root[1], SList)
        or root[1].head() != kind
        or len(root[1]) != 2
        or not isinstance(root[1][1], Atom)
    ):
        raise PddlError(source, root.line, f"expected '({kind} NAME)' after 'define'")
    return root[1][1].text


def _split_sections(
    blocks: list[SExpr], sections: tuple[str, ...], bodies: tuple[str, ...], source: str
) -> tuple[dict[str, SList], list[SList]]:
    """Named sections (each at most once) and, in their order, action/axiom bodies."""
    found: dict[str, SList] = {}
    found_bodies: list[SList] = []
    for block in blocks:
        if not isinstance(block, SList) or block.head() is None:
            line = block.line if isinstance(block, (Atom, SList)) else None
            raise PddlError(source, line, f"expected a '(:section ...)' block, got {_flat_short(block)}")
        key = block.head()
        if key in bodies:
            found_bodies.append(block)
        elif key in sections:
            if key in found:
                raise PddlError(source, block.line, f"second ({key} ...) section")
            found[key] = block
        else:
            raise PddlError(source, block.line, f"unsupported construct ({key} ...)")
    return found, found_bodies


def _check_action(action: SList, source: str) -> None:
    if len(action) < 2 or not isinstance(action[1], Atom):
        raise PddlError(source, action.line, "(:action ...) without a name")
    items = action[2:]
    for key, _ in zip(items[::2], items[1::2]):
        if not isinstance(key, Atom) or key.text not in _ACTION_KEYS:
            raise PddlError(
                source,
                getattr(key, "line", action.line),
                f"unsupported construct {_flat_short(key)} in action {action[1].text}",
            )
    if len(items) % 2:
        raise PddlError(source, action.line, f"action {action[1].text}: a key without a value")


def _cost_spelling(functions: SList | None) -> str | None:
    """The cost function's spelling when it is not already `total-cost`."""
    for declaration in (functions or [])[1:]:
        if isinstance(declaration, SList) and len(declaration) == 1:
            spelling = declaration.head()
            if spelling in _COST_SPELLINGS and spelling != COST_FUNCTION:
                return spelling
    return None


def _has_cost(sections: dict[str, SList]) -> bool:
    return any(
        isinstance(d, SList) and d.head() == COST_FUNCTION and len(d) == 1
        for d in sections.get(":functions", [])[1:]
    )


def _rename_atoms(expr: SExpr, old: str, new: str) -> None:
    for index, item in enumerate(expr):
        if isinstance(item, SList):
            _rename_atoms(item, old, new)
        elif item.text == old:
            expr[index] = Atom(new, item.line)


def _without_root_type(types: SList) -> SList:
    """The :types section without a declaration of `object` (the implicit root)."""
    kept = SList([types[0]], line=types.line)
    group: list[Atom] = []
    items = list(types[1:])
    index = 0
    while index < len(items):
        item = items[index]
        if item.text == "-" and index + 1 < len(items):
            parent = items[index + 1]
            names = [a for a in group if not (a.text == "object" and parent.text == "object")]
            if names:
                kept.extend([*names, item, parent])
            group = []
            index += 2
            continue
        group.append(item)
        index += 1
    kept.extend(a for a in group if a.text != "object")
    return kept


def _requirements(
    declared: SList | None, sections: dict[str, SList], bodies: list[SList], has_cost: bool, source: str
) -> SList:
    names: list[str] = []
    for item in (declared or [])[1:]:
        text = item.text if isinstance(item, Atom) else None
        if text in _NUMERIC_REQUIREMENTS:
            continue
        if text not in _STANDARD_REQUIREMENTS:
            raise PddlError(source, item.line, f"unsupported requirement {_flat_short(item)}")
        names.append(text)
    needed = set(_used_requirements(sections, bodies))
    if has_cost:
        needed.add(":action-costs")
    if ":adl" in names:
        needed -= _ADL_COVERS
    names += sorted(needed - set(names))
    line = declared.line if declared is not None else 0
    return SList([Atom(":requirements", line), *(Atom(n, line) for n in names or [":strips"])], line=line)


def _used_requirements(sections: dict[str, SList], bodies: list[SList]):
    if ":types" in sections:
        yield ":typing"
    for body in bodies:
        if body.head() == ":derived":
            yield ":derived-predicates"
            yield from _keywords(body[2:], _CONDITION_REQUIREMENTS)
            continue
        items = body[2:]
        for key, value in zip(items[::2], items[1::2]):
            if key.text == ":precondition":
                yield from _keywords([value], _CONDITION_REQUIREMENTS)
            elif key.text == ":effect":
                yield from _keywords([value], _EFFECT_REQUIREMENTS)


def _keywords(exprs, table: dict[str, str]):
    for expr in exprs:
        if isinstance(expr, SList):
            if expr.head() in table:
                yield table[expr.head()]
            yield from _keywords(expr[1:], table)


def _is_cost_assignment(fact: SExpr) -> bool:
    return (
        isinstance(fact, SList)
        and fact.head() == "="
        and len(fact) == 3
        and isinstance(fact[1], SList)
        and fact[1].head() == COST_FUNCTION
    )


def _flat_short(expr: SExpr) -> str:
    text = to_text(expr, width=10**9)
    return repr(text if len(text) <= 40 else text[:37] + "...")
