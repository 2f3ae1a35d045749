"""The exercises of ``05_fractals``: complex arithmetic, the escape loop, numpy, the gasket."""

from __future__ import annotations

import numpy as np

from labkit import fractals
from labkit.grading.exercise import Case, Exercise

EXERCISES = [
    Exercise(
        "fractals.complex_square",
        reference=fractals.complex_square,
        points=1.0,
        hint="(x + jy)² = x² − y² + j·2xy: return the pair (real, imag).",
        cases=(
            Case((0.0, 1.0), name="j squared", hint="j² = −1: the real part is −1."),
            Case((3.0, 4.0), name="3 + 4j"),
            Case((-1.5, 0.5), name="a negative real part"),
            Case((np.array([1.0, 0.0, -2.0]), np.array([1.0, -3.0, 0.5])),
                 name="three numbers at once", hint="Use array arithmetic, no loop needed."),
        ),
    ),
    Exercise(
        "fractals.escape_count",
        reference=fractals.escape_count,
        points=2.0,
        compare="exact",
        hint="Start at z = 0; on iteration k compute z = z² + c, and return k as soon as "
             "|z|² > 4; return max_iter if that never happens.",
        cases=(
            Case((0.0, 0.0), name="the origin is in the set"),
            Case((1.0, 0.0), name="c = 1: 1, 2, 5 escapes on iteration 2"),
            Case((3.0, 0.0, 10), name="escapes at once", hint="The very first z is 3: k = 0."),
            Case((2.0, 0.0, 20), name="c = 2: |z|² = 4 exactly does not escape yet",
                 hint="The test is |z|² > 4, strictly greater."),
            Case((-1.0, 0.0, 50), name="c = −1 cycles 0, −1, 0, −1 forever"),
            Case((0.3, 0.5, 200), name="a point near the edge"),
        ),
    ),
    Exercise(
        "fractals.mandelbrot_numpy",
        reference=fractals.mandelbrot_numpy,
        points=3.0,
        compare="image",
        pixel_tolerance=0.0,
        pixel_fraction=0.99,
        hint="Column i is x = cx + size·(i/(width−1) − ½), row j is y = cy + "
             "size·(height/width)·(j/(height−1) − ½); iterate whole arrays and record "
             "the iteration at which each point first has |z|² > 4.",
        cases=(
            Case((24, 16), name="the default view, small"),
            Case((30, 20), dict(center=(-0.75, 0.1), size=0.5, max_iter=60),
                 name="a zoom near the neck", hint="Rows go along +y: row 0 is the bottom."),
            Case((16, 16), dict(center=(0.0, 0.0), size=4.0, max_iter=20),
                 name="the whole set, 20 iterations"),
        ),
    ),
    Exercise(
        "fractals.chaos_game_step",
        reference=fractals.chaos_game_step,
        points=1.0,
        hint="Each point moves halfway toward its chosen corner: (p + vertices[choice]) / 2.",
        cases=(
            Case(([-0.25, -0.5], fractals.GASKET_TRIANGLE.tolist(), 1),
                 name="the lecture's start point toward the top corner"),
            Case(([[0.0, 0.0], [0.5, -0.5], [-1.0, -1.0]], fractals.GASKET_TRIANGLE.tolist(),
                  [0, 2, 0]), name="three points at once",
                 hint="Index the corners with the whole array of choices."),
            Case(([0.2, 0.2], [[0, 0], [1, 0], [0, 1]], 2), name="another triangle"),
        ),
    ),
]
