r"""Building blocks: the only part of labkit a solution may use while it is graded.

Every exercise's reference ships in labkit, so a graded solution must not reach labkit
at all, except for the functions its exercise declares as building blocks
(:attr:`~labkit.grading.Exercise.blocks`, e.g. ``sample_cube`` builds on
``labkit.envmap.cube_face_uv``). This module is that rule in three places:

* in the grader's sandboxed child, :func:`install_stand_in` replaces every ``labkit``
  module by a stand-in package that holds the declared blocks only, each a function
  that asks the grader to compute it (the child holds no labkit code that could);
  any other ``import labkit...`` fails with an error that says so;
* in the trusted grader, :func:`resolve` finds the real function a block names;
* in the notebook, :func:`names_beyond_blocks` reads a cell's syntax tree for labkit
  names beyond the blocks, so ``labkit.check`` can say at once what grading will refuse.

This module imports only the standard library: the fork server loads it before forking.

Examples
--------
>>> names_beyond_blocks("from labkit.envmap import reflect, cube_face_uv",
...                     ("labkit.envmap.cube_face_uv",))
['labkit.envmap.reflect']
>>> names_beyond_blocks("import numpy as np\ndef f(x):\n    return np.abs(x)", ())
[]
"""

from __future__ import annotations

import ast
import builtins
import importlib
import importlib.abc
import importlib.machinery
import sys
import types
from collections.abc import Callable, Iterable, Sequence
from typing import Any

__all__ = ["BlockError", "install_stand_in", "names_beyond_blocks", "resolve"]


class BlockError(ImportError):
    """A graded solution reached for a part of labkit that is not a building block."""


def resolve(block: str) -> Callable[..., Any]:
    """Find the function the building block `block` names.

    `block` is a dotted path such as ``"labkit.envmap.cube_face_uv"``.

    Raises
    ------
    ValueError
        When `block` names no function of an importable module.
    """
    module_name, _, name = block.rpartition(".")
    try:
        function = getattr(importlib.import_module(module_name), name)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"building block {block!r} names nothing importable ({exc})") from None
    if not callable(function):
        raise ValueError(f"building block {block!r} must be a function; got "
                         f"{type(function).__name__}")
    return function


def _dotted(node: ast.AST) -> str | None:
    """``a.b.c`` for an attribute chain on a name, else None."""
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        return ".".join([node.id, *reversed(parts)])
    return None


def names_beyond_blocks(source: str, blocks: Sequence[str],
                        bound: dict[str, str] | None = None) -> list[str]:
    """List the labkit names `source` uses that are not among `blocks`, as spelt there.

    It reads imports (``import labkit.x``, ``from labkit.x import y``) and attribute
    chains on a name bound to labkit (``labkit.envmap.reflect``). A name that imports a
    package holding a block (``import labkit.envmap`` for ``labkit.envmap.cube_face_uv``)
    is allowed; its other attributes used in `source` are not. `bound` maps names
    defined outside `source` to the labkit path they stand for. Source that does not
    parse gives ``[]`` (its syntax error is reported elsewhere).
    """
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return []
    allowed = set(blocks)
    packages = {b.rsplit(".", i)[0] for b in blocks for i in range(1, b.count(".") + 1)}
    found: dict[str, None] = {}
    bound = dict(bound or {})  # local name -> the labkit path it stands for

    def use(path: str) -> None:
        if path not in allowed and path not in packages and not any(
                path.startswith(b + ".") for b in allowed):
            found.setdefault(path)

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == "labkit" or alias.name.startswith("labkit."):
                    use(alias.name)
                    bound[alias.asname or alias.name.split(".")[0]] = \
                        alias.name if alias.asname else "labkit"
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and (
                node.module == "labkit" or node.module.startswith("labkit.")):
            for alias in node.names:
                path = f"{node.module}.{alias.name}"
                use(path)
                bound[alias.asname or alias.name] = path
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and not isinstance(getattr(node, "_parent", None),
                                                               ast.Attribute):
            dotted = _dotted(node)
            head = dotted.partition(".")[0] if dotted else ""
            if dotted and head in bound:
                use(bound[head] + dotted[len(head):])
        for child in ast.iter_child_nodes(node):
            child._parent = node  # type: ignore[attr-defined]  # typeshed: no extra attrs on ast nodes
    return [name for name in found
            if not any(other != name and other.startswith(name + ".") for other in found)]


# -- the child's stand-in labkit --------------------------------------------------------

def _exception(text: Any) -> BaseException:
    """Rebuild the exception a block raised in the grader from ``"Name: message"``."""
    text = str(text)
    name, _, message = text.partition(": ")
    kind = getattr(builtins, name, None)
    if not (isinstance(kind, type) and issubclass(kind, Exception)):
        kind, message = RuntimeError, text
    return kind(message)


class _StandIn(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Serves the stand-in modules and refuses every other ``labkit`` import."""

    def __init__(self, modules: dict[str, types.ModuleType], refusal: str) -> None:
        self.modules = modules
        self.refusal = refusal

    def find_spec(self, fullname: str, path: Any = None, target: Any = None) -> Any:
        if fullname != "labkit" and not fullname.startswith("labkit."):
            return None
        if fullname not in self.modules:
            raise BlockError(f"{fullname} {self.refusal}", name=fullname)
        return importlib.machinery.ModuleSpec(fullname, self, is_package=True)

    def create_module(self, spec: Any) -> types.ModuleType:
        return self.modules[spec.name]

    def exec_module(self, module: types.ModuleType) -> None:
        return None


def install_stand_in(blocks: Iterable[str], call: Callable[[str, tuple, dict], Any], *,
                     graded: str) -> None:
    """Replace labkit, in this process, by a package that holds only `blocks`.

    Each block becomes a function that returns ``call(block, args, kwargs)`` (the grader
    computes it); `call` returns ``("ok", value)`` or ``("error", "Name: message")``, an
    error being raised here as the builtin exception of that name. Every ``labkit``
    module already imported is dropped from ``sys.modules`` first, so nothing of the real
    package is reachable by import; `graded` (the exercise id) names the refusal.
    """
    blocks = tuple(blocks)
    for name in [m for m in sys.modules if m == "labkit" or m.startswith("labkit.")]:
        del sys.modules[name]
    listed = ", ".join(blocks) if blocks else "none"
    refusal = (f"is not available while {graded} is graded: labkit gives a graded solution "
               f"only its building blocks ({listed})")
    modules: dict[str, types.ModuleType] = {}

    def module(path: str) -> types.ModuleType:
        if path not in modules:
            made = types.ModuleType(path, f"labkit's building blocks for {graded}")
            made.__path__ = []  # a package, so that submodules are looked up (and refused)

            def missing(name: str, _path: str = path) -> Any:
                raise AttributeError(f"{_path}.{name} {refusal}")

            made.__getattr__ = missing  # type: ignore[method-assign]  # PEP 562 module hook
            modules[path] = made
            parent, dot, leaf = path.rpartition(".")
            if dot:
                setattr(module(parent), leaf, made)
        return modules[path]

    for block in blocks:
        home, _, name = block.rpartition(".")

        def proxy(*args: Any, _block: str = block, **kwargs: Any) -> Any:
            kind, value = call(_block, args, kwargs)
            if kind == "ok":
                return value
            raise _exception(value)

        proxy.__name__ = proxy.__qualname__ = name
        proxy.__module__ = home
        setattr(module(home), name, proxy)
    module("labkit")
    sys.meta_path.insert(0, _StandIn(modules, refusal))
    sys.modules.update(modules)
