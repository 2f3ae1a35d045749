"""Copies shown, not hidden: each answer reduced to a canonical form, so equal ones are seen.

A sandbox can stop a student's code from reaching labkit's reference while it runs; it
cannot stop a student from pasting that reference (or a classmate's answer) into the
cell, with other names. So the grader reads every answer as text, never running it:

* a Python exercise's answer is its function, read from the cell's syntax tree
  (:func:`normalise_python`): docstrings, comments, annotations and layout go, every
  name that is not a Python builtin (arguments, locals, the function's own name, the
  globals it reaches, such as ``np`` or a helper) is renamed in the order it first
  appears, and :func:`ast.unparse` writes literals one way (``1.`` and ``1.0``, ``0x10``
  and ``16``, ``'a'`` and ``"a"`` alike);
* a shader exercise's answer is the GLSL string literal assigned to its name in the cell
  (:func:`normalise_glsl`): comments and layout go, every name the shader declares (its
  functions, parameters, locals, structs) is renamed in order, while GLSL's built-ins and
  what the lecture's scene declares (uniforms such as ``actortexture``) keep theirs, and
  float literals are written one way (``1.``, ``1.0f`` and ``1.0`` alike).

The :class:`Answer` keeps a digest of that form and its size. The answer alone is
compared with the same form of labkit's reference (:func:`reference_answer`: the
reference function's source, or the shader exercise's solution). In the class report it
is compared with every other student's (:func:`same_answers`), a Python answer together
with what it reaches of its cell's own top-level definitions (helpers, constants), so
that two wrappers of different helpers are no group. A reference match is a note in the
student's feedback ("matches labkit's reference") and, with ``labkit grade --copied
zero``, scores 0 (:func:`apply_policy`); which students share an answer is shown only to
the instructor. Short answers coincide by chance more often than long ones, hence the size.
"""

from __future__ import annotations

import ast
import builtins
import hashlib
import inspect
import re
import textwrap
from collections import deque
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from labkit.grading import _syntax

__all__ = ["COPIED_POLICIES", "MATCHES_REFERENCE", "MAX_ANSWER_CHARS", "Answer", "answer_of",
           "apply_policy", "cell_literal", "normalise_glsl", "normalise_python",
           "reference_answer", "same_answers"]

#: What ``labkit grade --copied`` may say: flag a reference match for the instructor
#: (the default) or score it 0.
COPIED_POLICIES = ("flag", "zero")

#: The longest cell (in characters) whose answer is compared: far above any answer, and
#: low enough that parsing it costs the grader well under a second and 100 MB (a cell
#: can be as big as the notebook, 100 MB, which would take minutes and gigabytes).
MAX_ANSWER_CHARS = 200_000

#: The words feedback, grades.csv and report.html use for an answer equal to labkit's
#: reference after normalising.
MATCHES_REFERENCE = "matches labkit's reference"

_BUILTINS = frozenset(dir(builtins))


@dataclass(frozen=True)
class Answer:
    """An answer in canonical form.

    `digest` names it, `size` counts its parts (AST nodes for Python, tokens for GLSL),
    `reference` says whether it equals labkit's.
    """

    digest: str
    size: int
    reference: bool = False
    #: The digest of the answer with the helpers it reaches in its cell (a Python
    #: answer that has some; "" when it is `digest`): what students are grouped by.
    whole: str = ""

    def record(self) -> dict[str, Any]:
        """Return what grade.json keeps (digests alone, never the student's text)."""
        return {"digest": self.digest, "whole": self.whole, "size": self.size,
                "reference": self.reference}


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8", "backslashreplace")).hexdigest()[:16]


# ---------------------------------------------------------------------------- Python


_BODIES = ("body", "orelse", "finalbody")
_DEFINITIONS = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)


def _plain_body(body: list[ast.stmt]) -> list[ast.stmt]:
    """`body` without docstrings and other lone constants, ``x: int = v`` as ``x = v``."""
    kept: list[ast.stmt] = []
    for statement in body:
        if isinstance(statement, ast.Expr) and isinstance(statement.value, ast.Constant):
            continue
        if isinstance(statement, ast.AnnAssign):
            if statement.value is None:  # ``x: int`` binds nothing
                continue
            statement = ast.Assign(targets=[statement.target], value=statement.value,
                                   lineno=statement.lineno)
        kept.append(statement)
    return kept or [ast.Pass()]  # a docstring-only body still needs a statement


def _stripped_nodes(root: ast.AST) -> list[ast.AST]:
    """Yield every node under `root`, breadth first, without docstrings and annotations.

    They are removed before their names are seen, so they take no place in the renaming.
    """
    nodes, todo = [], deque([root])
    while todo:
        node = todo.popleft()
        if isinstance(node, ast.arg):
            node.annotation = None
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            node.returns = None
        for field in _BODIES:
            body = getattr(node, field, None)
            if isinstance(body, list) and body and isinstance(body[0], ast.stmt):
                setattr(node, field, _plain_body(body))
        if not isinstance(node, ast.expr_context):
            nodes.append(node)
        todo.extend(ast.iter_child_nodes(node))
    return nodes


def _bound(nodes: list[ast.AST]) -> set[str]:
    """Every name `nodes` bind: arguments, assignment targets, definitions, imports."""
    bound = set()
    for node in nodes:
        if isinstance(node, ast.arg):
            bound.add(node.arg)
        elif isinstance(node, ast.Name) and not isinstance(node.ctx, ast.Load):
            bound.add(node.id)
        elif isinstance(node, _DEFINITIONS):
            bound.add(node.name)
        elif isinstance(node, ast.alias):
            bound.add(node.asname or node.name.partition(".")[0])
        elif isinstance(node, ast.ExceptHandler) and node.name:
            bound.add(node.name)
        elif isinstance(node, (ast.Global, ast.Nonlocal)):
            bound.update(node.names)
    return bound


def _rename(nodes: list[ast.AST]) -> None:
    """Rename, in order of appearance, every name but the builtins left unbound.

    ``len`` stays ``len``; an argument called ``filter`` is renamed.
    """
    bound = _bound(nodes)
    names: dict[str, str] = {}

    def new(name: str) -> str:
        if name in _BUILTINS and name not in bound:
            return name
        return names.setdefault(name, f"_{len(names)}")

    for node in nodes:
        if isinstance(node, ast.Name):
            node.id = new(node.id)
        elif isinstance(node, ast.arg):
            node.arg = new(node.arg)
        elif isinstance(node, _DEFINITIONS):
            node.name = new(node.name)
        elif isinstance(node, ast.alias) and node.asname:
            node.asname = new(node.asname)
        elif isinstance(node, ast.ExceptHandler) and node.name:
            node.name = new(node.name)
        elif isinstance(node, (ast.Global, ast.Nonlocal)):
            node.names = [new(n) for n in node.names]


def _is_stub(function: ast.FunctionDef | ast.AsyncFunctionDef) -> bool:
    """Tell whether a body does nothing yet: ``pass``, ``...`` or ``raise NotImplementedError``."""
    body = [s for s in function.body
            if not (isinstance(s, ast.Expr) and isinstance(s.value, ast.Constant))]
    if len(body) > 1:
        return False
    if not body or isinstance(body[0], ast.Pass):
        return True
    raised = body[0].exc if isinstance(body[0], ast.Raise) else None
    if isinstance(raised, ast.Call):
        raised = raised.func
    return isinstance(raised, ast.Name) and raised.id == "NotImplementedError"


def _function_in(source: str, function: str | None
                 ) -> tuple[ast.Module, ast.FunctionDef | ast.AsyncFunctionDef] | None:
    try:
        tree = _syntax.parse(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return None
    defined = [s for s in tree.body if isinstance(s, (ast.FunctionDef, ast.AsyncFunctionDef))
               and (function is None or s.name == function)]
    if not defined:
        return None
    return tree, defined[0] if function is None else defined[-1]  # the cell's last def wins


def _helpers(tree: ast.Module, function: ast.stmt) -> list[ast.stmt]:
    """List the cell's top-level definitions `function` reaches by name, in order reached.

    Functions, classes and assigned constants, and those they reach in turn.
    """
    defined: dict[str, ast.stmt] = {}
    for statement in tree.body:
        if isinstance(statement, _DEFINITIONS):
            defined[statement.name] = statement
        elif isinstance(statement, (ast.Assign, ast.AnnAssign)):
            targets = statement.targets if isinstance(statement, ast.Assign) else \
                [statement.target]
            defined.update((t.id, statement) for t in targets if isinstance(t, ast.Name))
    reached = [function]
    for statement in reached:  # grows while it is read
        for node in ast.walk(statement):
            if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
                helper = defined.get(node.id)
                if helper is not None and all(helper is not r for r in reached):
                    reached.append(helper)
    return reached[1:]


def _canonical(statements: list[ast.stmt]) -> tuple[str, int] | None:
    module = ast.Module(body=statements, type_ignores=[])
    try:
        nodes = _stripped_nodes(module)[1:]
        _rename(nodes)  # the function's own name first (breadth first), then its arguments
        return ast.unparse(module), len(nodes)
    except (RecursionError, ValueError, MemoryError):
        return None


def normalise_python(source: str, function: str | None, *, helpers: bool = False
                     ) -> tuple[str, int] | None:
    r"""Return the canonical text of `function` defined at the top of `source`, and its size.

    `function` None takes the first function (a reference's source); None comes back
    when `source` does not parse, defines no such function, or only has the stub. With
    `helpers`, what the function reaches of the cell's own top-level definitions is part
    of the text (an answer whose work is done in a helper is compared whole).

    Examples
    --------
    >>> a = normalise_python("def f(x, y: float):\n    '''Doc.'''\n"
    ...                      "    s = x + 0x10  # comment\n    return np.maximum(s, 1.)", "f")
    >>> print(a[0])
    def _0(_1, _2):
        _3 = _1 + 16
        return _4.maximum(_3, 1.0)
    >>> b = normalise_python("def f(a, b):\n    total = a + 16\n"
    ...                      "    return numpy.maximum(total, 1.0)", "f")
    >>> a == b
    True
    >>> normalise_python("def f(x):\n    raise NotImplementedError('write f')", "f") is None
    True
    >>> cell = "K = 2\ndef g(x):\n    return K * x\ndef f(x):\n    return g(x)"
    >>> print(normalise_python(cell, "f", helpers=True)[0])
    def _0(_3):
        return _1(_3)
    <BLANKLINE>
    def _1(_3):
        return _2 * _3
    _2 = 2
    """
    found = _function_in(source, function)
    if found is None or _is_stub(found[1]):
        return None
    return _canonical([found[1], *(_helpers(*found) if helpers else ())])


# ------------------------------------------------------------------------------ GLSL

_GLSL_TOKEN = re.compile(r"""
    (?P<space>\s+) | (?P<comment>//[^\n]*|/\*.*?(?:\*/|\Z))
  | (?P<float>(?:\d+\.\d*|\.\d+)(?:[eE][-+]?\d+)?(?:lf|LF|[fF])?|\d+[eE][-+]?\d+(?:lf|LF|[fF])?)
  | (?P<int>0[xX][0-9a-fA-F]+[uU]?|\d+[uU]?)
  | (?P<name>[A-Za-z_]\w*)
  | (?P<op><<=|>>=|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||\^\^|[-+*/%&|^]=|\S)
""", re.VERBOSE | re.DOTALL)
_GLSL_TYPE = re.compile(r"void|bool|u?int|float|double|[dbiu]?vec[234]|d?mat[234](?:x[234])?"
                        r"|[iu]?(?:sampler|image)\w+|atomic_uint")
_GLSL_KEYWORDS = frozenset(
    "const in out inout uniform attribute varying buffer shared centroid flat smooth "
    "noperspective patch sample highp mediump lowp precision invariant precise layout "
    "coherent volatile restrict readonly writeonly if else for while do return break "
    "continue discard switch case default struct true false".split())
_NBGRADER_LINE = re.compile(r"^[ \t]*###.*$", re.M)  # ### BEGIN/END SOLUTION in a master


def _glsl_tokens(text: str) -> list[tuple[str, str]]:
    tokens = []
    for match in _GLSL_TOKEN.finditer(_NBGRADER_LINE.sub("", text)):
        kind = match.lastgroup
        value = match.group()
        if kind in ("space", "comment"):
            continue
        if kind == "float":
            suffix = "lf" if value.lower().endswith("lf") else ""
            value = repr(float(value.rstrip("fFlL"))) + suffix
        elif kind == "int":
            unsigned = "u" if value[-1] in "uU" else ""
            digits = value.rstrip("uU")
            base = 16 if digits[:2].lower() == "0x" else 8 if len(digits) > 1 and \
                digits[0] == "0" else 10
            try:
                value = str(int(digits, base)) + unsigned
            except ValueError:  # 09: not GLSL; keep the text
                pass
        tokens.append((kind or "op", value))
    return tokens


def _declared(tokens: list[tuple[str, str]]) -> list[str]:
    """List the names `tokens` declare, in order of declaration.

    After a type (``vec3 R``, ``float a, b``), after ``struct``, and the functions and
    parameters.
    """
    structs = {tokens[i + 1][1] for i in range(len(tokens) - 1)
               if tokens[i] == ("name", "struct") and tokens[i + 1][0] == "name"}

    def is_type(value: str) -> bool:
        return _GLSL_TYPE.fullmatch(value) is not None or value in structs

    def is_new(index: int) -> bool:
        kind, value = tokens[index] if index < len(tokens) else ("", "")
        return kind == "name" and value not in _GLSL_KEYWORDS and not is_type(value)

    declared: dict[str, None] = dict.fromkeys(sorted(structs))
    depth, declaring = 0, None
    for index, (kind, value) in enumerate(tokens):
        after = index + 1
        if kind == "name" and is_type(value):
            while after < len(tokens) and tokens[after][1] == "[":  # float[3] a
                closing = next((j for j in range(after, len(tokens)) if tokens[j][1] == "]"),
                               len(tokens) - 1)
                after = closing + 1
            if is_new(after):
                declared.setdefault(tokens[after][1])
                declaring = depth
        elif value == "," and declaring == depth and is_new(after):
            declared.setdefault(tokens[after][1])
        elif value in "([":
            depth += 1
        elif value in ")]":
            depth -= 1
            if declaring is not None and depth < declaring:
                declaring = None
        elif value in (";", "{", "}"):
            declaring = None
    return list(declared)


def normalise_glsl(text: str | None) -> tuple[str, int] | None:
    r"""Return the canonical text of GLSL source `text`, and its number of tokens.

    Examples
    --------
    >>> a = normalise_glsl("vec3 mirror(vec3 P) {\n  // why\n  vec3 I = P - 2.*eye;\n"
    ...                    "  return texture(actortexture, I).rgb;\n}")
    >>> print(a[0])
    vec3 _0 ( vec3 _1 ) { vec3 _2 = _1 - 2.0 * eye ; return texture ( actortexture , _2 ) . rgb ; }
    >>> b = normalise_glsl("vec3 mirror(vec3 pos)\n{ /* mine */ vec3 inc = pos - 2.0f * eye;"
    ...                    "\n  return texture(actortexture, inc).rgb; }")
    >>> a == b
    True
    """
    if not isinstance(text, str):
        return None
    tokens = _glsl_tokens(text)
    if not tokens:
        return None
    names = {name: f"_{index}" for index, name in enumerate(_declared(tokens))}
    out = [names.get(value, value) if kind == "name" and (i == 0 or tokens[i - 1][1] != ".")
           else value for i, (kind, value) in enumerate(tokens)]
    return " ".join(out), len(out)


def cell_literal(source: str, name: str) -> str | None:
    r"""Return the string literal a cell assigns to `name` at its top level (the last such).

    It is read from the cell's syntax tree; None when the cell does not parse or computes
    the string.

    Examples
    --------
    >>> cell_literal("x = 1\nmirror_glsl = 'vec3 mirror() {}'", "mirror_glsl")
    'vec3 mirror() {}'
    >>> cell_literal('mirror_glsl = "vec3 " + "m"', "mirror_glsl") is None
    True
    """
    from labkit.grading.shader_exercise import ShaderLiteralError, shader_literal

    try:
        return shader_literal(source, name)  # the grader's own reading of the cell
    except ShaderLiteralError:
        return None


# ------------------------------------------------------------------------- answers

_REFERENCES: dict[tuple[str, Any], Answer | None] = {}


def _normalised(exercise: Any, source: str | None, *, reference: bool = False
                ) -> tuple[str, int] | None:
    if source is None:
        return None
    if exercise.glsl is not None:
        return normalise_glsl(source if reference else cell_literal(source,
                                                                    exercise.function))
    return normalise_python(source, None if reference else exercise.function)


def reference_answer(exercise: Any) -> Answer | None:
    """Return labkit's reference of `exercise` in canonical form (computed once).

    The solution GLSL of a shader exercise, the reference function's own source otherwise;
    None when that source cannot be read.
    """
    key = (exercise.id, exercise.glsl.solution if exercise.glsl is not None else
           exercise.reference)  # an exercise made again (in a test) is its own
    if key not in _REFERENCES:
        if exercise.glsl is not None:
            source = exercise.glsl.solution
        else:
            try:
                source = textwrap.dedent(inspect.getsource(inspect.unwrap(exercise.reference)))
            except (OSError, TypeError):  # a builtin, a ufunc, a lambda typed at a prompt
                source = None
        found = _normalised(exercise, source, reference=True)
        _REFERENCES[key] = None if found is None else Answer(_digest(found[0]), found[1],
                                                              True)
    return _REFERENCES[key]


def answer_of(exercise: Any, cell_source: str | None) -> Answer | None:
    """Return the student's answer to `exercise` in canonical form (the cell never runs).

    It is compared with labkit's reference; None when there is none to compare (no cell, the
    stub, a cell that does not parse or computes its shader, one longer than
    :data:`MAX_ANSWER_CHARS`).
    """
    whole, helped = "", None
    if cell_source is not None and len(cell_source) > MAX_ANSWER_CHARS:
        return None
    if exercise.glsl is not None or cell_source is None:
        found = _normalised(exercise, cell_source)
    else:  # compared alone with the reference, grouped with the helpers it reaches
        parsed = _function_in(cell_source, exercise.function)
        if parsed is None or _is_stub(parsed[1]):
            return None
        helpers = bool(_helpers(*parsed))
        found = _canonical([parsed[1]])
        if helpers:  # the first form renamed the nodes: the whole answer from a new tree
            helped = normalise_python(cell_source, exercise.function, helpers=True)
    if found is None:
        return None
    digest, size = _digest(found[0]), found[1]
    if helped is not None:
        whole, size = _digest(helped[0]), helped[1]
    reference = reference_answer(exercise)
    return Answer(digest, size, reference is not None and reference.digest == digest, whole)


def apply_policy(result: Any, answer: Answer | None, copied: str = "flag") -> None:
    """Record `answer` on the grader's `result` and act on a reference match.

    `result` is an ``ExerciseResult``; a match gets a note in its feedback and, with
    `copied` ``"zero"``, no points.

    Raises
    ------
    ValueError
        For a `copied` outside :data:`COPIED_POLICIES`.
    """
    if copied not in COPIED_POLICIES:
        raise ValueError(f"copied must be one of {COPIED_POLICIES}; got {copied!r}")
    result.answer = answer
    if answer is None or not answer.reference:
        return
    if copied == "zero":
        result.points, result.status, result.feedback = 0.0, "failed", None
        result.message = (f"{MATCHES_REFERENCE} (the same code once names, comments and "
                          "layout are set aside): scored 0")
    else:
        result.notes.append(f"{MATCHES_REFERENCE} (after normalising names, comments and "
                            "layout); flagged for the instructor")


def same_answers(answers: Mapping[str, Answer | None] | Iterable[tuple[str, Answer | None]],
                 *, key: Callable[[str], Any] = str) -> list[dict[str, Any]]:
    """Return the groups of two or more students whose answers are the same.

    Largest answers first.

    Examples
    --------
    >>> a, b = Answer("aa", 40), Answer("bb", 12, reference=True)
    >>> same_answers({"ann": a, "bob": b, "cid": a, "dee": b, "eve": None})
    [{'students': ['ann', 'cid'], 'size': 40, 'reference': False}, \
{'students': ['bob', 'dee'], 'size': 12, 'reference': True}]
    """
    items = answers.items() if isinstance(answers, Mapping) else answers
    groups: dict[str, dict[str, Any]] = {}
    for student, answer in items:
        if answer is not None:
            group = groups.setdefault(answer.whole or answer.digest, {
                "students": [], "size": answer.size, "reference": answer.reference})
            group["students"].append(student)
    found = [g for g in groups.values() if len(g["students"]) > 1]
    for group in found:
        group["students"].sort(key=key)
    return sorted(found, key=lambda g: (-g["size"], -len(g["students"]),
                                        key(g["students"][0])))
