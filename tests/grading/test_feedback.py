"""The feedback labkit.check shows (labkit/grading/feedback.py)."""

from __future__ import annotations

import numpy as np

from labkit.grading import Case, Exercise
from labkit.grading.judge import compare_with_expected


def test_the_feedback_on_an_image_answer_embeds_the_picture() -> None:
    from labkit.grading.feedback import Feedback

    reference = np.zeros((8, 8, 3), np.uint8)
    exercise = Exercise("basics.image", reference=lambda: reference, cases=(Case(),),
                        compare="image")
    outcome = compare_with_expected(exercise, exercise.cases[0], 0, got=reference + 100,
                                    expected=reference)
    html = Feedback("basics.image", [outcome])._repr_html_()
    assert "class='labkit-diff' src='data:image/png;base64," in html
