"""The exercise of ``00_getting_started``."""

from __future__ import annotations

import numpy as np

from labkit import basics
from labkit.grading.exercise import Case, Exercise

_s = float(np.sqrt(0.5))

EXERCISES = [
    Exercise(
        "basics.lambert",
        reference=basics.lambert,
        points=2.0,
        hint="The diffuse term is the cosine of the angle between N and L, never negative.",
        cases=(
            Case(([0, 0, 1], [0, 0, 1]), name="light straight above"),
            Case(([0, 0, 1], [_s, 0, _s]), name="light at 45°"),
            Case(([0, 0, 1], [0, 0, -1]), name="light behind the surface",
                 hint="A surface lit from behind gets no diffuse light: clamp at 0."),
            Case((np.array([[0, 0, 1], [1, 0, 0]]), np.array([[0, 1, 0], [1, 0, 0]])),
                 name="two normals at once", hint="Sum N*L over the last axis only."),
        ),
    ),
]
