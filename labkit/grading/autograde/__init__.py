"""``labkit grade``: the instructor's autograder.

Student code runs only in sandboxed children of a pre-loaded fork server
(:mod:`~labkit.grading.autograde.fork_server`), one per exercise, with its own time and memory
limits; inputs go in and answers come out as plain data, and are judged here, in the
trusted process (:mod:`~labkit.grading.autograde.grader`). Results are Gradescope's
``results.json``, a ``feedback.html`` per student and one ``grades.csv``
(:mod:`~labkit.grading.autograde.results`), written atomically; a rerun resumes. The
class report, ``report.html`` and ``summary.json``, is made from what is written
(:mod:`~labkit.grading.autograde.report`).

``grade`` (:mod:`~labkit.grading.autograde.scheduler`) and the command line load on first
use, so the fork server (which imports this package on its way to
:mod:`~labkit.grading.autograde.fork_server`) carries none of the grader.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

__all__ = ["grade", "main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``labkit grade ...``: an nbgrader course or a bundle and submissions.

    With ``--nbgrader`` the course is graded by
    :mod:`~labkit.grading.autograde.nbgrader_route`, else the bundle and submissions by
    :mod:`~labkit.grading.autograde.cli`.
    """
    import sys

    arguments = list(sys.argv[1:] if argv is None else argv)
    if any(a == "--nbgrader" or a.startswith("--nbgrader=") for a in arguments):
        from labkit.grading.autograde.nbgrader_route import main as nbgrader_main

        return nbgrader_main(arguments)
    from labkit.grading.autograde.cli import main as grade_main

    return grade_main(arguments)


def __getattr__(name: str) -> Any:
    if name == "grade":
        from labkit.grading.autograde import scheduler

        return getattr(scheduler, name)
    raise AttributeError(f"module 'labkit.grading.autograde' has no attribute {name!r}")
