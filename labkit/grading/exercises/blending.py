"""The exercises of ``03_compositing_blending``."""

from __future__ import annotations

import numpy as np

from labkit import blending
from labkit.grading.exercise import Case, Exercise
from labkit.grading.shader_exercise import GLSL
from labkit.render.blending.exercise import FogShaderScene

__all__ = ["EXERCISES"]

_GREY = [0.5, 0.5, 0.5, 1.0]
_RED_HALF = [1.0, 0.0, 0.0, 0.5]


def _quad(z: float, shift: float = 0.0) -> list[list[float]]:
    return [[-0.5 + shift, -0.5, z], [0.5 + shift, -0.5, z], [0.5 + shift, 0.5, z],
            [-0.5 + shift, 0.5, z]]


EXERCISES = [
    Exercise(
        "blending.blend",
        reference=blending.blend,
        points=3.0,
        hint="C' = S*src + D*dst per component, each factor a 4-vector built from src, dst "
             "or constants; clamp the result to [0, 1].",
        cases=(
            Case((_RED_HALF, _GREY, "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"),
                 name="the lecture's red over grey",
                 hint="Alpha is blended with the same factors: 0.5·0.5 + 0.5·1 = 0.75."),
            Case(([0.6, 0.2, 0.9, 1.0], [0.7, 0.1, 0.3, 1.0], "ONE", "ONE"),
                 name="adding clamps at 1", hint="The frame buffer cannot hold more than 1."),
            Case(([0.5, 0.8, 1.0, 1.0], [0.4, 0.5, 0.2, 1.0], "DST_COLOR", "ZERO"),
                 name="multiply", hint="DST_COLOR is the destination's four components."),
            Case(([0.2, 0.4, 0.6, 0.25], [1.0, 1.0, 1.0, 0.5], "ONE_MINUS_DST_ALPHA",
                  "DST_ALPHA"), name="destination alpha factors"),
            Case(([1.0, 1.0, 0.0, 0.8], [0.0, 0.0, 1.0, 0.4], "SRC_ALPHA_SATURATE", "ONE"),
                 name="SRC_ALPHA_SATURATE",
                 hint="Its RGB factor is min(As, 1 − Ad) and its alpha factor is 1."),
            Case((np.array([[1.0, 0.0, 0.0, 0.5], [0.0, 1.0, 0.0, 0.25]]), _GREY,
                  "SRC_COLOR", "ONE_MINUS_SRC_COLOR"), name="two fragments at once",
                 hint="Work on the last axis so (..., 4) arrays broadcast."),
            Case((_RED_HALF, _GREY, "SRC_ALPA", "ONE"), name="an unknown factor (misspelt)",
                 raises="ValueError", hint="An unknown factor name is a ValueError."),
            Case(([1.2, 0.0, 0.0, 0.5], _GREY, "ONE", "ZERO"),
                 name="colours outside [0, 1] (red 1.2)",
                 raises="ValueError", hint="Colours outside [0, 1] are a ValueError."),
            Case(([1.0, 0.0, 0.0], _GREY, "ONE", "ZERO"), name="a last axis that is not 4 (RGB)",
                 raises="ValueError", hint="Colours must have 4 components."),
        ),
    ),
    Exercise(
        "blending.over",
        reference=blending.over,
        points=2.0,
        hint="Premultiply both (rgb·α, α), apply src + (1 − α_src)·dst to all four, then "
             "divide the rgb by the new α (leave a fully transparent result as 0).",
        cases=(
            Case(([1.0, 0.0, 0.0, 0.5], [0.0, 0.0, 1.0, 1.0]), name="half red over opaque blue",
                 hint="Over an opaque dst this is the slide's α₁R₁ + (1 − α₁)R₀."),
            Case(([0.0, 0.0, 1.0, 0.5], [1.0, 0.0, 0.0, 0.5]),
                 name="half blue over half red",
                 hint="α = 0.5 + 0.5·0.5 = 0.75, and the colour is (0.25 red + 0.5 blue) / "
                      "0.75: without dividing by α it comes out too dark."),
            Case(([0.2, 0.4, 0.6, 0.0], [0.9, 0.9, 0.1, 0.4]), name="a transparent source",
                 hint="α_src = 0 leaves dst as it was, colour included."),
            Case(([0.3, 0.3, 0.3, 0.0], [0.6, 0.1, 0.1, 0.0]), name="nothing over nothing",
                 hint="The result has α = 0: return (0, 0, 0, 0), do not divide by 0."),
            Case((np.array([[1.0, 1.0, 0.0, 0.25], [0.0, 1.0, 0.0, 1.0]]),
                  np.array([0.5, 0.5, 0.5, 0.5])), name="arrays broadcast"),
            Case(([0.5, 0.0, 0.0, 1.5], [0.0, 0.0, 0.0, 1.0]), name="values outside [0, 1] (α 1.5)",
                 raises="ValueError"),
        ),
    ),
    Exercise(
        "blending.fog_factor",
        reference=blending.fog_factor,
        points=2.0,
        hint="linear (end − z)/(end − start), exp e^(−density·z), exp2 e^(−(density·z)²), "
             "all clamped to [0, 1].",
        cases=(
            Case((np.array([0.0, 1.0, 2.5, 4.0, 6.0]), "linear"),
                 {"start": 1.0, "end": 4.0}, name="linear, with clamping",
                 hint="Before start f is 1, after end it is 0."),
            Case((np.array([0.0, 0.5, 2.0]), "exp"), {"density": 0.7}, name="exp"),
            Case((np.array([0.0, 0.5, 2.0]), "exp2"), {"density": 0.7}, name="exp2",
                 hint="exp2 squares density·z, not z alone."),
            Case((3.0, "linear"), {"start": 2.0, "end": 10.0}, name="one distance"),
            Case((1.0, "fog"), name="an unknown mode ('fog')", raises="ValueError"),
            Case((1.0, "linear"), {"start": 2.0, "end": 2.0}, name="linear fog with end == start",
                 raises="ValueError", hint="Linear fog needs end != start."),
        ),
    ),
    Exercise(
        "blending.back_to_front",
        reference=blending.back_to_front,
        points=2.0,
        compare="exact",
        hint="Sort by each polygon's mean z, largest (farthest) first; keep the draw order "
             "of polygons at equal depth (a stable sort).",
        cases=(
            Case(([_quad(-0.2), _quad(0.3)],), name="two quads"),
            Case(([_quad(0.1), _quad(0.5), _quad(-0.4), _quad(0.2)],), name="four quads"),
            Case(([_quad(0.0), _quad(0.0, 0.5), _quad(0.3)],), name="a tie keeps draw order",
                 hint="Use a stable sort (np.argsort(..., kind='stable') on −z)."),
            Case(([[[0, 0, 0.9], [1, 0, 0.1], [0, 1, 0.2]], _quad(0.3)],),
                 name="a tilted triangle and a quad", hint="Average all the vertices' z."),
        ),
    ),
]

#: The reference solution of the shader exercise: OpenGL's fixed-function fog, the
#: factor f from the eye-plane distance z, then C' = f C + (1 − f) C_fog.
FOG_GLSL = """\
  float f;
  if (fogMode == 0)
  {
    f = (fogEnd - z) / (fogEnd - fogStart);
  }
  else if (fogMode == 1)
  {
    f = exp(-fogDensity * z);
  }
  else
  {
    f = exp(-(fogDensity * z) * (fogDensity * z));
  }
  f = clamp(f, 0.0, 1.0);
  return f * colour + (1.0 - f) * fogColor;
"""

EXERCISES.append(Exercise(
    "blending.fog_glsl",
    glsl=GLSL("vec3 applyFog(vec3 colour, float z)", solution=FOG_GLSL,
              host=FogShaderScene,
              call=("//VTK::Light::Impl\n"
                    "  fragOutput0.rgb = applyFog(fragOutput0.rgb, -vertexVC.z);"),
              uniforms=("fogMode", "fogStart", "fogEnd", "fogDensity", "fogColor"),
              size=(192, 144), name="fog"),
    points=2.0,
    # The same float32 arithmetic as the reference: 1/255 of rounding at most; a formula
    # slip changes the far cubes by tens of levels.
    pixel_tolerance=3 / 255,
    pixel_fraction=0.99,
    hint="f = (end − z)/(end − start) (linear), e^(−density·z) (exp), e^(−(density·z)²) "
         "(exp2), clamped to [0, 1]; the result is f·colour + (1 − f)·fogColor.",
    cases=(
        Case(kwargs=dict(mode="linear", start=4.0, end=24.0), name="linear fog, 4 to 24",
             hint="Linear fog is 1 at z = start and 0 at z = end: (end − z)/(end − start), "
                  "clamped to [0, 1] (the nearest cube is nearer than start)."),
        Case(kwargs=dict(mode="exp", density=0.08), name="exp fog, density 0.08",
             hint="exp fog is e^(−density·z): fogMode 1."),
        Case(kwargs=dict(mode="exp2", density=0.06), name="exp2 fog, density 0.06",
             hint="exp2 squares the product: e^(−(density·z)²), not e^(−density·z²)."),
    ),
))
