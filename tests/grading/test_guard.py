"""The reference guard: it refuses on every thread and keeps no working copy."""

from __future__ import annotations

import threading

import pytest

from labkit.grading._guard import UsesReferenceError, guarded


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
