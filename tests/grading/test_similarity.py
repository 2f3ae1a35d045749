"""Copies are shown: answers compared as canonical text with labkit's reference and with
each other, next to honest answers that stay apart; the flag, ``--copied zero``, the class
report's similarity section and the Gradescope route."""

from __future__ import annotations

import ast
import builtins
import csv
import html
import inspect
import json
import re
import textwrap
import zipfile
from pathlib import Path

import pytest
from samples import submission

from labkit.cli import main as cli_main
from labkit.grading.assign import assign
from labkit.grading.autograde import grade
from labkit.grading.autograde.grader import ExerciseResult
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.feedback import Feedback
from labkit.grading.registry import all_exercises, get_exercise
from labkit.grading.similarity import (
    MATCHES_REFERENCE,
    MAX_ANSWER_CHARS,
    Answer,
    answer_of,
    apply_policy,
    cell_literal,
    normalise_glsl,
    normalise_python,
    reference_answer,
    same_answers,
)

MASTERS = Path(__file__).parents[1] / "golden" / "masters"
NOTEBOOKS = Path(__file__).parents[2] / "notebooks"
LIMITS = Limits(timeout=3.0, memory_mb=256)
PYTHON = sorted(k for k, e in all_exercises().items() if e.glsl is None)
GLSL = sorted(k for k, e in all_exercises().items() if e.glsl is not None)

LAMBERT = ("def lambert(N, L):\n    N = np.asarray(N, float)\n    L = np.asarray(L, float)\n"
           "    return np.maximum((N * L).sum(-1), 0.0)\n")
#: Honest answers to lambert, each written its own way: none is another's copy.
HONEST = [
    LAMBERT,
    "def lambert(N, L):\n    d = np.einsum('...i,...i->...', np.asarray(N, float), "
    "np.asarray(L, float))\n    return np.clip(d, 0.0, None)\n",
    "def lambert(N, L):\n    N = np.asarray(N, dtype=float)\n    L = np.asarray(L, dtype=float)\n"
    "    return np.maximum(np.sum(N * L, axis=-1), 0.0)\n",
    "def lambert(N, L):\n    cos = (np.asarray(N, float) * np.asarray(L, float)).sum(axis=-1)\n"
    "    return np.where(cos > 0, cos, 0.0)\n",
    "def lambert(N, L):\n    N = np.asarray(N, float)\n    L = np.asarray(L, float)\n"
    "    return np.maximum((N * L).sum(-1), 0)\n",  # 0, not 0.0: another literal
]
#: LAMBERT as a classmate might hand it in: other names, comments, docstring, layout,
#: literal forms and annotations.
LAMBERT_COPY = '''def lambert(normal: "array", light) -> "array":
    """Lambert's term, written by me."""
    # make arrays first
    normal = np.asarray(normal,
                        float)
    light = np.asarray(light, float)   # same here

    return np.maximum((normal * light).sum(-0x1), 0.)
'''


def _renamed_python(source: str, function: str) -> str:
    """`source` with every non-builtin name changed, a comment and other literal forms."""

    tree = ast.parse(source)
    arguments = {node.arg for node in ast.walk(tree) if isinstance(node, ast.arg)}

    class Rename(ast.NodeTransformer):
        def visit_Name(self, node: ast.Name) -> ast.Name:
            if node.id not in dir(builtins) or node.id in arguments:
                node.id += "_mine"
            return node

        def visit_arg(self, node: ast.arg) -> ast.arg:
            node.arg += "_mine"
            node.annotation = None
            return node

    tree.body[0].name, tree.body[0].returns = function, None
    text = ast.unparse(Rename().visit(tree))
    text = re.sub(r"(?<![\w.'\"])(\d+)\.0\b", r"\1.", text)  # 2.0 -> 2.
    return "# my own work\nimport numpy as np\n\n" + text.replace(":\n", ":  # here\n", 1)


def _reference_source(exercise_id: str) -> str:
    exercise = get_exercise(exercise_id)
    return textwrap.dedent(inspect.getsource(inspect.unwrap(exercise.reference)))


# ----------------------------------------------------------------- the normal forms


def test_a_renamed_reformatted_copy_is_the_same_answer() -> None:
    assert normalise_python(LAMBERT_COPY, "lambert") == normalise_python(LAMBERT, "lambert")


@pytest.mark.parametrize("left, right", [
    ("x = 1.", "x = 1.0"), ("x = 0x10", "x = 16"), ("x = 'a'", 'x = "a"'),
    ("x = 1e3", "x = 1000.0"), ("x = (a +\n     b)", "x = a + b"),
    ("x: float = 2", "x = 2"), ("'''why'''\nx = 2", "x = 2"),
])
def test_literal_forms_docstrings_and_layout_do_not_matter(left: str, right: str) -> None:
    def cell(body: str) -> str:
        return "def f(a, b):\n" + textwrap.indent(body + "\nreturn x", "    ")

    assert normalise_python(cell(left), "f") == normalise_python(cell(right), "f")


def test_an_argument_named_like_a_builtin_is_renamed_too() -> None:
    left = "def f(a, filter='x'):\n    max = len(a)\n    return g(a, filter, max, min(a))"
    right = "def f(a, mode='x'):\n    top = len(a)\n    return g(a, mode, top, min(a))"
    assert normalise_python(left, "f") == normalise_python(right, "f")
    assert "len(_1)" in normalise_python(left, "f")[0]  # the builtins it calls keep theirs


def test_honest_answers_stay_apart() -> None:
    forms = [normalise_python(source, "lambert") for source in HONEST]
    assert None not in forms and len({text for text, _ in forms}) == len(HONEST)
    exercise = get_exercise("basics.lambert")
    answers = [answer_of(exercise, source) for source in HONEST]
    assert not any(a.reference for a in answers)
    assert same_answers({str(i): a for i, a in enumerate(answers)}) == []


@pytest.mark.parametrize("left, right", [
    ("return max(a, 0)", "return min(a, 0)"),  # builtins keep their names
    ("return np.sum(a)", "return np.max(a)"),  # so do attributes
    ("return g(a, axis=0)", "return g(a, axis=1)"),
    ("return g(a, axis=0)", "return g(a, keepdims=0)"),  # and keyword arguments
    ("return a - b", "return b - a"),  # order of the arguments
])
def test_what_changes_the_code_makes_another_answer(left: str, right: str) -> None:
    assert normalise_python(f"def f(a, b):\n    {left}", "f") != \
        normalise_python(f"def f(a, b):\n    {right}", "f")


@pytest.mark.parametrize("cell", [
    "def lambert(N, L):\n    # YOUR CODE HERE\n    raise NotImplementedError('write it')",
    "def lambert(N, L):\n    '''Doc.'''\n    pass", "def lambert(N, L):\n    ...",
    "def lambert(N, L)\n    return 1", "def other(N, L):\n    return 1", "", "x = (" * 200,
])
def test_no_answer_to_compare(cell: str) -> None:
    assert answer_of(get_exercise("basics.lambert"), cell) is None


def test_helpers_in_the_cell_are_part_of_the_answer_when_grouping() -> None:
    def wrapper(body: str, helper: str = "impl", extra: str = "") -> str:
        return (f"import numpy as np\n{extra}\ndef {helper}(a, b):\n    {body}\n\n"
                f"def lambert(N, L):\n    return {helper}(N, L)\n")

    exercise = get_exercise("basics.lambert")
    one = answer_of(exercise, wrapper("return np.maximum((a * b).sum(-1), 0.0)"))
    same = answer_of(exercise, wrapper("return np.maximum((x * b).sum(-1), 0.0)",
                                       "mine").replace("(a, b)", "(x, b)"))
    other = answer_of(exercise, wrapper("return np.clip((a * b).sum(-1), 0.0, None)"))
    constant = answer_of(exercise, wrapper("return np.maximum((a * b).sum(-1), ZERO)",
                                           extra="ZERO = 0.0\nUNUSED = 1"))
    assert one.digest == other.digest  # the function alone is the same call
    assert one.whole and one.whole == same.whole != other.whole != constant.whole
    groups = same_answers({"one": one, "same": same, "other": other, "constant": constant})
    assert [g["students"] for g in groups] == [["one", "same"]]
    assert one.size > answer_of(exercise, "def lambert(N, L):\n    return impl(N, L)").size


def test_a_huge_cell_is_not_parsed() -> None:
    exercise = get_exercise("basics.lambert")
    padded = LAMBERT + "#" * MAX_ANSWER_CHARS
    assert answer_of(exercise, padded) is None
    assert answer_of(exercise, padded[:MAX_ANSWER_CHARS]) is not None


def test_the_cells_last_definition_is_the_answer() -> None:
    cell = "def lambert(N, L):\n    return 1\n\n" + LAMBERT
    assert normalise_python(cell, "lambert") == normalise_python(LAMBERT, "lambert")


# ----------------------------------------------------------- labkit's own reference


@pytest.mark.parametrize("exercise_id", PYTHON)
def test_every_python_reference_is_caught_pasted_or_renamed(exercise_id: str) -> None:
    exercise = get_exercise(exercise_id)
    assert reference_answer(exercise) is not None
    pasted = "import numpy as np\n\n" + _reference_source(exercise_id)
    renamed = _renamed_python(_reference_source(exercise_id), exercise.function)
    assert "_mine" in renamed
    for cell in (pasted, renamed):
        answer = answer_of(exercise, cell)
        assert answer is not None and answer.reference, cell


@pytest.mark.parametrize("exercise_id", PYTHON)
def test_the_lecture_notebooks_own_solutions_are_not_labkits_reference(
        exercise_id: str) -> None:
    """The master notebooks' solutions are written for students to read, not copied from
    the package: an honest answer like them is not flagged."""
    exercise = get_exercise(exercise_id)
    cells = [''.join(c["source"]) for path in sorted(NOTEBOOKS.glob("*.ipynb"))
             for c in json.loads(path.read_text("utf-8"))["cells"] if c["cell_type"] == "code"]
    (cell,) = [c for c in cells if re.search(rf"^def {exercise.function}\(", c, re.M)]
    answer = answer_of(exercise, cell)
    assert answer is not None and not answer.reference


#: Per shader exercise, names its reference declares, and what a copier calls them.
GLSL_RENAMES = {
    "blending.fog_glsl": {"applyFog": "fogIt", "colour": "rgb0", "z": "depth", "f": "amount"},
    "bumpmap.bump_glsl": {"bumpShade": "shadeIt", "st": "uv", "toLight": "Lw", "N": "n",
                          "L": "l", "kd": "diffuse"},
    "envmap.mirror_glsl": {"mirror": "mirrorIt", "P": "pos", "N": "nrm", "eye": "cam",
                           "I": "inc", "R": "refl"},
    "fractals.mandelbrot_glsl": {"mandelbrot": "mb", "fragCoord": "px", "ij": "q",
                                 "c": "c0", "z": "w", "count": "n", "k": "i"},
    "imaging.sobel_glsl": {"sobel": "edges", "tc": "uv", "d": "dd", "gx": "h", "gy": "v"},
}


#: A uniform each shader reads (declared by the lecture's scene, not by the answer).
UNIFORMS = {"blending.fog_glsl": "fogEnd", "bumpmap.bump_glsl": "normalMap",
            "envmap.mirror_glsl": "actortexture", "fractals.mandelbrot_glsl": "maxIter",
            "imaging.sobel_glsl": "gain"}


def _renamed_glsl(source: str, renames: dict[str, str]) -> str:
    text = re.sub(r"(?<![.\w])[A-Za-z_]\w*", lambda m: renames.get(m.group(), m.group()),
                  source)
    text = re.sub(r"(\d+\.\d+)", r"\1f", text)  # 2.0 -> 2.0f
    text = text.replace("{", "{ /* mine,\n all mine */", 1).replace(";", ";  // ok", 1)
    return "\n\n" + text.replace("\n", "\n\t")


def test_every_shader_exercise_has_its_renames() -> None:
    assert sorted(GLSL_RENAMES) == GLSL


@pytest.mark.parametrize("exercise_id", GLSL)
def test_every_shader_reference_is_caught_pasted_or_renamed(exercise_id: str) -> None:
    exercise = get_exercise(exercise_id)
    solution = exercise.glsl.solution
    renamed = _renamed_glsl(solution, GLSL_RENAMES[exercise_id])
    assert renamed != solution
    for text in (solution, renamed):
        answer = answer_of(exercise, f'{exercise.function} = """{text}"""\n')
        assert answer is not None and answer.reference, text
    # what the scene declares keeps its name: using another uniform is another shader
    uniform = UNIFORMS[exercise_id]
    assert re.search(rf"\b{uniform}\b", solution)
    other = re.sub(rf"\b{uniform}\b", uniform + "2", solution)
    assert not answer_of(exercise, f"{exercise.function} = '''{other}'''").reference


def test_an_honest_shader_is_not_the_reference() -> None:
    exercise = get_exercise("envmap.mirror_glsl")
    honest = ("vec3 mirror(vec3 P, vec3 N, vec3 eye)\n{\n"
              "  return texture(actortexture, reflect(P - eye, normalize(N))).rgb;\n}\n")
    answer = answer_of(exercise, f'mirror_glsl = """{honest}"""')
    assert answer is not None and not answer.reference


@pytest.mark.parametrize("left, right", [
    ("1.0", "1."), ("1.0", "1.0f"), ("0.5", ".5"), ("1000.0", "1e3"), ("2.5", "2.50F"),
    ("16", "0x10"), ("16u", "0x10U"), ("8", "010"),
])
def test_glsl_literal_forms(left: str, right: str) -> None:
    assert normalise_glsl(f"float x = {left};") == normalise_glsl(f"float x = {right};")


@pytest.mark.parametrize("left, right", [
    ("1.0", "1"), ("1.0", "1.0lf"), ("x.y", "x.z"), ("a - b", "b - a"),
])
def test_glsl_differences_that_matter(left: str, right: str) -> None:
    assert normalise_glsl(f"float x = {left};") != normalise_glsl(f"float x = {right};")


def test_glsl_declarations_of_every_kind_are_renamed() -> None:
    one = ("struct Hit { float t; }; float a, b = 1.0; float w[2];\n"
           "vec3 f(in vec3 P, const float k) { for (int i = 0; i < 3; ++i) { a += k; } "
           "return P * a * b * w[0]; }")
    two = ("struct H2 { float t; }; float x, y = 1.0; float q[2];\n"
           "vec3 g(in vec3 Q, const float m) { for (int j = 0; j < 3; ++j) { x += m; } "
           "return Q * x * y * q[0]; }")
    assert normalise_glsl(one) == normalise_glsl(two)
    text = normalise_glsl(one)[0]
    assert "in vec3" in text and "const float" in text  # qualifiers are no names


def test_a_master_cells_markers_are_no_part_of_the_answer() -> None:
    cell = ''.join(next(c["source"] for c in json.loads(
        (NOTEBOOKS / "01_environment_maps.ipynb").read_text("utf-8"))["cells"]
        if "".join(c["source"]).startswith("mirror_glsl =")))
    assert "### BEGIN SOLUTION" in cell
    assert answer_of(get_exercise("envmap.mirror_glsl"), cell).reference


@pytest.mark.parametrize("cell", [
    "mirror_glsl = 'vec3 ' + 'mirror() {}'", "mirror_glsl = f'vec3 {x}'",
    "mirror_glsl = open('x').read()", "other = 'vec3 mirror() {}'", "mirror_glsl = '''",
    "mirror_glsl = ''",
])
def test_a_shader_that_is_no_literal_is_no_answer(cell: str) -> None:
    assert answer_of(get_exercise("envmap.mirror_glsl"), cell) is None


def test_the_last_literal_assigned_is_the_shader() -> None:
    assert cell_literal("s = 'a'\nif x:\n    s = 'b'\ns: str = 'c'", "s") == "c"
    assert cell_literal("s = 'a'\ns = 'a' + x", "s") is None


# ------------------------------------------------------------- policy and grouping


def _result() -> ExerciseResult:
    return ExerciseResult("basics.lambert", 2.0, 2.0, "passed", "all 4 cases passed",
                          Feedback("basics.lambert", max_points=2.0), 0.1)


def test_a_reference_match_is_flagged_or_scores_zero() -> None:
    match, other = Answer("a" * 16, 36, True), Answer("b" * 16, 36)
    flagged = _result()
    apply_policy(flagged, match)
    assert (flagged.points, flagged.status) == (2.0, "passed")
    assert flagged.answer is match and MATCHES_REFERENCE in flagged.notes[0]
    zeroed = _result()
    apply_policy(zeroed, match, "zero")
    assert (zeroed.points, zeroed.status, zeroed.feedback) == (0.0, "failed", None)
    assert zeroed.message.startswith(MATCHES_REFERENCE)
    for answer in (other, None):
        honest = _result()
        apply_policy(honest, answer, "zero")
        assert (honest.points, honest.notes, honest.answer) == (2.0, [], answer)
    with pytest.raises(ValueError, match=r"copied must be one of \('flag', 'zero'\); got 'no'"):
        apply_policy(_result(), match, "no")


def test_groups_are_two_or_more_largest_first() -> None:
    big, small = Answer("b", 90), Answer("s", 10, True)
    groups = same_answers([("eve", small), ("ann", big), ("bob", small), ("cid", big),
                           ("dan", Answer("alone", 50)), ("fay", None), ("amy", big)])
    assert groups == [{"students": ["amy", "ann", "cid"], "size": 90, "reference": False},
                      {"students": ["bob", "eve"], "size": 10, "reference": True}]


# ---------------------------------------------------------------- a graded class


def _reference_renamed_with_own_helper() -> str:
    """labkit's lambert with other names and its validation helper written in the cell
    (labkit's own helper need not be importable)."""
    renamed = _renamed_python(_reference_source("basics.lambert"), "lambert")
    return ("import numpy\n\ndef check(name, v, unit=False):\n"
            "    return numpy.asarray(v, float)\n\n"
            + renamed.replace("as_vectors_mine", "check").replace("np_mine", "numpy"))


XSS = "<img src=x onerror=alert(1)> & fay"
#: submission name -> lambert's cell (None: the stub is left).
CLASS = {
    "honest_ann": HONEST[0], "honest_bob": HONEST[1], "honest_cid": HONEST[2],
    "honest_dee": HONEST[3], "copier_eve": LAMBERT_COPY,
    XSS: HONEST[1].replace("d =", "dots =").replace("(d,", "(dots,"),
    "pasted_gil": "import numpy as np\nfrom numpy.typing import ArrayLike, NDArray\n"
                  "from labkit._validation import as_vectors\n\n"
                  + _reference_source("basics.lambert"),
    "renamed_hal": _reference_renamed_with_own_helper(),
    "stub_ivy": None, "stub_jon": None,
}
FLAGGED = {"pasted_gil", "renamed_hal"}


@pytest.fixture(scope="module")
def graded_class(tmp_path_factory: pytest.TempPathFactory) -> dict:
    root = tmp_path_factory.mktemp("similar")
    assign(MASTERS, root / "bundle")
    student = json.loads((root / "bundle" / "student" / "fixture.ipynb").read_text("utf-8"))
    (root / "subs").mkdir()
    for name, cell in CLASS.items():
        notebook = student if cell is None else submission(student, {"basics.lambert": cell})
        (root / "subs" / f"{name}.ipynb").write_text(json.dumps(notebook), "utf-8")
    autograder = root / "bundle" / "autograder"
    flag = grade(autograder, [root / "subs"], root / "flag", jobs=2, limits=LIMITS,
                 progress=False)
    status = cli_main(["grade", str(autograder), str(root / "subs"), "--out",
                       str(root / "zero"), "--copied", "zero", "--timeout", "3", "--quiet"])
    return {"root": root, "autograder": autograder, "flag": flag, "zero_status": status}


def _rows(results: Path) -> dict[str, dict[str, str]]:
    with open(results / "grades.csv", newline="", encoding="utf-8") as f:
        return {row["submission"].removesuffix(".ipynb"): row for row in csv.DictReader(f)}


def test_a_flagged_class_keeps_its_grades_and_says_which_match(graded_class: dict) -> None:
    rows = _rows(graded_class["root"] / "flag")
    assert sorted(rows) == sorted(CLASS)
    for name, row in rows.items():
        assert (MATCHES_REFERENCE in row["message"]) == (name in FLAGGED), name
        if name.startswith(("honest", "copier")):
            assert (row["status"], row["points"]) == ("passed", "2"), name
    assert rows["renamed_hal"]["status"] == "passed"  # flagged, not scored down


def test_copied_zero_scores_the_reference_match_zero_and_nothing_else(
        graded_class: dict) -> None:
    assert graded_class["zero_status"] == 0
    flag, zero = _rows(graded_class["root"] / "flag"), _rows(graded_class["root"] / "zero")
    for name in CLASS:
        if name in FLAGGED:
            assert (zero[name]["points"], zero[name]["status"]) == ("0", "failed")
            assert zero[name]["message"].startswith(MATCHES_REFERENCE)
        else:
            assert zero[name] == flag[name], name
    folder = graded_class["root"] / "zero" / "renamed_hal"
    results = json.loads((folder / "results.json").read_text("utf-8"))
    assert results["score"] == 0 and all(t["score"] == 0 for t in results["tests"])
    assert MATCHES_REFERENCE in results["tests"][0]["output"]
    assert html.escape(MATCHES_REFERENCE) in (folder / "feedback.html").read_text("utf-8")


def test_the_summary_groups_the_same_answers(graded_class: dict) -> None:
    summary = json.loads((graded_class["root"] / "flag" / "summary.json").read_text("utf-8"))
    (exercise,) = summary["exercises"]
    similarity = exercise["similarity"]
    assert similarity["compared"] == len(CLASS) - 2  # the stubs are no answer
    assert {s["submission"] for s in similarity["matches_reference"]} == \
        {f"{n}.ipynb" for n in FLAGGED}
    groups = {frozenset(s["submission"].removesuffix(".ipynb") for s in g["students"]):
              g["reference"] for g in similarity["groups"]}
    # both copies of the reference are listed as such; not grouped with each other, as
    # renamed_hal's cell does the validation in a helper of its own
    assert groups == {frozenset({"honest_ann", "copier_eve"}): False,
                      frozenset({"honest_bob", XSS}): False}
    assert all(g["size"] > 20 for g in similarity["groups"])


def test_the_page_shows_the_groups_escaped(graded_class: dict) -> None:
    page = (graded_class["root"] / "flag" / "report.html").read_text("utf-8")
    section = page[page.index("<section id='similarity'>"):]
    section = section[:section.index("</section>")]
    assert html.escape(XSS) in section and "<img src=x" not in page
    for name in ("honest_ann", "copier_eve", "pasted_gil", "renamed_hal"):
        assert name in section
    assert "stub_ivy" not in section and "honest_dee" not in section
    assert html.escape(MATCHES_REFERENCE) in section


def test_feedback_never_names_another_student(graded_class: dict) -> None:
    for run in ("flag", "zero"):
        for folder in (graded_class["root"] / run).iterdir():
            if not folder.is_dir():
                continue
            record = json.loads((folder / "grade.json").read_text("utf-8"))
            own = record["submission"].removesuffix(".ipynb")
            shown = [(folder / f).read_text("utf-8") for f in ("feedback.html",
                                                              "results.json")]
            for other in CLASS:
                if other != own:
                    for text in shown:
                        assert other not in text and html.escape(other) not in text, \
                            (own, other)


def test_the_gradescope_route_follows_the_zips_policy(graded_class: dict,
                                                      tmp_path: Path) -> None:
    from labkit.grading.gradescope.package import write_autograder_zip
    from labkit.grading.gradescope.run import run

    wheel = tmp_path / "labkit-0-py3-none-any.whl"
    wheel.write_bytes(b"not used")
    archive = write_autograder_zip(graded_class["autograder"], tmp_path / "zip",
                                   wheel=wheel, copied="zero")
    with zipfile.ZipFile(archive) as z:
        assert json.loads(z.read("grading.json")) == {"copied": "zero"}
    with pytest.raises(ValueError, match="copied must be one of"):
        write_autograder_zip(graded_class["autograder"], tmp_path / "no", wheel=wheel,
                             copied="maybe")
    scores = {}
    for policy in ("zero", None):
        root = tmp_path / f"gradescope-{policy}"
        with zipfile.ZipFile(archive) as z:
            z.extractall(root / "source")
        if policy is None:  # a zip made before grading.json: flagged only
            (root / "source" / "grading.json").unlink()
        (root / "submission").mkdir()
        (root / "submission" / "hal.ipynb").write_bytes(
            (graded_class["root"] / "subs" / "renamed_hal.ipynb").read_bytes())
        data = run(root, timeout=3.0)
        scores[policy] = data["score"]
        assert MATCHES_REFERENCE in data["tests"][0]["output"]
    assert scores == {"zero": 0, None: 2}


def test_a_policy_labkit_does_not_know_is_a_clear_error(graded_class: dict,
                                                        capsys: pytest.CaptureFixture[str]
                                                        ) -> None:
    from labkit.grading.autograde.scheduler import UsageError

    with pytest.raises(UsageError, match=r"copied must be one of flag, zero; got 'maybe'"):
        grade(graded_class["autograder"], [graded_class["root"] / "subs"],
              graded_class["root"] / "maybe", copied="maybe", progress=False)
    assert not (graded_class["root"] / "maybe").exists()
    with pytest.raises(SystemExit):
        cli_main(["grade", str(graded_class["autograder"]), str(graded_class["root"] / "subs"),
                  "--out", str(graded_class["root"] / "maybe"), "--copied", "maybe"])
    assert "invalid choice: 'maybe'" in capsys.readouterr().err


@pytest.mark.slow
def test_the_nbgrader_route_follows_copied_zero(tmp_path: Path) -> None:
    """``labkit grade --nbgrader … --copied zero``: the gradebook holds 0 for labkit's
    reference renamed, full marks for an honest answer."""
    import os
    import subprocess
    import sys

    from nbgrader.api import Gradebook

    from labkit.grading.autograde.nbgrader_route import main

    course = tmp_path / "course"
    (course / "source" / "ps1").mkdir(parents=True)
    (course / "nbgrader_config.py").write_text(
        f"c = get_config()\nc.CourseDirectory.root = {str(course)!r}\n"
        "c.CourseDirectory.course_id = 'labkit'\n"
        f"c.CourseDirectory.db_url = 'sqlite:///{course / 'gradebook.db'}'\n", "utf-8")
    (course / "source" / "ps1" / "fixture.ipynb").write_bytes(
        (MASTERS / "fixture.ipynb").read_bytes())
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}"
                                 f"{os.environ.get('PATH', '')}"}  # nbgrader calls alembic
    done = subprocess.run([sys.executable, "-m", "nbgrader", "generate_assignment", "ps1",
                           "--force"], cwd=course, env=env, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    released = json.loads((course / "release" / "ps1" / "fixture.ipynb").read_text("utf-8"))
    for student, cell in (("copier", CLASS["renamed_hal"]), ("honest", HONEST[1])):
        folder = course / "submitted" / student / "ps1"
        folder.mkdir(parents=True)
        (folder / "fixture.ipynb").write_text(json.dumps(submission(
            released, {"basics.lambert": cell})), "utf-8")
    assert main(["--nbgrader", str(course), "ps1", "--copied", "zero", "--jobs", "1",
                 "--timeout", "3", "--quiet"]) == 0
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}", "labkit") as gradebook:
        scores = {s.student.id: s.score for s in gradebook.assignment_submissions("ps1")}
    assert scores == {"copier": 0, "honest": 2}
    rows = (course / "labkit-grade" / "ps1" / "fixture" / "grades.csv").read_text("utf-8")
    assert f'failed,"{MATCHES_REFERENCE}' in rows


@pytest.mark.slow
def test_a_shader_copy_is_flagged_and_zeroed_next_to_an_honest_shader(tmp_path: Path) -> None:
    """lecture 01's shader exercise alone, graded with --copied zero: labkit's reference
    renamed and reformatted scores 0, an honest shader that draws the same keeps its
    points, and the report groups nobody else with either."""
    lecture = json.loads((NOTEBOOKS / "01_environment_maps.ipynb").read_text("utf-8"))
    keep = ("01_environment_maps-setup", "envmap-mirror_glsl")
    cells = [c for c in lecture["cells"]
             if c.get("metadata", {}).get("nbgrader", {}).get("grade_id", "").startswith(keep)]
    (tmp_path / "masters").mkdir()
    (tmp_path / "masters" / "mirror.ipynb").write_text(
        json.dumps({**lecture, "cells": [lecture["cells"][0], *cells]}), "utf-8")
    assign(tmp_path / "masters", tmp_path / "bundle")
    student = json.loads((tmp_path / "bundle" / "student" / "mirror.ipynb").read_text("utf-8"))
    solution = get_exercise("envmap.mirror_glsl").glsl.solution
    copied = _renamed_glsl(solution, GLSL_RENAMES["envmap.mirror_glsl"]).replace(
        "mirrorIt", "mirror")  # the scene calls mirror(): only the other names differ
    honest = ("vec3 mirror(vec3 P, vec3 N, vec3 eye)\n{\n  return texture(actortexture, "
              "reflect(P - eye, normalize(N))).rgb;\n}\n")
    (tmp_path / "subs").mkdir()
    for name, text in (("copied", copied), ("honest", honest), ("stub", None)):
        notebook = student if text is None else submission(
            student, {"envmap.mirror_glsl": f'mirror_glsl = """{text}"""\n'})
        (tmp_path / "subs" / f"{name}.ipynb").write_text(json.dumps(notebook), "utf-8")
    grade(tmp_path / "bundle" / "autograder", [tmp_path / "subs"], tmp_path / "results",
          limits=Limits(timeout=20.0, memory_mb=1024), progress=False, copied="zero")
    rows = _rows(tmp_path / "results")
    assert (rows["honest"]["status"], rows["honest"]["points"]) == ("passed", "2")
    assert (rows["copied"]["status"], rows["copied"]["points"]) == ("failed", "0")
    assert rows["copied"]["message"].startswith(MATCHES_REFERENCE)
    assert rows["stub"]["status"] == "not attempted"
    summary = json.loads((tmp_path / "results" / "summary.json").read_text("utf-8"))
    (exercise,) = summary["exercises"]
    assert exercise["similarity"]["compared"] == 2 and exercise["similarity"]["groups"] == []
    assert [s["submission"] for s in exercise["similarity"]["matches_reference"]] == \
        ["copied.ipynb"]


def test_records_without_answers_or_with_odd_ones_still_give_a_report(tmp_path: Path) -> None:
    from samples import synthetic_results

    from labkit.grading.autograde.report import write_report

    results = synthetic_results(tmp_path / "results", 12, notebooks=1, exercises=2)
    odd = [None, "text", {"digest": 5}, {"digest": "ab", "size": True, "whole": 3},
           {"digest": "ab", "size": 10**30, "reference": "yes"}]
    records = sorted(results.glob("*/grade.json"))
    for index, path in enumerate(records):
        record = json.loads(path.read_text("utf-8"))
        for exercise in record.get("exercises") or ():
            if index < 3:
                del exercise["answer"]  # written by a labkit older than the comparison
            else:
                exercise["answer"] = odd[index % len(odd)]
        path.write_text(json.dumps(record), "utf-8")
    summary = write_report(results)
    missing = " ".join(summary["missing"])
    assert "hold no answer digest (graded by an older labkit)" in missing
    for exercise in summary["exercises"]:
        assert exercise["similarity"]["matches_reference"] == []  # "yes" is not True
    assert "<section id='similarity'>" in (results / "report.html").read_text("utf-8")
