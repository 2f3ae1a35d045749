"""``labkit grade``: the instructor's autograder.

Student code runs only in sandboxed children of a pre-loaded fork server
(:mod:`~labkit.grading.autograde.worker`), one per exercise, with its own time and memory
limits; inputs go in and answers come out as plain data, and are judged here, in the
trusted process (:mod:`~labkit.grading.autograde.grader`). Results are Gradescope's
``results.json``, a ``feedback.html`` per student and one ``grades.csv``
(:mod:`~labkit.grading.autograde.results`), written atomically; a rerun resumes.
"""

from __future__ import annotations

from labkit.grading.autograde.cli import grade, main

__all__ = ["grade", "main"]
