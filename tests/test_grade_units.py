"""Units of the hardened grader: the judge on odd answers, the wire's bounds, the
reference trap, the warnings, the scratch folders and escaped text."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import numpy as np
import pytest

from labkit.grading import all_exercises
from labkit.grading._guard import UsesReferenceError, guarded
from labkit.grading.autograde._wire import MAX_VALUES, WireError, decode, encode
from labkit.grading.judge import compare_with_expected, expected_answer

ODD = [10**40, -10**400, (10**40, 0.5, 0.5), [10**40, 1], np.array([10**40, 1], dtype=object),
       np.array([1, "a"], dtype=object), float("nan"), (float("nan"),) * 3, [[1, 2], [3]],
       {"a": 1}, np.zeros((0,)), np.full((3, 3), np.inf), True, "x", None, [None, 1.0],
       (1, (2, (3, (4, (5, (6,)))))), np.array([1 + 2j]), [1e308, -1e308],
       np.array([2**63], dtype=np.uint64), ((),), [[]], np.ones((2,) * 10), 2**63]


@pytest.mark.parametrize("exercise_id", sorted(all_exercises()))
def test_the_judge_fails_odd_answers_case_by_case(exercise_id: str) -> None:
    exercise = all_exercises()[exercise_id]
    for index, case in enumerate(exercise.cases):
        expected = expected_answer(exercise, case)
        for value in ODD:
            outcome = compare_with_expected(exercise, case, index, got=value, expected=expected)
            assert outcome.status in ("passed", "failed"), (index, value)


def test_a_message_with_too_many_values_is_refused_unparsed() -> None:
    with pytest.raises(WireError, match="values"):
        decode(b"[" + b"[]," * MAX_VALUES + b"[]]")
    assert len(decode(b"[" + b"[]," * 10 + b"[]]")) == 11
    assert decode(b"[" + b"[]," * MAX_VALUES + b"[]]", max_values=None)[0] == []


def test_answers_send_long_lists_of_numbers_as_arrays() -> None:
    value = [float(i) for i in range(1000)]
    compact = encode(value, compact=True)
    assert compact.count(b",") < 10  # one value for the grader to count, not 1000
    back = decode(compact)
    assert isinstance(back, np.ndarray) and back.tolist() == value
    assert decode(encode([1, 2], compact=True)) == [1, 2]  # short lists stay lists


def test_the_guard_refuses_on_every_thread_and_keeps_no_working_copy() -> None:
    from labkit import basics
    from labkit.grading import _guard

    answers: list = []

    def other() -> None:
        try:
            answers.append(float(basics.lambert([0, 0, 1], [0, 0, 1])))
        except UsesReferenceError:
            answers.append("refused")

    with guarded("basics.lambert") as refused:
        with pytest.raises(UsesReferenceError):
            basics.lambert([0, 0, 1], [0, 0, 1])
        thread = threading.Thread(target=other)
        thread.start()
        thread.join()
        # what the guard keeps while it is on: counts, never a function that answers
        kept = list(_guard._active.values())
        assert kept and all(isinstance(v, list) and all(x == 1 for x in v) for v in kept)
    assert refused == [1, 1] and answers == ["refused"]
    assert float(basics.lambert([0, 0, 1], [0, 0, 1])) == 1.0


def test_a_layer_named_no_something_is_not_a_warning(tmp_path) -> None:
    from labkit.grading.autograde.cli import _warnings

    found = _warnings(tmp_path, ("rlimits", "capabilities-dropped", "own-uid",
                                 "no-landlock (old kernel)"))
    assert found == ["no-landlock (old kernel)"]


def test_stale_scratch_folders_are_removed_live_ones_kept(tmp_path) -> None:
    import fcntl

    from labkit.grading.autograde.scratch import PREFIX, remove_stale

    stale, live = tmp_path / f"{PREFIX}stale", tmp_path / f"{PREFIX}live"
    for folder in (stale, live):
        folder.mkdir()
        (folder / ".lock").touch()
        (folder / "worker-x").mkdir()
    handle = os.open(live / ".lock", os.O_RDWR)
    fcntl.flock(handle, fcntl.LOCK_EX)
    try:
        assert remove_stale(tmp_path) == [stale]
    finally:
        os.close(handle)
    assert live.exists() and not stale.exists()


def test_text_utf8_cannot_hold_is_escaped() -> None:
    from labkit.grading.autograde.results import clean_text

    assert clean_text("\ud800!") == "\\ud800!"
    assert clean_text(os.fsdecode(b"caf\xe9")) == "caf\\xe9"
    assert clean_text("Zoë") == "Zoë"


def test_a_cell_imports_what_the_server_did_not_preload() -> None:
    """The sandbox leaves the Python installation readable (the own-uid layer is skipped
    where it lies under a folder other users cannot enter, such as /root)."""
    from labkit.grading.autograde.pool import Limits, Worker

    source = "def f(x):\n    import csv, textwrap, encodings.idna\n    return x\n"
    with Worker() as worker:
        run = worker.run(source, "f", [((7,), {})], Limits(timeout=30))
    assert (run.status, run.answers) == ("ok", [("ok", 7)]), run


def test_a_machine_without_isolation_is_named_layer_by_layer() -> None:
    from labkit.grading.autograde.worker import _isolation

    assert _isolation(6, 1_500_000_001, b"bpf", None, None, False) == {
        "files": None, "metadata": None, "labkit": None}
    found = _isolation(0, None, "libseccomp is not available", "not root", "not root", False)
    assert "Landlock" in found["files"] and "root" in found["files"]
    assert "pyseccomp" in found["metadata"] and "chmod" in found["metadata"]
    assert "labkit's own files" in found["labkit"]
    # a shader server runs no student Python: labkit's files are not its concern
    assert _isolation(0, None, b"bpf", None, "not root", True)["labkit"] is None


def test_grade_refuses_a_weak_sandbox_unless_told(tmp_path, monkeypatch) -> None:
    from labkit.grading.assign import assign
    from labkit.grading.autograde import cli
    from labkit.grading.autograde.pool import Workers

    lecture = Path(__file__).parents[1] / "notebooks" / "00_getting_started.ipynb"
    assign(lecture, tmp_path / "bundle")
    monkeypatch.setattr(Workers, "isolation_problems",
                        lambda self: ["nothing isolates the machine's files: needs X"])
    student = tmp_path / "bundle" / "student" / lecture.name
    with pytest.raises(cli.UsageError, match="--weak-sandbox") as refused:
        cli.grade(tmp_path / "bundle" / "autograder", [student], tmp_path / "r",
                  progress=False, report=False)
    assert "needs X" in str(refused.value)
    assert not (tmp_path / "r" / "00_getting_started" / "grade.json").exists()
    stats = cli.grade(tmp_path / "bundle" / "autograder", [student], tmp_path / "r",
                      progress=False, report=False, weak_sandbox=True)
    assert stats["graded"] == 1
