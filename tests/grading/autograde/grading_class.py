"""A made-up class of 60 submissions with known mistakes, graded once, for the report's tests.

The master is the fixture master (``basics.lambert``, 4 public and 3 hidden cases) plus
``envmap.reflect`` (4 public, 3 hidden). Each student's notebook combines one typical
mistake per exercise, the slips the exercises' hints warn about: forgetting to clamp
N·L at 0, summing over every axis instead of the last, flipping reflect's sign, dropping
its factor 2, losing ``keepdims`` (so arrays do not broadcast), leaving the stub, plus a
hang, an exit, a raise, a deleted solution cell and three files that are not notebooks.
:data:`EXPECTED` holds what the report must count.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from samples import attack_source, submission

from labkit.grading.assign import assign
from labkit.grading.autograde import grade
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.notebook import cell_role, grade_id, split_grade_id

__all__ = ["CLASS", "EXPECTED", "HIDDEN_INPUT_TEXTS", "grade_class", "make_class"]

FIXTURE = Path(__file__).parents[2] / "golden" / "masters" / "fixture.ipynb"
LIMITS = Limits(timeout=1.0, memory_mb=256)

_HEAD = "def lambert(N, L):\n    N = np.asarray(N, float)\n    L = np.asarray(L, float)\n"
LAMBERT = {
    "correct": _HEAD + "    return np.maximum((N * L).sum(-1), 0.0)\n",
    "unclamped": _HEAD + "    return (N * L).sum(-1)\n",
    "every_axis": _HEAD + "    return np.maximum(np.sum(N * L), 0.0)\n",
    "raises": attack_source("raises", "lambert"),
    "hangs": attack_source("infinite_loop", "lambert"),
    "exits": attack_source("sys_exit", "lambert"),
}
_REFLECT_HEAD = ("def reflect(I, N):\n    I = np.asarray(I, float)\n    N = np.asarray(N, float)\n"
                 "    dot = np.sum(N * I, axis=-1, keepdims=True)\n")
REFLECT = {
    "correct": _REFLECT_HEAD + "    return I - 2 * dot * N\n",
    "sign_flipped": _REFLECT_HEAD + "    return I + 2 * dot * N\n",
    "no_factor_two": _REFLECT_HEAD + "    return I - dot * N\n",
    "no_keepdims": _REFLECT_HEAD + "    return I - 2 * np.sum(N * I, axis=-1) * N\n",
}
#: (lambert's variant, reflect's variant, how many students); None: the stub is left;
#: "deleted": the reflect solution cell is gone. 57 notebooks.
CLASS = [("correct", "correct", 18), ("unclamped", "correct", 8),
         ("every_axis", "sign_flipped", 6), (None, None, 6), ("correct", "no_factor_two", 5),
         ("correct", "deleted", 4), ("raises", "no_keepdims", 3), ("hangs", "correct", 2),
         ("exits", "correct", 2), ("unclamped", "deleted", 3)]
#: Files that are no notebook a grader can read, and why.
INVALID = {"empty.ipynb": b"", "broken_json.ipynb": b'{"cells": [',
           "julia.ipynb": None}

#: What summary.json must say.
EXPECTED = {
    "basics.lambert": {
        "outcomes": {"passed": 27, "partial": 17, "not attempted": 6, "error": 3,
                     "timeout": 2, "crashed": 2},
        # case -> (passed, ran): 47 ran the cases (the hangs and exits did not return)
        "cases": {"light straight above": (44, 47), "light behind the surface": (33, 47),
                  "two normals at once": (38, 47), "hidden case 1": (44, 47),
                  "hidden case 2": (33, 47), "hidden case 3": (38, 47)},
        # a hidden case speaks the fixed vocabulary: "wrong value", not the difference
        "failures": {"largest difference # (tolerance #)": 11, "wrong value": 11,
                     "expected shape (#,); got shape ()": 6, "wrong shape": 6,
                     "raised an exception": 3,
                     "lambert() did not finish within # s (an infinite loop?)": 2},
    },
    "envmap.reflect": {
        "outcomes": {"passed": 30, "failed": 11, "not attempted": 6, "partial": 3,
                     "missing": 7},
        "cases": {"head-on mirror": (33, 44), "two at once": (30, 44),
                  "hidden case 1": (33, 44), "hidden case 3": (30, 44)},
        "failures": {"largest difference # (tolerance #)": 11, "wrong value": 11,
                     "raised an exception": 3},
    },
}
HIDDEN_INPUT_TEXTS = ("np.tile", "-0.6", "0.6, 0.0, 0.8", "BEGIN HIDDEN", "0.6, -0.8",
                      "0.5, -0.5")


def _cell(source: str, grade_id_: str, **nbgrader: Any) -> dict[str, Any]:
    meta = {"grade": False, "grade_id": grade_id_, "locked": True, "schema_version": 3,
            "solution": False, **nbgrader}
    return {"cell_type": "code", "execution_count": None, "id": grade_id_,
            "metadata": {"nbgrader": meta}, "outputs": [], "source": source}


def _master(folder: Path) -> Path:
    """The fixture master with a second exercise, envmap.reflect, and its hidden cases."""
    master = json.loads(FIXTURE.read_text(encoding="utf-8"))
    solution = ("def reflect(I, N):\n    ### BEGIN SOLUTION\n    I = np.asarray(I, float)\n"
                "    N = np.asarray(N, float)\n"
                "    return I - 2 * np.sum(N * I, axis=-1, keepdims=True) * N\n"
                "    ### END SOLUTION\n")
    hidden = ("### BEGIN HIDDEN TESTS\nlabkit.check(\"envmap.reflect\", reflect, hidden=True, "
              "cases=[\n    labkit.Case(([0.0, -1.0, 0.0], [0.0, 1.0, 0.0])),\n"
              "    labkit.Case(([0.6, -0.8, 0.0], [0.0, 1.0, 0.0])),\n"
              "    labkit.Case((np.array([[1.0, 0.0, -1.0], [0.0, 0.5, -0.5]]), "
              "np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]))),\n])\n### END HIDDEN TESTS\n")
    at = next(i for i, c in enumerate(master["cells"]) if c["cell_type"] == "code"
              and not (grade_id(c) or "").startswith("basics-") and i > 2)
    master["cells"][at:at] = [
        _cell(solution, "envmap-reflect", locked=False, solution=True),
        _cell('labkit.check("envmap.reflect", reflect)', "envmap-reflect-check"),
        _cell(hidden, "envmap-reflect-hidden", grade=True, points=2)]
    path = folder / "class.ipynb"
    path.write_text(json.dumps(master, indent=1, ensure_ascii=False), encoding="utf-8")
    return path


def make_class(folder: Path) -> tuple[Path, Path]:
    """Assign the class master and write its 60 submissions; (autograder, submissions)."""
    (folder / "master").mkdir(parents=True)
    assign(_master(folder / "master"), folder / "bundle")
    student = json.loads((folder / "bundle" / "student" / "class.ipynb").read_text("utf-8"))
    subs = folder / "submissions"
    subs.mkdir()
    number = 0
    for lambert, reflect, count in CLASS:
        sources = {}
        if lambert:
            sources["basics.lambert"] = LAMBERT[lambert]
        if reflect in REFLECT:
            sources["envmap.reflect"] = REFLECT[reflect]
        notebook = submission(student, sources)
        if reflect == "deleted":
            notebook["cells"] = [c for c in notebook["cells"] if not (
                cell_role(c) == "solution"
                and split_grade_id(grade_id(c) or "")[0] == "envmap.reflect")]
        for _ in range(count):
            number += 1
            name = f"s{number:02d}_{lambert or 'stub'}_{reflect or 'stub'}.ipynb"
            (subs / name).write_text(json.dumps(notebook), encoding="utf-8")
    for name, raw in INVALID.items():
        if raw is None:  # a notebook of another language
            julia = json.loads(json.dumps(student))
            julia["metadata"]["kernelspec"] = {"name": "julia-1.10", "language": "julia",
                                               "display_name": "Julia"}
            raw = json.dumps(julia).encode()
        (subs / name).write_bytes(raw)
    return folder / "bundle" / "autograder", subs


def grade_class(folder: Path) -> dict[str, Any]:
    """Make the class and grade it into ``folder/results``; the run's statistics."""
    autograder, subs = make_class(folder)
    stats = grade(autograder, [subs], folder / "results", jobs=2, limits=LIMITS,
                  progress=False)
    return {"stats": stats, "results": folder / "results", "autograder": autograder,
            "submissions": subs}
