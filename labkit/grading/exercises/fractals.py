"""The exercises of ``05_fractals``: the escape loop in real arithmetic, numpy, the gasket."""

from __future__ import annotations

import numpy as np

from labkit import fractals
from labkit.grading.exercise import Case, Exercise
from labkit.grading.shader_exercise import GLSL
from labkit.render.fractals.exercise import MandelbrotShaderScene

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
        # Counts compared as counts: equal values pass whatever their numeric dtype (an
        # image comparison would read integers as 8-bit levels and floats as [0, 1]).
        compare="exact",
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
                 name="any other corner (3)", raises="ValueError"),
        ),
    ),
]


#: The reference solution of the shader exercise: the lecture's pixel-to-c map and
#: escape loop, grey counts. Uniforms (declared by the scene): center, size, pixels,
#: maxIter.
MANDELBROT_GLSL = """\
  // pixel (i, j) samples the lecture's grid: x from cx - size/2 to cx + size/2
  vec2 ij = fragCoord - vec2(0.5);
  vec2 c = center + size * vec2(ij.x / (pixels.x - 1.0) - 0.5,
                                (pixels.y / pixels.x) * (ij.y / (pixels.y - 1.0) - 0.5));
  vec2 z = vec2(0.0);
  int count = maxIter;
  for (int k = 0; k < maxIter; ++k)
  {
    z = vec2(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + c;
    if (dot(z, z) > 4.0)
    {
      count = k;
      break;
    }
  }
  return vec4(vec3(float(count) / float(maxIter)), 1.0);
"""

EXERCISES.append(Exercise(
    "fractals.mandelbrot_glsl",
    glsl=GLSL("vec4 mandelbrot(vec2 fragCoord)", solution=MANDELBROT_GLSL,
              host=MandelbrotShaderScene,
              call="fragOutput0 = mandelbrot(gl_FragCoord.xy);",
              uniforms=("center", "size", "pixels", "maxIter"),
              size=(160, 120), live_size=(384, 288), name="mandelbrot"),
    points=3.0,
    # Grey levels are count / max_iter: one iteration off is 1/max_iter (5/255 at 50), so
    # 2/255 passes only exact counts; a few pixels on the set's edge may count one more
    # or one fewer in a student's order of float32 operations.
    pixel_tolerance=2 / 255,
    pixel_fraction=0.98,
    hint="Map the fragment to c as the lecture's loop does (x across the width, y up the "
         "height scaled by height/width, fragCoord - 0.5 being the pixel index), iterate "
         "z = z² + c from z = 0 and stop at the first k with |z|² > 4; return "
         "vec4(vec3(float(count) / float(maxIter)), 1.0), count = maxIter if it never escapes.",
    cases=(
        Case(kwargs=dict(cx=-0.5, cy=0.0, size=3.0, max_iter=50), name="the default view",
             hint="x runs along the window's width (fragCoord.x), y along its height; count "
                  "k is the iteration whose new z first has |z|² > 4."),
        Case(kwargs=dict(cx=-0.75, cy=0.1, size=0.5, max_iter=60), name="a zoom near the neck",
             hint="Rows go along +y: gl_FragCoord.y grows upwards, as the lecture's j does."),
        Case(kwargs=dict(cx=0.0, cy=0.0, size=4.0, max_iter=20),
             name="the whole set, 20 iterations",
             hint="Escape means |z|² > 4 (|z| > 2), strictly greater."),
    ),
))
