"""What a run says of the sandbox: missing layers warned of, a weak sandbox refused."""

from __future__ import annotations

from pathlib import Path

import pytest


def test_a_layer_named_no_something_is_not_a_warning(tmp_path) -> None:
    from labkit.grading.autograde.scheduler import _warnings

    found = _warnings(tmp_path, ("rlimits", "capabilities-dropped", "own-uid",
                                 "no-landlock (old kernel)"))
    assert found == ["no-landlock (old kernel)"]


def test_grade_refuses_a_weak_sandbox_unless_told(tmp_path, monkeypatch) -> None:
    from labkit.grading.assign import assign
    from labkit.grading.autograde import scheduler
    from labkit.grading.autograde.server_handle import ServerHandles

    lecture = Path(__file__).parents[3] / "notebooks" / "00_getting_started.ipynb"
    assign(lecture, tmp_path / "bundle")
    monkeypatch.setattr(ServerHandles, "isolation_problems",
                        lambda self: ["nothing isolates the machine's files: needs X"])
    student = tmp_path / "bundle" / "student" / lecture.name
    with pytest.raises(scheduler.UsageError, match="--weak-sandbox") as refused:
        scheduler.grade(tmp_path / "bundle" / "autograder", [student], tmp_path / "r",
                  progress=False, report=False)
    assert "needs X" in str(refused.value)
    assert not (tmp_path / "r" / "00_getting_started" / "grade.json").exists()
    stats = scheduler.grade(tmp_path / "bundle" / "autograder", [student], tmp_path / "r",
                      progress=False, report=False, weak_sandbox=True)
    assert stats.graded == 1
