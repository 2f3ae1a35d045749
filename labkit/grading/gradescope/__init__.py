"""Gradescope: one container per submission, graded by ``labkit grade`` inside it.

:mod:`~labkit.grading.gradescope.package` writes the ``autograder.zip`` that
``labkit assign ... --gradescope`` makes; :mod:`~labkit.grading.gradescope.run` is what
its ``run_autograder`` runs; :mod:`~labkit.grading.gradescope.results_json` turns a graded
submission into Gradescope's ``results.json``.
"""

from __future__ import annotations

__all__: list[str] = []
