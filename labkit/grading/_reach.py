"""In the notebook: whether a solution reaches labkit beyond its exercise's building blocks.

When graded, a solution's process holds nothing of labkit but the exercise's building
blocks (:mod:`labkit.grading.blocks`), so a solution that uses anything else of labkit
scores 0 there. ``labkit.check`` says so at once, naming what was used, from two looks:

* the cell's text (:func:`~labkit.grading.blocks.names_beyond_blocks`): every labkit
  name it imports or spells out;
* the calls (:func:`watch`): while the student's function runs, on its thread and on
  any thread it starts, a profile hook notes each call that enters labkit's code from
  outside it (from the student's code, or labkit's function given as the answer), except
  a building block; what a block calls inside labkit is its own business.

labkit's grading code (this package) neither counts as a use nor as "inside labkit".
"""

from __future__ import annotations

import inspect
import linecache
import os
import sys
import textwrap
import threading
import types
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from labkit.grading.blocks import names_beyond_blocks, resolve

__all__ = ["cell_source", "uses_beyond_blocks", "watch"]

_LABKIT = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.sep
_GRADING = os.path.dirname(os.path.abspath(__file__)) + os.sep
_NOT_A_USE = frozenset({"<module>", "__getattr__", "__dir__"})


def cell_source(func: Any) -> str:
    """Return the text of the cell (or file) that defined `func`; empty when unknown.

    It is read from Python's line cache, where IPython keeps every cell.
    """
    code = getattr(func, "__code__", None)
    filename = getattr(code, "co_filename", None)
    if not filename:
        return ""
    return "".join(linecache.getlines(filename))


def _is_cell(filename: str) -> bool:
    """Whether `filename` is a notebook cell's (IPython names each cell's code so)."""
    return "ipykernel_" in filename or filename.startswith("<ipython-input")


def _names_used(code: Any) -> set[str]:
    names = set(code.co_names)
    for constant in code.co_consts:
        if hasattr(constant, "co_names"):
            names |= _names_used(constant)
    return names


def uses_beyond_blocks(func: Any, blocks: Sequence[str]) -> list[str]:
    """List the labkit names `func` uses beyond `blocks`, as its code spells them.

    For a function defined in a notebook cell, the whole cell is read: the grader runs
    the whole cell. For one defined in a file, its own source and the globals it uses.
    """
    code = getattr(func, "__code__", None)
    if code is None:
        return []
    bound: dict[str, str] = {}
    found: list[str] = []
    for name in sorted(_names_used(code)):
        value = getattr(func, "__globals__", {}).get(name)
        if isinstance(value, types.ModuleType) and value.__name__.split(".")[0] == "labkit":
            bound[name] = value.__name__
        elif callable(value) and str(getattr(value, "__module__", "")).split(".")[0] == \
                "labkit":
            path = f"{value.__module__}.{getattr(value, '__qualname__', name)}"
            if not any(resolve(b) is value for b in blocks):
                found.append(path)
    if _is_cell(code.co_filename):
        text = cell_source(func)
    else:
        try:
            text = textwrap.dedent(inspect.getsource(func))
        except (OSError, TypeError):
            text = ""
    return found + [n for n in names_beyond_blocks(text, blocks, bound) if n not in found]


def _in_labkit(filename: str) -> bool:
    return filename.startswith(_LABKIT) and not filename.startswith(_GRADING)


@contextmanager
def watch(blocks: Sequence[str], entry: Callable[..., Any]) -> Iterator[list[str]]:
    """While the block runs, note every call into labkit beyond `blocks`.

    `entry` is the function that calls the student's (its frame counts as outside
    labkit). Yields the list of names met (``module.qualname``), in order, once each.
    """
    allowed = set()
    for block in blocks:
        function: Any = resolve(block)
        while function is not None and hasattr(function, "__code__"):
            allowed.add(function.__code__)
            function = getattr(function, "__wrapped__", None)
    entry_code = getattr(entry, "__code__", None)
    met: list[str] = []

    def hook(frame: Any, event: str, arg: Any) -> None:
        if event != "call":
            return
        code = frame.f_code
        if not _in_labkit(code.co_filename) or code in allowed or code.co_name in _NOT_A_USE:
            return
        caller = frame.f_back
        if caller is not None and caller.f_code is not entry_code and \
                _in_labkit(caller.f_code.co_filename):
            return  # labkit calling itself: inside a building block, or a demo
        qualname = getattr(code, "co_qualname", code.co_name)
        name = f"{frame.f_globals.get('__name__', '?')}.{qualname}"
        if name not in met:
            met.append(name)

    previous, previous_threads = sys.getprofile(), threading.getprofile()
    sys.setprofile(hook)
    threading.setprofile(hook)
    try:
        yield met
    finally:
        sys.setprofile(previous)
        threading.setprofile(previous_threads)
