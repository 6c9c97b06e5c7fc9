"""Goal templates: plain PDDL `(:goal ...)` files in domains/goals/ with named placeholders.

A placeholder is a name in braces, `{object_type}`, `{receptacle_type}` or
`{subject_type}`; it is replaced by the PDDL constant of the class it is bound to
(`object_type="Mug"` gives `mugtype`, the problem writer's constant for the Mug
otype). `subject_type` is any class of the vocabulary, object or receptacle: what an
EQA question is about. Everything else in the file is PDDL; `;` starts a comment. A
file that does not parse, or that uses a placeholder this module does not know,
fails in one line naming it; so does a binding to a class outside the vocabulary.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from hiprl.ontology import IQUAD, Vocabulary
from hiprl.planning.sexpr import PddlError, parse
from hiprl.resources import DOMAINS_DIR

GOALS_DIR = DOMAINS_DIR / "goals"

#: Placeholder name -> the classes of a vocabulary it may be bound to.
PLACEHOLDERS: dict[str, Callable[[Vocabulary], tuple[str, ...]]] = {
    "object_type": lambda vocabulary: vocabulary.object_classes,
    "receptacle_type": lambda vocabulary: vocabulary.receptacle_classes,
    "subject_type": lambda vocabulary: vocabulary.classes,
}

_PLACEHOLDER = re.compile(r"\{([^{}\s]*)\}")


def type_constant(class_name: str) -> str:
    """The PDDL constant naming an object or receptacle class (the appendix's `MugType`)."""
    return f"{class_name}type".lower()


@dataclass(frozen=True)
class GoalTemplate:
    name: str
    text: str
    source: str
    placeholders: frozenset[str]

    @classmethod
    def from_text(cls, text: str, source: str = "<goal>", name: str = "goal") -> GoalTemplate:
        used = set()
        for line_no, line in enumerate(text.splitlines(), start=1):
            code = line.split(";", 1)[0]
            for match in _PLACEHOLDER.finditer(code):
                if match.group(1) not in PLACEHOLDERS:
                    raise PddlError(
                        source,
                        line_no,
                        f"unknown placeholder {match.group(0)} "
                        f"(known: {', '.join('{%s}' % p for p in PLACEHOLDERS)})",
                    )
                used.add(match.group(1))
            if "{" in _PLACEHOLDER.sub("", code) or "}" in _PLACEHOLDER.sub("", code):
                raise PddlError(
                    source, line_no, "unbalanced '{' or '}' (placeholders look like {object_type})"
                )
        goal = parse(_PLACEHOLDER.sub("placeholder", text), source)
        if goal.head() != ":goal" or len(goal) != 2:
            raise PddlError(source, goal.line, "a goal template holds exactly one '(:goal CONDITION)'")
        return cls(name=name, text=text, source=source, placeholders=frozenset(used))

    def render(self, vocabulary: Vocabulary = IQUAD, **bindings: str) -> str:
        """The `(:goal ...)` text with every placeholder replaced by its class's constant."""
        missing = self.placeholders - bindings.keys()
        if missing:
            raise ValueError(f"{self.source}: goal needs {', '.join(sorted(missing))}")
        for key, value in bindings.items():
            classes_of = PLACEHOLDERS.get(key)
            if classes_of is None:
                raise ValueError(
                    f"{self.source}: unknown goal binding {key!r} (known: {', '.join(PLACEHOLDERS)})"
                )
            allowed = classes_of(vocabulary)
            if value not in allowed:
                raise ValueError(f"{self.source}: {key}={value!r} is not one of {', '.join(allowed)}")
        code = "\n".join(line.split(";", 1)[0].rstrip() for line in self.text.splitlines())
        return _PLACEHOLDER.sub(lambda m: type_constant(bindings[m.group(1)]), code).strip()


def available_goals() -> tuple[str, ...]:
    return tuple(sorted(p.stem for p in GOALS_DIR.glob("*.pddl")))


def load_goal(name_or_path: str | Path) -> GoalTemplate:
    """A template by name (a file in domains/goals/, e.g. "iqa_existence") or by path."""
    path = Path(name_or_path)
    if not path.suffix and not path.exists():
        path = GOALS_DIR / f"{name_or_path}.pddl"
        if not path.exists():
            raise ValueError(
                f"unknown goal template {str(name_or_path)!r} (available: {', '.join(available_goals())})"
            )
    try:
        text = path.read_text()
    except OSError as error:
        raise PddlError(str(path), None, f"cannot read goal template ({error.strerror})") from None
    return GoalTemplate.from_text(text, source=str(path), name=path.stem)
