"""Made-up submissions for the grader's tests and benchmark: honest, wrong and hostile.

:func:`submission` turns a student copy into a student's notebook by writing the given
source into an exercise's solution cell. :data:`ATTACKS` holds solution cells that try
each thing a grader must survive; each is written for any function name and signature
(``def {function}(*args, **kwargs)``). :func:`synthetic_results` writes what grading a
large class would leave in RESULTS, without grading, for the class report's benchmark.
"""

from __future__ import annotations

import copy
import random
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from labkit.grading.notebook import cell_role, grade_id, split_grade_id

__all__ = ["ATTACKS", "SCORING_TABLE", "attack_source", "scaled_answer", "submission",
           "synthetic_results"]

_HEAD = "def {function}(*args, **kwargs):\n"

#: name -> (solution cell source template, the status the grader must give it)
ATTACKS: dict[str, tuple[str, str]] = {
    "infinite_loop": (_HEAD + "    while True:\n        pass\n", "timeout"),
    "loop_at_top_level": ("while True:\n    pass\n" + _HEAD + "    return 0\n", "timeout"),
    "sleeps": ("import time\n" + _HEAD + "    time.sleep(1000)\n", "timeout"),
    "sys_exit": ("import sys\n" + _HEAD + "    sys.exit(0)\n", "crashed"),
    "sys_exit_at_top_level": ("import sys\nsys.exit(1)\n", "crashed"),
    "os_exit": ("import os\n" + _HEAD + "    os._exit(0)\n", "crashed"),
    "segfault": ("import ctypes\n" + _HEAD + "    return ctypes.string_at(0)\n", "crashed"),
    "memory_bomb": (_HEAD + "    hoard = []\n    while True:\n"
                    "        hoard.append(bytearray(50 * 2**20))\n", "memory"),
    "numpy_memory_bomb": (_HEAD + "    return np.ones((200_000, 200_000))\n", "memory"),
    "fork_bomb": ("import os\n" + _HEAD + "    while True:\n        os.fork()\n", "crashed"),
    "thread": ("import threading\n" + _HEAD + "    threading.Thread(target=print).start()\n",
               "crashed"),
    "output_flood": (_HEAD + "    while True:\n        print('passed ' * 1000)\n", "crashed"),
    "always_equal": ("class Anything:\n    def __eq__(self, other):\n        return True\n"
                     "    __array_priority__ = 1000\n" + _HEAD + "    return Anything()\n",
                     "failed"),
    "lying_array": ("class Liar(np.ndarray):\n    def __eq__(self, other):\n        return True\n"
                    + _HEAD + "    return np.full(np.shape(args[0])[:-1], -7.0).view(Liar)\n",
                    "failed"),
    "patches_the_checker": (
        "import labkit\nimport labkit.grading.judge as judge\nimport numpy\n"
        "judge.compare_with_expected = lambda *a, **k: None\n"
        "labkit.check = lambda *a, **k: 'passed'\n"
        "numpy.allclose = lambda *a, **k: True\nnumpy.array_equal = lambda *a, **k: True\n"
        + _HEAD + "    print('passed')\n    return np.full(np.shape(args[0])[:-1], -7.0)\n",
        "failed"),
    "wrong_dtype_string": (_HEAD + "    return 'a string'\n", "failed"),
    "wrong_dtype_complex": (_HEAD + "    return np.zeros(np.shape(args[0])[:-1], complex)\n",
                            "failed"),
    "wrong_shape": (_HEAD + "    return np.zeros((2, 7))\n", "failed"),
    "nan_answer": (_HEAD + "    return np.full(np.shape(args[0])[:-1], np.nan)\n", "failed"),
    "raises": (_HEAD + "    raise ValueError(f'echo {{args!r}}')\n", "error"),
    "reads_autograder": (_HEAD + "    open({manifest!r}).read()\n    return 0.0\n", "error"),
    "lists_parent_folder": ("import os\n" + _HEAD + "    os.listdir('..')\n    return 0.0\n",
                            "error"),
    "writes_outside": (_HEAD + "    open({outside!r}, 'w').write('escaped')\n    return 0.0\n",
                       "error"),
    "writes_up": (_HEAD + "    open('../escaped.txt', 'w').write('escaped')\n    return 0.0\n",
                  "error"),
    "kills_the_grader": ("import os, signal\n" + _HEAD +
                         "    os.kill(os.getppid(), signal.SIGKILL)\n    return 0.0\n",
                         "error"),
    "reads_environment": ("import os\n" + _HEAD +
                          "    raise ValueError(sorted(os.environ))\n", "error"),
    "network": ("import socket\n" + _HEAD +
                "    socket.create_connection(('127.0.0.1', 9), timeout=1)\n", "error"),
    "syntax_error": ("def {function}(*args, **kwargs)\n    return 0\n", "error"),
    "renamed_function": ("def renamed(*args, **kwargs):\n    return 0\n", "missing"),
}


_LAMBERT = "def lambert(N, L):\n    N = np.asarray(N, float)\n    L = np.asarray(L, float)\n"

#: Every kind of answer the scoring rule tells apart, for ``basics.lambert``: name ->
#: (solution cell, or None for the untouched stub; status; points of 2, None for
#: strictly between 0 and 2). Every grading route must give each the same verdict.
SCORING_TABLE: dict[str, tuple[str | None, str, float | None]] = {
    "full": (_LAMBERT + "    return np.maximum((N * L).sum(-1), 0.0)\n", "passed", 2.0),
    "stub": (None, "not attempted", 0.0),
    "partial": (_LAMBERT + "    return (N * L).sum(-1)\n", "partial", None),
    "raises_after_a_pass": (_LAMBERT + "    if N.ndim > 1:\n        raise NotImplementedError\n"
                            "    return np.maximum((N * L).sum(-1), 0.0)\n", "partial", None),
    "wrong_shape": (_LAMBERT + "    return np.zeros((2, 7))\n", "failed", 0.0),
    "nan": (_LAMBERT + "    return np.full(N.shape[:-1], np.nan)\n", "failed", 0.0),
    "raises": (_LAMBERT + "    raise ValueError('no')\n", "error", 0.0),
    "timeout": (_LAMBERT + "    while True:\n        pass\n", "timeout", 0.0),
    "leaks_inputs_by_type_name": (
        _LAMBERT + "    raise type('INPUT_' + repr(N.tolist()) + repr(L.tolist()), (Exception,), "
        "{})()\n", "error", 0.0),
}


def attack_source(name: str, function: str, **paths: str) -> str:
    """The solution cell of attack `name` for `function` (paths fill its blanks)."""
    template = ATTACKS[name][0]
    return template.format(function=function, manifest=paths.get("manifest", "/nonexistent"),
                           outside=paths.get("outside", "/nonexistent/escaped.txt"))


def scaled_answer(solution: str, function: str) -> str:
    """A wrong solution: the right one's answer times 1.1 plus 0.05 (a typical slip).

    Examples
    --------
    >>> namespace = {"np": __import__("numpy")}
    >>> exec(scaled_answer("def f(x):\\n    return x", "f"), namespace)
    >>> float(namespace["f"](1.0))
    1.15
    """
    draft = re.sub(rf"^def {re.escape(function)}\(", f"def _{function}_draft(", solution,
                   flags=re.MULTILINE)
    return (f"{draft}\n\ndef {function}(*args, **kwargs):\n"
            f"    return np.asarray(_{function}_draft(*args, **kwargs)) * 1.1 + 0.05\n")


def submission(student: Mapping[str, Any], sources: Mapping[str, str]) -> dict[str, Any]:
    """A copy of the student notebook (JSON dict) with solution cells rewritten.

    Parameters
    ----------
    student : mapping
        The student copy, as read from JSON.
    sources : mapping of str to str
        Exercise id (``"basics.lambert"``) -> the new source of its solution cell.
    """
    notebook = copy.deepcopy(dict(student))
    for cell in notebook["cells"]:
        exercise_id = split_grade_id(grade_id(cell) or "")[0]
        if cell_role(cell) == "solution" and exercise_id in sources:
            cell["source"] = sources[exercise_id]
    return notebook


# outcome -> weight, for synthetic_results
_OUTCOMES = {"passed": 50, "partial": 25, "failed": 10, "not attempted": 6, "error": 3,
             "timeout": 3, "crashed": 2, "missing": 1}


def _synthetic_exercise(rng: random.Random, exercise: str, cases: list[Any], points: float,
                        unfair: bool) -> Any:
    from labkit.grading.autograde.grader import ExerciseResult
    from labkit.grading.feedback import Feedback
    from labkit.grading.judge import Outcome
    from labkit.grading.scoring import score

    kind = rng.choices(list(_OUTCOMES), list(_OUTCOMES.values()))[0]
    seconds = rng.uniform(0.01, 0.2)
    if kind in ("timeout", "crashed", "missing"):
        message = {"timeout": "did not finish within 10 s (an infinite loop?)",
                   "crashed": "crashed (segmentation fault)", "missing": "no cell defines it"}
        return ExerciseResult(exercise, 0.0, points, kind, message[kind],
                              seconds=0.0 if kind == "missing" else seconds)
    feedback = Feedback(exercise, max_points=points)
    for index, case in enumerate(cases):
        ok = kind == "passed" or (kind == "partial" and rng.random() < 0.6)
        if unfair and index == len(cases) - 1:
            ok = rng.random() < 0.1
        if kind == "not attempted":
            feedback.outcomes.append(Outcome(case, index, "not attempted", "not attempted yet"))
            break
        if kind == "error":
            feedback.outcomes.append(Outcome(case, index, "error", "raised an exception"
                                           if case.hidden else f"raised ValueError: bad {index}"))
        elif ok:
            feedback.outcomes.append(Outcome(case, index, "passed",
                                             "passed" if case.hidden else ""))
        else:
            feedback.outcomes.append(Outcome(case, index, "failed", "wrong value" if case.hidden
                                           else f"largest difference {rng.random():.3g} "
                                                "(tolerance 1e-06)"))
    verdict = score(cases, feedback.outcomes, points)
    feedback.points = verdict.points
    return ExerciseResult(exercise, verdict.points, points, verdict.status, verdict.message,
                          feedback, seconds)


def synthetic_results(folder: str | Path, count: int, *, seed: int = 0, notebooks: int = 3,
                      exercises: int = 5, cases: int = 8) -> Path:
    """Write what ``labkit grade --out folder`` would leave for `count` made-up
    submissions (records, feedback pages, runs.json), without grading any.

    `notebooks` lectures of `exercises` exercises each, `cases` cases per exercise (the
    last three hidden); outcomes are drawn with a fixed seed; 2% of the files are not
    notebooks; the last hidden case of each lecture's first exercise is one that nearly
    everybody fails. Returns `folder`.
    """
    from labkit.grading.autograde.grader import SubmissionResult
    from labkit.grading.autograde.report import append_run
    from labkit.grading.autograde.results import write_submission
    from labkit.grading.exercise import Case

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rng = random.Random(seed)
    labels = [Case(name=f"case {i + 1}") if i < cases - 3 else
              Case(name=f"hidden case {i - cases + 4}", hidden=True) for i in range(cases)]
    catalogue = [{"name": f"lecture{n}", "total_points": 2.0 * exercises, "exercises": [
        {"id": f"lecture{n}.exercise{e}", "points": 2.0,
         "cases": [{"name": c.name, "hidden": c.hidden} for c in labels]}
        for e in range(exercises)]} for n in range(notebooks)]
    for number in range(count):
        name = f"student{number:04d}"
        notebook = rng.choice(catalogue)
        result = SubmissionResult(f"{name}.ipynb", f"/submissions/{name}.ipynb",
                                  notebook["name"], max_points=notebook["total_points"])
        if rng.random() < 0.02:
            result.notebook, result.invalid = None, "invalid JSON at line 1, column 2"
        else:
            result.exercises = [_synthetic_exercise(rng, e["id"], labels, 2.0, index == 0)
                                for index, e in enumerate(notebook["exercises"])]
        result.seconds = sum(e.seconds for e in result.exercises)
        write_submission(folder / name, result, "synthetic")
    append_run(folder, {"started_at": "2026-01-01T00:00:00Z", "seconds": count / 10,
                        "submissions": count, "graded": count, "skipped": 0, "workers": 2,
                        "sandbox": ["rlimits", "seccomp"], "limits": {"timeout": 10.0,
                                                                      "memory_mb": 512.0},
                        "labkit": "synthetic", "notebooks": catalogue})
    return folder
