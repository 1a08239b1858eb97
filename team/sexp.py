"""Generic S-expression reader: text -> nested lists of atom strings (quoted strings keep their quotes).

Used for the rarely sent server messages and as the slow, obviously-correct baseline of the fast parsers.
"""

from __future__ import annotations

import re

_TOKEN = re.compile(r'\(|\)|"[^"]*"|[^\s()"]+|"')

Sexp = str | list["Sexp"]


class SexpError(ValueError):
    """The text is not one balanced S-expression."""


def tokenize(text: str) -> list[str]:
    """Tokens of ``text``: "(", ")", quoted strings (with quotes) and bare atoms; whitespace dropped."""
    return _TOKEN.findall(text)


def read(text: str) -> list[Sexp]:
    """Parse exactly one parenthesised expression; SexpError on imbalance, stray quotes or trailing text."""
    tokens = _TOKEN.findall(text)
    if not tokens or tokens[0] != "(":
        raise SexpError("does not start with '('")
    stack: list[list[Sexp]] = []
    root: list[Sexp] | None = None
    for tok in tokens:
        if tok == "(":
            if root is not None:
                raise SexpError("text after the closing ')'")
            new: list[Sexp] = []
            if stack:
                stack[-1].append(new)
            stack.append(new)
        elif tok == ")":
            if not stack:
                raise SexpError("unbalanced ')'")
            done = stack.pop()
            if not stack:
                root = done
        elif tok == '"':
            raise SexpError("unterminated string")
        else:
            if not stack:
                raise SexpError(f"atom {tok!r} outside the expression")
            stack[-1].append(tok)
    if stack:
        raise SexpError("missing ')'")
    assert root is not None
    return root


def unquote(atom: str) -> str:
    """``"abc"`` -> ``abc``; bare atoms unchanged."""
    if len(atom) >= 2 and atom[0] == '"' and atom[-1] == '"':
        return atom[1:-1]
    return atom


def dumps(expr: Sexp) -> str:
    """Serialise back to text (single spaces), for error messages and raw arguments."""
    if isinstance(expr, str):
        return expr
    return "(" + " ".join(dumps(e) for e in expr) + ")"
