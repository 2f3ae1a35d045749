"""One scoring rule: the notebook's ``labkit.check`` and ``labkit grade`` give the same
status, points and message to the same submissions (nbgrader's route:
tests/grading/test_assign_nbgrader.py).

The table below is every kind of answer the rule distinguishes; each is graded once by
``labkit grade`` (in its sandbox) and once by the hidden-tests call a master runs in the
notebook, ``labkit.check(..., hidden=True)``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from samples import SCORING_TABLE, submission

import labkit
from labkit.grading.assign import assign
from labkit.grading.autograde import grade
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.exercise import Case
from labkit.grading.judge import Outcome
from labkit.grading.notebook import collect_hidden_cases
from labkit.grading.scoring import HIDDEN_MESSAGES, case_outcome, score

MASTERS = Path(__file__).parents[1] / "golden" / "masters"
TIMEOUT = 1.5
SUBMISSIONS = SCORING_TABLE


@pytest.fixture(scope="module")
def bundle(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """The fixture master assigned; every submission of the table graded by labkit grade."""
    root = tmp_path_factory.mktemp("scoring")
    assign(MASTERS, root / "bundle")
    student = json.loads((root / "bundle" / "student" / "fixture.ipynb").read_text("utf-8"))
    subs = root / "subs"
    subs.mkdir()
    for name, (source, _, _) in SUBMISSIONS.items():
        notebook = student if source is None else submission(student,
                                                             {"basics.lambert": source})
        (subs / f"{name}.ipynb").write_text(json.dumps(notebook), encoding="utf-8")
    grade(root / "bundle" / "autograder", [subs], root / "results", jobs=2,
          limits=Limits(timeout=TIMEOUT, memory_mb=512), progress=False)
    rows = {}
    for name in SUBMISSIONS:
        record = json.loads((root / "results" / name / "grade.json").read_text("utf-8"))
        (rows[name],) = record["rows"]
    manifest = json.loads((root / "bundle" / "autograder" / "manifest.json").read_text())
    (entry,) = manifest["notebooks"][0]["exercises"]
    stub = next(c for c in student["cells"] if c.get("id") == "solution")
    return {"root": root, "rows": rows, "hidden": entry["hidden"]["source"],
            "stub": "".join(stub["source"])}


def _in_the_notebook(bundle: dict, name: str) -> labkit.grading.Feedback:
    """What the master's hidden-tests cell gives in a kernel that ran the student's cell."""
    source = SUBMISSIONS[name][0] or bundle["stub"]
    namespace: dict = {"np": np}
    exec(compile(source, "<student cell>", "exec"), namespace)
    cases = collect_hidden_cases(bundle["hidden"], "basics.lambert", "lambert")
    return labkit.check("basics.lambert", namespace["lambert"], cases=cases, hidden=True,
                        timeout=TIMEOUT)


@pytest.mark.parametrize("name", SUBMISSIONS)
def test_the_notebook_and_labkit_grade_agree(bundle: dict, name: str) -> None:
    _, status, points = SUBMISSIONS[name]
    row = bundle["rows"][name]
    feedback = _in_the_notebook(bundle, name)
    assert (row["status"], feedback.status) == (status, status), (row, str(feedback))
    assert float(row["points"]) == pytest.approx(feedback.points, abs=1e-5)
    if points is None:
        assert 0 < feedback.points < 2
    else:
        assert feedback.points == points
    assert row["message"] == feedback.message
    assert repr(feedback) == repr(feedback.points)  # what nbgrader reads as partial credit


def test_a_hidden_case_never_shows_what_the_student_controls(bundle: dict) -> None:
    """An exception's type name must not carry a hidden case's inputs out."""
    page = (bundle["root"] / "results" / "leaks_inputs_by_type_name" /
            "feedback.html").read_text("utf-8")
    data = (bundle["root"] / "results" / "leaks_inputs_by_type_name" /
            "results.json").read_text("utf-8")
    feedback = _in_the_notebook(bundle, "leaks_inputs_by_type_name")
    for shown in (page, data, str(feedback), feedback._repr_html_()):
        assert "INPUT_[0.0, -0.6" not in shown and "[0.6, 0.0, 0.8]" not in shown
        assert "hidden case 2: error — raised an exception" in shown.replace("</b>", "")
    assert "INPUT_[0.0, 0.0, 1.0]" in str(feedback)  # public cases may say it: they are public


@pytest.mark.parametrize("message", [
    "expected shape (2,); got shape ()", "item 1: expected a tuple of 3 values; got int",
    "answer contains NaN or infinity where the reference does not",
    "largest difference 0.707 (tolerance 1e-06)", "values differ",
    "expected 'a'; got 'b'", "answer must be numbers, arrays or tuples of them; got Leak",
])
def test_hidden_messages_come_from_a_fixed_vocabulary(message: str) -> None:
    exercise = labkit.grading.get_exercise("basics.lambert")
    case = Case(([0, 0, 1], [0, 0, 1]), hidden=True)
    outcome = case_outcome(exercise, case, 0, "not plain" if "Leak" in message else "ok",
                           "Leak" if "Leak" in message else np.zeros(9), 1.0)
    assert outcome.message in HIDDEN_MESSAGES and "Leak" not in outcome.message
    assert outcome.got is None and outcome.expected is None and outcome.diff_image is None
    error = case_outcome(exercise, case, 1, "error", "INPUT_0.6: secret (line 3 of your cell)",
                         1.0)
    assert (error.status, error.message) == ("error", "raised an exception")


def test_a_later_not_implemented_error_keeps_the_points_before_it() -> None:
    cases = (Case(name="a"), Case(name="b"), Case(name="c"), Case(name="d"))
    outcomes = [Outcome(cases[0], 0, "passed"), Outcome(cases[1], 1, "error"),
                Outcome(cases[2], 2, "passed"), Outcome(cases[3], 3, "failed")]
    verdict = score(cases, outcomes, 3.0)
    assert (verdict.status, verdict.points) == ("partial", 1.5)
    assert verdict.message == "2/4 cases passed (public 2/4); b: error"


def test_a_zero_dimensional_answer_keeps_its_shape_on_the_wire() -> None:
    """labkit.check judged ``np.array(0.5)`` as shape (); the grader's wire made it (1,)."""
    from labkit.grading.autograde._wire import decode, encode

    assert decode(encode(np.array(0.5))).shape == ()


def test_raising_on_every_input_earns_nothing_on_any_route() -> None:
    cases = (Case(name="value"), Case(name="bad input", raises="ValueError"))
    only_raises = [Outcome(cases[0], 0, "error", "ValueError: no"),
                   Outcome(cases[1], 1, "passed")]
    verdict = score(cases, only_raises, 2.0)
    assert (verdict.status, verdict.points) == ("error", 0.0)
    assert verdict.message.startswith("0/2 cases passed")
    one_value = [Outcome(cases[0], 0, "passed"), Outcome(cases[1], 1, "passed")]
    assert score(cases, one_value, 2.0).points == 2.0

    def cube_face_uv(R):
        raise ValueError("no")

    feedback = labkit.check("envmap.cube_face_uv", cube_face_uv)
    assert feedback.points == 0.0 and not any(o.passed for o in feedback.outcomes)
    hidden = labkit.check("envmap.cube_face_uv", cube_face_uv, hidden=True,
                          cases=[Case(([0.0, 0.0, 0.0],), raises="ValueError")])
    assert hidden.points == 0.0


def test_the_hidden_vocabulary_names_a_run_that_ended_in_a_hidden_case() -> None:
    from labkit.grading.scoring import HIDDEN_RUN_FAILURES, hidden_run_failure

    for status in ("crashed", "timeout", "memory"):
        assert hidden_run_failure(status) == HIDDEN_RUN_FAILURES[status]
    assert hidden_run_failure("anything else").endswith("during a hidden case")
    assert HIDDEN_MESSAGES[-2].startswith("counts only once")
