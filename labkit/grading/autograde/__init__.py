"""``labkit grade``: the instructor's autograder.

Student code runs only in sandboxed children of a pre-loaded fork server
(:mod:`~labkit.grading.autograde.worker`), one per exercise, with its own time and memory
limits; inputs go in and answers come out as plain data, and are judged here, in the
trusted process (:mod:`~labkit.grading.autograde.grader`). Results are Gradescope's
``results.json``, a ``feedback.html`` per student and one ``grades.csv``
(:mod:`~labkit.grading.autograde.results`), written atomically; a rerun resumes. The
class report, ``report.html`` and ``summary.json``, is made from what is written
(:mod:`~labkit.grading.autograde.report`).

``grade`` and ``main`` load on first use, so the fork server (which imports this package
on its way to :mod:`~labkit.grading.autograde.worker`) carries none of the grader.
"""

from __future__ import annotations

from typing import Any

__all__ = ["grade", "main"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from labkit.grading.autograde import cli

        return getattr(cli, name)
    raise AttributeError(f"module 'labkit.grading.autograde' has no attribute {name!r}")
