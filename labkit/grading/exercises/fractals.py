"""The exercises of ``05_fractals``: the escape loop in real arithmetic, numpy, the gasket."""

from __future__ import annotations

import numpy as np

from labkit import fractals
from labkit.grading.exercise import Case, Exercise

EXERCISES = [
    Exercise(
        "fractals.escape_count",
        reference=fractals.escape_count,
        points=3.0,
        compare="exact",
        hint="Keep z as two reals x, y starting at 0. On iteration k set (x, y) to "
             "(x² − y² + cx, 2xy + cy), both from the old x and y, and return k as soon "
             "as x² + y² > 4; return max_iter if that never happens.",
        cases=(
            Case((0.0, 1.0, 50), name="c = j stays bounded: 0, j, −1 + j, −j, −1 + j, …",
                 hint="(x + jy)² = x² − y² + j·2xy: with a wrong sign in the real part c = j "
                      "escapes."),
            Case((-1.5, 0.2, 50), name="c = −1.5 + 0.2j escapes on iteration 4",
                 hint="Compute the new x and the new y both from the old pair: updating x "
                      "first and then y from the new x gives 3 here."),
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
        "fractals.chaos_game_path",
        reference=fractals.chaos_game_path,
        points=1.0,
        hint="Loop over the choices: p = (p + vertices[choices[k]]) / 2, and store each new "
             "p as row k. The first point is already one move away from start.",
        cases=(
            Case(([-0.25, -0.5], fractals.GASKET_TRIANGLE.tolist(), np.array([1])),
                 name="one move from the lecture's start toward the top corner"),
            Case(([-0.25, -0.5], fractals.GASKET_TRIANGLE.tolist(), np.array([0, 2, 1, 1, 0])),
                 name="five moves", hint="Each move starts from the point the last one "
                                         "reached, not from start."),
            Case(([0.2, 0.2], [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], np.array([2, 2, 2, 2])),
                 name="always the same corner: halfway, then halfway again",
                 hint="Toward one corner the distance halves each move: 0.8, 0.4, 0.2, 0.1."),
            Case(([0.0, 0.0], fractals.GASKET_TRIANGLE.tolist(), np.array([0, 3])),
                 name="a corner that does not exist", raises="ValueError"),
        ),
    ),
]
