"""labkit/grading/_syntax.py: every parse of the grading process, one thread at a time."""

from __future__ import annotations

import ast
import threading
from pathlib import Path

from labkit.grading import _syntax

LABKIT = Path(__file__).resolve().parents[2] / "labkit"
#: Where a direct ast.parse is fine: the parse itself, and the names check that runs in
#: the notebook and in the sandboxed child (one thread each), never on the grader's threads.
DIRECT = {"grading/_syntax.py", "grading/blocks.py"}


def test_parse_gives_the_tree_ast_parse_gives() -> None:
    source = "def f(x):\n    return [x ** 2 for x in range(3)]\n"
    assert ast.dump(_syntax.parse(source)) == ast.dump(ast.parse(source))


def test_parse_passes_ast_parse_errors_through() -> None:
    try:
        _syntax.parse("def (:")
    except SyntaxError as exc:
        assert exc.lineno == 1
    else:
        raise AssertionError("a syntax error was not raised")
    assert not _syntax._PARSING.locked(), "the lock is released after an error"


def test_a_second_thread_waits_for_the_first_parse() -> None:
    parsed = threading.Event()

    def parse_beside() -> None:
        _syntax.parse("x = 1")
        parsed.set()

    with _syntax._PARSING:  # a parse under way on this thread
        beside = threading.Thread(target=parse_beside)
        beside.start()
        assert not parsed.wait(0.2), "the second parse ran while the first held the lock"
    assert parsed.wait(30), "the second parse never ran once the lock was free"
    beside.join(30)


def test_the_grading_parses_go_through_the_lock() -> None:
    direct = []
    for path in sorted((LABKIT / "grading").rglob("*.py")):
        relative = path.relative_to(LABKIT).as_posix()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                    and node.func.attr in ("parse", "literal_eval")
                    and isinstance(node.func.value, ast.Name) and node.func.value.id == "ast"
                    and relative not in DIRECT):
                direct.append(f"labkit/{relative}:{node.lineno}")
    assert not direct, "call labkit.grading._syntax.parse instead:\n" + "\n".join(direct)
