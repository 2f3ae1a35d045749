"""The sample course's own exercises, declared outside labkit (see docs/instructors.md).

One Python exercise, one shader exercise drawn in an existing scene of labkit, and one
shipped exercise changed for the course: more points and one more public case.
"""

import numpy as np

from labkit.grading import GLSL, Case, Exercise, shipped
from labkit.render.fractals.exercise import MandelbrotShaderScene


def _smoothstep(edge0, edge1, x):
    """The reference: GLSL's smoothstep, elementwise."""
    if not edge0 < edge1:
        raise ValueError(f"edge0 must be less than edge1; got {edge0} and {edge1}")
    t = np.clip((np.asarray(x, dtype=float) - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


STRIPES_GLSL = """\
  // one stripe of colour every `size` units across the view, grey within
  vec2 ij = fragCoord - vec2(0.5);
  float x = center.x + size * (ij.x / (pixels.x - 1.0) - 0.5);
  float band = mod(floor(x), 2.0);
  return vec4(vec3(0.2 + 0.6 * band), 1.0);
"""

EXERCISES = [
    Exercise(
        "sample.smoothstep",
        reference=_smoothstep,
        points=2.0,
        hint="t = clamp((x - edge0) / (edge1 - edge0), 0, 1), then t² (3 - 2t).",
        cases=(
            Case((0.0, 1.0, 0.5), name="half way"),
            Case((0.0, 1.0, [-1.0, 0.25, 2.0]), name="clamped at both ends",
                 hint="Clamp t to [0, 1] before the polynomial."),
            Case((2.0, 4.0, 3.0), name="other edges"),
            Case((1.0, 1.0, 0.5), raises="ValueError", name="edge0 not less than edge1 (equal)",
                 hint="Raise ValueError unless edge0 < edge1."),
        ),
    ),
    Exercise(
        "sample.stripes_glsl",
        glsl=GLSL("vec4 stripes(vec2 fragCoord)", solution=STRIPES_GLSL,
                  host=MandelbrotShaderScene, call="fragOutput0 = stripes(gl_FragCoord.xy);",
                  uniforms=("center", "size", "pixels"), size=(96, 72), name="stripes"),
        points=1.0,
        pixel_tolerance=2 / 255,
        pixel_fraction=0.98,
        hint="x = center.x + size·(i/(width − 1) − ½) for pixel index i; grey "
             "0.2 + 0.6·(⌊x⌋ mod 2).",
        cases=(
            Case(kwargs=dict(cx=0.0, cy=0.0, size=8.0, max_iter=10), name="eight stripes"),
            Case(kwargs=dict(cx=0.5, cy=0.0, size=3.0, max_iter=10), name="moved right"),
        ),
    ),
    shipped()["basics.lambert"].changed(
        points=4.0, extra_cases=(Case(([0.0, 0.0, 2.0], [0.0, 0.0, 1.0]), raises="ValueError",
                                      name="N or L not unit vectors (N of length 2)"),)),
]
