"""Python source to a syntax tree, one thread at a time.

``labkit grade`` reads submissions on one thread per job, and CPython 3.11 keeps the
recursion counter of its converter from the parser's tree to :mod:`ast` objects per
interpreter, not per thread: two threads inside :func:`ast.parse` at once can end one of
them with ``SystemError: AST constructor recursion depth mismatch``, and the submission
being read would be left ungraded for that run. Every parse labkit's grading makes goes
through :func:`parse`, which holds one lock while it parses (a cell is capped in size, so
the wait is short).
"""

from __future__ import annotations

import ast
import threading

__all__ = ["parse"]

_PARSING = threading.Lock()


def parse(source: str) -> ast.Module:
    """Return the syntax tree of `source`, as :func:`ast.parse` does, one thread at a time.

    Parameters
    ----------
    source : str
        Python source: a notebook cell or a hidden-tests cell.

    Returns
    -------
    ast.Module
        The tree; :func:`ast.parse`'s errors (``SyntaxError``, ``ValueError``,
        ``RecursionError``, ``MemoryError``) pass through unchanged.

    Examples
    --------
    >>> type(parse("x = 1").body[0]).__name__
    'Assign'
    """
    with _PARSING:
        return ast.parse(source)
