"""The package's layout rules (labkit/README.md), checked on the import statements.

The graph is built with ``ast`` from every ``import`` in ``labkit/``, at module level and
inside functions alike. An edge goes to the module the statement names (``from a.b
import c`` names ``a.b.c`` when that is a module, else ``a.b``); a module-level import
also runs the parent packages' ``__init__``, so it adds an edge to each of them and to
what they import at module level (but not to the importer's own parents, which are being
imported already).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from labkit.lectures import LECTURES, NOTEBOOKS, TOPICS

ROOT = Path(__file__).resolve().parents[2] / "labkit"
RENDER_LECTURES = TOPICS
#: What the lecture packages may import besides numpy, the standard library and their own
#: package: the shared validation and errors.
SHARED = {"labkit", "labkit._validation", "labkit._errors"}
GUI = ("vtk", "vtkmodules", "pyvista", "ipywidgets", "IPython")
#: The one import from a lecture package into the render layer: the contract
#: ``labkit.fractals.mandelbrot(method="glsl")``, inside that branch of the function.
LECTURE_TO_RENDER = {("labkit.fractals.escape_time", "labkit.render.fractals.gpu")}


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def _is_package(name: str) -> bool:
    return MODULES.get(name, Path()).name == "__init__.py"


def _imports(name: str) -> list[tuple[str, bool]]:
    """(imported module, at module level) for every import statement in `name`."""
    tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
    top_level = {id(node) for node in tree.body}
    package = name if _is_package(name) else name.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(alias.name, id(node) in top_level) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            for alias in node.names:
                target = f"{base}.{alias.name}"
                found.append((target if target in MODULES else base, id(node) in top_level))
    return found


def _init_time(package: str) -> set[str]:
    """What running `package`'s ``__init__`` imports: its module-level imports (a lazy
    ``__getattr__`` there runs only when the attribute is asked for)."""
    if not _is_package(package):
        return set()
    return {target for target, top in _imports(package) if top and target.startswith("labkit")}


def _edges() -> dict[str, set[str]]:
    edges: dict[str, set[str]] = {name: set() for name in MODULES}
    for name in MODULES:
        for target, top in _imports(name):
            if not target.startswith("labkit"):
                continue
            edges[name].add(target)
            if top:  # the parents that are not already being imported as `name`'s own
                parts = target.split(".")
                for parent in (".".join(parts[:i]) for i in range(1, len(parts))):
                    if not name.startswith(parent + "."):
                        edges[name].update(_init_time(parent))
        edges[name].discard(name)
    return edges


def _lecture_of(name: str) -> tuple[str, str] | None:
    """("numpy" | "render", lecture) for a module of a lecture package, else None."""
    parts = name.split(".")
    if len(parts) >= 2 and parts[1] in LECTURES:
        return "numpy", parts[1]
    if len(parts) >= 3 and parts[1] == "render" and parts[2] in RENDER_LECTURES:
        return "render", parts[2]
    return None


def test_the_graph_sees_the_tree() -> None:
    # The rules below mean something only if the graph holds the packages they name.
    for lecture in LECTURES:
        assert _is_package(f"labkit.{lecture}") and _is_package(f"labkit.render.{lecture}")
    assert ("labkit.render.fractals.gpu", False) in _imports("labkit.fractals.escape_time")
    assert "labkit.envmap.core" in _edges()["labkit.envmap.maps"]


def test_no_import_cycle() -> None:
    edges = _edges()
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(name: str) -> None:
        state[name] = 1
        path.append(name)
        for target in sorted(edges.get(name, ())):
            if state.get(target) == 1:
                cycle = [*path[path.index(target):], target]
                pytest.fail("import cycle: " + " → ".join(cycle))
            if target in MODULES and target not in state:
                visit(target)
        path.pop()
        state[name] = 2

    for name in sorted(MODULES):
        if name not in state:
            visit(name)


@pytest.mark.parametrize("lecture", LECTURES)
def test_a_lecture_package_is_numpy_only(lecture: str) -> None:
    bad = []
    for name in (n for n in MODULES if _lecture_of(n) == ("numpy", lecture)):
        for target, _ in _imports(name):
            root = target.split(".")[0]
            if root in GUI:
                bad.append(f"{name} imports {target}")
            elif root == "labkit" and target not in SHARED \
                    and not target.startswith(f"labkit.{lecture}") \
                    and (name, target) not in LECTURE_TO_RENDER:
                bad.append(f"{name} imports {target}")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("lecture", LECTURES)
def test_importing_a_lecture_package_loads_no_gui(lecture: str) -> None:
    code = (f"import sys, labkit.{lecture}; "
            f"print([m for m in {[*GUI, 'labkit.render', 'labkit.widgets']!r} "
            "if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.parametrize("lecture", RENDER_LECTURES)
def test_a_render_package_imports_its_lecture_and_the_core(lecture: str) -> None:
    own = (f"labkit.{lecture}", f"labkit.render.{lecture}")
    bad = []
    for name in (n for n in MODULES if _lecture_of(n) == ("render", lecture)):
        for target, _ in _imports(name):
            if not target.startswith("labkit") or target in SHARED:
                continue
            kind = _lecture_of(target)
            if target.startswith(("labkit.widgets", "labkit.grading")) or (
                    kind is not None and not target.startswith(own)):
                bad.append(f"{name} imports {target}")
            elif kind is None and not target.startswith("labkit.render") \
                    and not (lecture == "basics" and target == "labkit.basics"):
                bad.append(f"{name} imports {target}")
    assert not bad, "\n".join(bad)


def test_the_render_core_imports_no_lecture() -> None:
    # The gallery finds the lectures' figures by walking labkit.render, not by name.
    core = [n for n in MODULES if n.startswith("labkit.render") and _lecture_of(n) is None]
    assert "labkit.render.scene" in core
    bad = [f"{name} imports {target}" for name in core for target, _ in _imports(name)
           if _lecture_of(target) is not None]
    assert not bad, "\n".join(bad)


def test_grading_reaches_render_only_through_exercise_data() -> None:
    bad = [f"{name} imports {target}" for name in MODULES
           if name.startswith("labkit.grading") and not name.startswith(
               "labkit.grading.exercises.")
           for target, _ in _imports(name)
           if target.startswith(("labkit.render", "labkit.widgets"))]
    assert not bad, "\n".join(bad)


def _notebook_imports() -> list[tuple[str, str]]:
    """(notebook, dotted name) for every labkit name the notebooks' code imports or reads."""
    import nbformat
    from IPython.core.inputtransformer2 import TransformerManager

    to_python = TransformerManager().transform_cell  # %magics and !shell lines
    found = []
    for path in sorted((ROOT.parent / "notebooks").glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type != "code":
                continue
            for node in ast.walk(ast.parse(to_python(cell.source))):
                if isinstance(node, ast.Import):
                    found += [(path.name, alias.name) for alias in node.names]
                elif isinstance(node, ast.ImportFrom) and node.module:
                    found += [(path.name, f"{node.module}.{alias.name}") for alias in node.names]
                elif isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                        and node.value.id == "labkit":
                    found.append((path.name, f"labkit.{node.attr}"))
    return found


def test_notebooks_use_only_public_names() -> None:
    used = [(notebook, name) for notebook, name in _notebook_imports()
            if name.startswith("labkit")]
    assert ("00_getting_started.ipynb", "labkit.render.basics.LitScene") in used
    bad = [f"{notebook}: {name}" for notebook, name in used
           if any(part.startswith("_") and part != "__version__" for part in name.split("."))]
    assert not bad, "\n".join(bad)


def test_the_code_cites_only_what_the_repository_holds() -> None:
    # The course's design and course documents live outside the repository: whatever
    # the code relies on from them is written here (labkit/render/README.md, docstrings).
    bad = [f"{path.relative_to(ROOT.parent)}: cites {name}"
           for path in sorted(ROOT.rglob("*")) if path.suffix in (".py", ".md", ".glsl")
           for name in ("DESIGN.md", "COURSE.md")
           if name in path.read_text(encoding="utf-8")]
    assert not bad, "\n".join(bad)


def test_the_one_list_of_lectures_matches_the_tree() -> None:
    """labkit.lectures is the list: each lecture has its math and render packages, its
    exercises and its master notebook, and the lint settings name exactly these."""
    repo = ROOT.parent
    for topic in TOPICS:
        assert (ROOT / "render" / topic / "__init__.py").is_file(), topic
        assert (ROOT / "grading" / "exercises" / f"{topic}.py").is_file(), topic
        assert (repo / "notebooks" / f"{NOTEBOOKS[topic]}.ipynb").is_file(), topic
    for lecture in LECTURES:
        assert (ROOT / lecture / "__init__.py").is_file(), lecture
    packages = {p.name for p in ROOT.iterdir() if (p / "__init__.py").is_file()}
    assert packages - {"render", "grading", "widgets"} == set(LECTURES)
    pyproject = (repo / "pyproject.toml").read_text(encoding="utf-8")
    assert f'"labkit/{{{",".join(LECTURES)}}}/__init__.py"' in pyproject
    assert f'"labkit/render/{{{",".join(TOPICS)}}}/__init__.py"' in pyproject


TESTS = ROOT.parent / "tests"
#: Test folders for what is not a labkit module, and the folder of the repository each
#: one tests (``project``: README.md, CONTRIBUTING.md, .ci/, pyproject.toml, these rules).
OUTSIDE_THE_PACKAGE = {"notebooks": "notebooks", "docs": "docs", "deploy": "deploy",
                       "benchmarks": "benchmarks", "project": "."}


def _misplaced_test(relative: Path) -> str | None:
    """Why the test file at `relative` (under tests/) is not found by a module's name, or
    None when it is: ``tests/<folders>/test_<module>[_<aspect>].py`` mirrors
    ``labkit/<folders>/<module>.py`` (a private ``_module`` as ``test__module`` or
    ``test_module``; labkit's top-level modules have their tests at the top of tests/)."""
    folders, stem = relative.parts[:-1], relative.stem.removeprefix("test_")
    if folders and folders[0] in OUTSIDE_THE_PACKAGE:
        if not (ROOT.parent / OUTSIDE_THE_PACKAGE[folders[0]]).is_dir():
            return f"tests {OUTSIDE_THE_PACKAGE[folders[0]]}/, which the repository lacks"
        return None
    package = ROOT.joinpath(*folders)
    if not (package / "__init__.py").is_file():
        return f"labkit/{'/'.join(folders)} is not a package of labkit"
    modules = [path.stem for path in package.glob("*.py") if not path.stem.startswith("__")]
    names = {*modules, *(module.lstrip("_") for module in modules)}
    names |= {path.name for path in package.iterdir() if (path / "__init__.py").is_file()}
    if any(stem == name or stem.startswith(name + "_") for name in names):
        return None
    where = "/".join(("labkit", *folders))
    return f"names no module of {where} ({', '.join(sorted(names))})"


def test_the_misplaced_test_rule_can_fail() -> None:
    # Scenario names, a missing folder and a file at the top naming no module are
    # refused; module names, a module with an aspect and the folders outside the
    # package are accepted.
    assert _misplaced_test(Path("grading/autograde/test_grade_hostile.py"))
    assert _misplaced_test(Path("test_grade.py"))
    assert _misplaced_test(Path("test_layout.py"))
    assert _misplaced_test(Path("nowhere/test_thing.py"))
    assert _misplaced_test(Path("grading/test_scoring.py")) is None
    assert _misplaced_test(Path("grading/test_scoring_hidden_cases.py")) is None
    assert _misplaced_test(Path("render/test_scene.py")) is None
    assert _misplaced_test(Path("render/test__cache.py")) is None
    assert _misplaced_test(Path("render/test_cache.py")) is None
    assert _misplaced_test(Path("test_cli.py")) is None
    assert _misplaced_test(Path("notebooks/test_anything.py")) is None


def test_tests_mirror_the_package() -> None:
    """A module's tests are found by its name (tests/grading/test_scoring.py tests
    labkit/grading/scoring.py); tests of the notebooks, the docs, the deployment, the
    benchmarks and the project's own files have a folder each."""
    bad = [f"tests/{path.relative_to(TESTS)}: {why}"
           for path in sorted(TESTS.rglob("test_*.py"))
           if (why := _misplaced_test(path.relative_to(TESTS)))]
    assert not bad, "\n".join(bad)


_CLOCKS = {"perf_counter", "monotonic", "time", "perf_counter_ns", "monotonic_ns"}


def _reads_the_clock(node: ast.AST) -> bool:
    return any(isinstance(call, ast.Call) and isinstance(call.func, ast.Attribute)
               and call.func.attr in _CLOCKS and isinstance(call.func.value, ast.Name)
               and call.func.value.id == "time" for call in ast.walk(node))


def _timed_assertions(source: str) -> list[int]:
    """Lines of ``assert`` statements that compare a duration measured on the machine
    with a number (``taking = time.perf_counter() - start; assert taking < 0.6``). A
    deadline that only bounds a wait (``time.monotonic() < deadline``) is not one."""
    tree = ast.parse(source)
    durations = {target.id for node in ast.walk(tree) if isinstance(node, ast.Assign)
                 and isinstance(node.value, ast.BinOp) and isinstance(node.value.op, ast.Sub)
                 and _reads_the_clock(node.value)
                 for target in node.targets if isinstance(target, ast.Name)}
    lines = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Assert):
            continue
        for compare in (n for n in ast.walk(node.test) if isinstance(n, ast.Compare)):
            sides = [compare.left, *compare.comparators]
            numbers = [s for s in sides if isinstance(s, ast.Constant)
                       and isinstance(s.value, int | float)]
            measured = [s for s in sides if any(
                (isinstance(n, ast.Name) and n.id in durations)
                or (isinstance(n, ast.BinOp) and isinstance(n.op, ast.Sub) and _reads_the_clock(n))
                for n in ast.walk(s))]
            if numbers and measured:
                lines.append(node.lineno)
    return lines


def test_the_timed_assertion_rule_can_fail() -> None:
    assert _timed_assertions("start = time.perf_counter()\nwork()\n"
                             "taking = time.perf_counter() - start\nassert taking < 0.6\n") == [4]
    assert _timed_assertions("t0 = time.monotonic()\nassert time.monotonic() - t0 < 2\n") == [2]
    assert not _timed_assertions("deadline = time.monotonic() + 5\n"
                                 "assert time.monotonic() < deadline, 'never came'\n")


def test_no_test_asserts_a_time_on_the_machine() -> None:
    """Timings live in benchmarks/, as ratios against a baseline run beside them; a test
    that asserts one fails on a busy machine and passes on a quiet one for no reason."""
    bad = [f"tests/{path.relative_to(TESTS)}:{line}" for path in sorted(TESTS.rglob("*.py"))
           for line in _timed_assertions(path.read_text(encoding="utf-8"))]
    assert not bad, "\n".join(bad)
