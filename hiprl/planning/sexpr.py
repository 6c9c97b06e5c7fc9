"""S-expressions with line numbers: the one reader behind every PDDL text hiprl accepts.

PDDL is case-insensitive, so atoms are lower-cased on reading; every list and
atom keeps the line it started on, so that errors can name it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass


class PddlError(ValueError):
    """A PDDL text that cannot be read; the message is one line naming source, line and construct."""

    def __init__(self, source: str, line: int | None, message: str):
        where = f"{source}:{line}" if line is not None else source
        super().__init__(f"{where}: {message}")


@dataclass(frozen=True)
class Atom:
    text: str
    line: int

    def __str__(self) -> str:
        return self.text


class SList(list):
    """A parenthesised list of atoms and lists, remembering the line of its '('."""

    def __init__(self, items=(), line: int = 0):
        super().__init__(items)
        self.line = line

    def head(self) -> str | None:
        """The first element's text when it is an atom (the keyword of a PDDL block)."""
        return self[0].text if self and isinstance(self[0], Atom) else None


SExpr = Atom | SList

_TOKEN = re.compile(r"\(|\)|[^\s()]+")


def parse(text: str, source: str) -> SList:
    """The single top-level list of `text`; ';' starts a comment to the end of the line."""
    stack: list[SList] = []
    top: list[SList] = []
    for line_no, raw_line in enumerate(text.splitlines(), start=1):
        for token in _TOKEN.findall(raw_line.split(";", 1)[0]):
            if token == "(":
                stack.append(SList(line=line_no))
            elif token == ")":
                if not stack:
                    raise PddlError(source, line_no, "unmatched ')'")
                done = stack.pop()
                (stack[-1] if stack else top).append(done)
            elif stack:
                stack[-1].append(Atom(token.lower(), line_no))
            else:
                raise PddlError(source, line_no, f"text {token!r} outside any parenthesised block")
    if stack:
        raise PddlError(source, stack[-1].line, "'(' is never closed")
    if len(top) != 1:
        raise PddlError(
            source,
            top[1].line if top else None,
            "expected exactly one top-level block" if top else "no PDDL block found",
        )
    return top[0]


def to_text(expr: SExpr, indent: int = 0, width: int = 100) -> str:
    """PDDL text of `expr`: short lists on one line, longer ones broken one element a line."""
    flat = _flat(expr)
    if isinstance(expr, Atom) or len(flat) + indent <= width:
        return flat
    pad = " " * (indent + 2)
    head, *rest = expr
    lines = [f"({to_text(head, indent + 1, width)}"]
    index = 0
    while index < len(rest):
        item = rest[index]
        if _is_key(item) and index + 1 < len(rest):  # ":key value" pairs share a line
            lines.append(f"{pad}{item.text} {to_text(rest[index + 1], indent + 3 + len(item.text), width)}")
            index += 2
        else:
            lines.append(pad + to_text(item, indent + 2, width))
            index += 1
    return "\n".join(lines) + ")"


def _is_key(expr: SExpr) -> bool:
    return isinstance(expr, Atom) and expr.text.startswith(":")


def _flat(expr: SExpr) -> str:
    if isinstance(expr, Atom):
        return expr.text
    return "(" + " ".join(_flat(item) for item in expr) + ")"
