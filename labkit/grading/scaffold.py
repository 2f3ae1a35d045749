"""``labkit new-exercise ID --notebook NB``: a new exercise's declaration and its cells.

It appends to the course's exercises module (``COURSE/exercises.py``, made when missing;
the course is the folder above the notebook's folder) a declaration to fill in, and to
the master notebook (made when missing) the exercise's three cells with valid nbgrader
metadata: the solution cell (``### BEGIN SOLUTION`` ... ``### END SOLUTION``), the locked
check cell, and the hidden-tests cell whose ``points`` are the declaration's. ``labkit
assign`` then checks the two agree; the declaration's reference and cases are the
instructor's to write (until then its reference raises, and assign's grader says so).
"""

from __future__ import annotations

import argparse
import json
import sys
import uuid
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from labkit.grading.notebook import exercise_grade_id

__all__ = ["declaration", "exercise_cells", "main", "new_exercise"]

_PYTHON_DECLARATION = '''

def _{function}(x):
    """The reference of {id}: the right answer to every case."""
    raise NotImplementedError("write the reference of {id} in this file")


EXERCISES.append(Exercise(
    "{id}",
    reference=_{function},
    points={points!r},
    hint="",
    blocks=(),  # labkit functions the solution may import, e.g. "labkit.envmap.cube_face_uv"
    cases=(
        Case((1.0,), name="a first case"),
    ),
))
'''

_GLSL_DECLARATION = '''

EXERCISES.append(Exercise(
    "{id}",
    glsl=GLSL("vec4 {function}(vec2 fragCoord)",
              solution="return vec4(fragCoord / pixels, 0.0, 1.0);",
              host=MandelbrotShaderScene,
              call="fragOutput0 = {function}(gl_FragCoord.xy);",
              uniforms=("center", "size", "pixels", "maxIter")),
    points={points!r},
    hint="",
    cases=(
        Case(kwargs=dict(cx=-0.5, cy=0.0, size=3.0, max_iter=50), name="the default view"),
    ),
))
'''

_HEADER = '''"""This course's own exercises (labkit finds them: see docs/instructors.md)."""

from labkit.grading import GLSL, Case, Exercise  # noqa: F401

EXERCISES = []
'''


def declaration(exercise_id: str, *, glsl: bool = False, points: float = 1.0) -> str:
    """Write the declaration `new_exercise` appends to the exercises module."""
    function = exercise_id.partition(".")[2]
    glsl_function = function.removesuffix("_glsl") or function
    text = (_GLSL_DECLARATION if glsl else _PYTHON_DECLARATION).format(
        id=exercise_id, function=glsl_function if glsl else function, points=float(points))
    if glsl:  # the names it uses, whatever the module imported before
        text = ("\nfrom labkit.grading import GLSL  # noqa: E402\n"
                "from labkit.render.fractals.exercise import MandelbrotShaderScene  "
                "# noqa: E402\n" + text)
    return text


def _cell(source: str, *, grade_id: str, solution: bool, grade: bool, locked: bool,
          points: float | None = None) -> dict[str, Any]:
    meta: dict[str, Any] = {"grade": grade, "grade_id": grade_id, "locked": locked,
                            "schema_version": 3, "solution": solution}
    if points is not None:
        meta["points"] = points
    return {"cell_type": "code", "execution_count": None, "id": uuid.uuid4().hex[:8],
            "metadata": {"nbgrader": meta}, "outputs": [], "source": source}


def exercise_cells(exercise_id: str, *, points: float, glsl: bool = False,
                   solution: str | None = None, hidden: str | None = None
                   ) -> list[dict[str, Any]]:
    """Make the solution, check and hidden-tests cells of `exercise_id` (nbformat 4).

    `solution` is the code between the solution markers, `hidden` the hidden cases
    (``labkit.Case(...)`` lines); both default to placeholders to fill in.
    """
    function = exercise_id.partition(".")[2]
    name = exercise_grade_id(exercise_id)
    if glsl:
        signature = f"vec4 {function.removesuffix('_glsl') or function}(vec2 fragCoord)"
        body = solution or "  return vec4(fragCoord / pixels, 0.0, 1.0);"
        source = (f'{function} = """\n{signature}\n{{\n  ### BEGIN SOLUTION\n{body}\n'
                  '  ### END SOLUTION\n}\n"""')
        cases = hidden or "    labkit.Case(kwargs=dict(cx=0.0, cy=0.0, size=2.0, max_iter=20)),"
    else:
        body = solution or "    return x"
        source = (f"def {function}(x):\n    ### BEGIN SOLUTION\n{body}\n"
                  "    ### END SOLUTION")
        cases = hidden or "    labkit.Case((2.0,)),"
    hidden_source = (f'### BEGIN HIDDEN TESTS\nlabkit.check("{exercise_id}", {function}, '
                     f"hidden=True, cases=[\n{cases}\n])\n### END HIDDEN TESTS")
    return [
        _cell(source, grade_id=name, solution=True, grade=False, locked=False),
        _cell(f'labkit.check("{exercise_id}", {function})', grade_id=f"{name}-check",
              solution=False, grade=False, locked=True),
        _cell(hidden_source, grade_id=f"{name}-hidden", solution=False, grade=True,
              locked=True, points=float(points)),
    ]


def _empty_notebook() -> dict[str, Any]:
    return {"cells": [_markdown("**What you'll do**\n\n**What you'll learn**\n\n"
                                "**What you'll need**"),
                      {"cell_type": "code", "execution_count": None,
                       "id": uuid.uuid4().hex[:8], "metadata": {}, "outputs": [],
                       "source": "import numpy as np\n\nimport labkit"}],
            "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python",
                                        "name": "python3"},
                         "language_info": {"name": "python"}},
            "nbformat": 4, "nbformat_minor": 5}


def _markdown(text: str) -> dict[str, Any]:
    return {"cell_type": "markdown", "id": uuid.uuid4().hex[:8], "metadata": {},
            "source": text}


def new_exercise(exercise_id: str, notebook: str | Path, *, course: str | Path | None = None,
                 glsl: bool = False, points: float = 1.0) -> tuple[Path, Path]:
    """Append `exercise_id`'s declaration and cells to the course's files; return them.

    The declaration goes to the course's exercises module, the cells to `notebook`.

    Raises
    ------
    ValueError
        For an id that is not ``<module>.<function>``, points that are not positive, an
        id the course or labkit already declares, or a notebook that already has its cells.
    """
    from labkit.grading.registry import all_exercises

    module, dot, function = exercise_id.partition(".")
    if not dot or not module.isidentifier() or not function.isidentifier():
        raise ValueError(f"ID must look like '<module>.<function>' (e.g. 'mycourse.clamp'); "
                         f"got {exercise_id!r}")
    if isinstance(points, bool) or not isinstance(points, (int, float)) or points <= 0:
        raise ValueError(f"points must be a positive number; got {points!r}")
    notebook = Path(notebook)
    if notebook.suffix != ".ipynb":
        raise ValueError(f"--notebook must be an .ipynb file; got {notebook}")
    course = Path(course) if course is not None else notebook.resolve().parent.parent
    target = course / "exercises" / "__init__.py"
    if not target.is_file():
        target = course / "exercises.py"
    if exercise_id in all_exercises(course if (course / "exercises.py").is_file()
                                    or (course / "exercises").is_dir() else None):
        raise ValueError(f"{exercise_id!r} is already declared; pick another ID (or change "
                         "the shipped one with Exercise.changed)")
    nb = json.loads(notebook.read_text(encoding="utf-8")) if notebook.exists() \
        else _empty_notebook()
    name = exercise_grade_id(exercise_id)
    if any(c.get("metadata", {}).get("nbgrader", {}).get("grade_id") == name
           for c in nb["cells"]):
        raise ValueError(f"{notebook} already has a cell with grade_id {name!r}")
    text = target.read_text(encoding="utf-8") if target.exists() else _HEADER
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text + declaration(exercise_id, glsl=glsl, points=points),
                      encoding="utf-8")
    nb["cells"].append(_markdown(f"**Exercise.** Write `{function}`: say here what it takes, "
                                 "what it returns and every input it must reject."))
    nb["cells"].extend(exercise_cells(exercise_id, points=float(points), glsl=glsl))
    notebook.parent.mkdir(parents=True, exist_ok=True)
    notebook.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    return target, notebook


def main(argv: Sequence[str] | None = None) -> int:
    """``labkit new-exercise ID --notebook NB``; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="labkit new-exercise",
        description="Add an exercise of the course's own: its declaration to the course's "
                    "exercises.py and its solution, check and hidden-tests cells to NB.")
    parser.add_argument("id", metavar="ID", help="<module>.<function>, e.g. mycourse.clamp")
    parser.add_argument("--notebook", required=True, metavar="NB",
                        help="the master notebook (made when missing)")
    parser.add_argument("--course", metavar="DIR",
                        help="the course folder (default: the folder above NB's folder)")
    parser.add_argument("--glsl", action="store_true", help="a shader exercise")
    parser.add_argument("--points", type=float, default=1.0, help="full marks (default 1)")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    try:
        module, notebook = new_exercise(args.id, args.notebook, course=args.course,
                                        glsl=args.glsl, points=args.points)
    except (ValueError, OSError) as exc:
        print(f"labkit new-exercise: error: {exc}", file=sys.stderr)
        return 2
    print(f"labkit new-exercise: {args.id}: declaration -> {module}; cells -> {notebook}")
    return 0
