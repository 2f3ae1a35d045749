"""The exercises of ``04_imaging``: image operators, RGBA packing and accumulation."""

from __future__ import annotations

import numpy as np

from labkit import imaging
from labkit.grading.exercise import Case, Exercise
from labkit.grading.shader_exercise import GLSL
from labkit.render.imaging.exercise import SobelShaderScene

__all__ = ["EXERCISES"]

_rng = np.random.default_rng(404)
_small = np.round(_rng.random((6, 7)), 3)
_ramp = np.tile(np.linspace(0.0, 1.0, 8), (5, 1))
_step = np.array([[0.0, 0.0, 0.0, 1.0, 1.0, 1.0]] * 4)
_rgb = np.round(_rng.random((4, 5, 3)), 3)
_u8 = np.array([[0, 64, 128, 255], [255, 128, 64, 0]], dtype=np.uint8)


EXERCISES = [
    Exercise(
        "imaging.enhance",
        reference=imaging.enhance,
        points=2.0,
        hint="Sample the neighbours at ±1 pixel (repeat the edge), take 10·|difference| in x "
             "and in y, add them and clip to [0, 1] as the frame buffer does.",
        cases=(
            Case((np.zeros((3, 4)),), name="flat image gives black"),
            Case((_step * 0.05,), name="a faint vertical edge",
                 hint="Only the x difference is non-zero; 10·0.05 = 0.5 on both sides of it."),
            Case((_small,), name="random 6×7 image",
                 hint="Outside the image, repeat the edge pixel (np.pad mode='edge')."),
            Case((np.zeros(5),), name="not 2-D or 3-D (1-D)", raises="ValueError"),
        ),
    ),
    Exercise(
        "imaging.sobel",
        reference=imaging.sobel,
        points=2.0,
        hint="gx = right column − left column with weights 1, 2, 1; gy likewise for the rows; "
             "return sqrt(gx² + gy²) without normalising. Repeat the edge outside the image.",
        cases=(
            Case((_step,), name="a vertical step edge",
                 hint="Across a 0→1 step the standard kernel gives 1 + 2 + 1 = 4."),
            Case((_ramp,), name="a horizontal ramp"),
            Case((_small,), name="random 6×7 image"),
            Case((np.zeros((2, 2, 2, 2)),), name="not 2-D or 3-D (4-D)", raises="ValueError"),
        ),
    ),
    Exercise(
        "imaging.pseudo_color",
        reference=imaging.pseudo_color,
        points=1.0,
        hint="Start from (L, L, L) for a luminance L; keep r, map g to 2g below 0.5 else "
             "2 − 2g, and b to 1 − b.",
        cases=(
            Case((np.array([[0.0, 0.25, 0.5, 0.75, 1.0]]),), name="five grey levels"),
            Case((_small,), name="random 6×7 luminance image",
                 hint="The result has shape (H, W, 3)."),
            Case((_rgb,), name="an RGB image maps channel by channel"),
            Case((np.dstack([_rgb, np.full(_rgb.shape[:2], 0.4)]),),
                 name="an RGBA image keeps its α",
                 hint="Map r, g, b; the fourth channel passes through unchanged."),
        ),
    ),
    Exercise(
        "imaging.float_to_rgba8",
        reference=imaging.float_to_rgba8,
        points=2.0,
        compare="exact",
        hint="Take the base-256 digits of x: r = floor(256 x) mod 256, g = floor(256² x) mod "
             "256, b = floor(256³ x) mod 256, a = floor(256⁴ x) mod 256, as uint8 along a "
             "new last axis. Floor, never round; raise ValueError outside [0, 1).",
        cases=(
            Case((0.5,), name="one half", hint="½ is 128/256: (128, 0, 0, 0)."),
            Case((1 / 3,), name="one third",
                 hint="1/3 = 0.5555…₂₅₆ in base 256, 85/256 + 85/256² + …: (85, 85, 85, 85)."),
            Case((1 - 2.0 ** -32,), name="the largest value four bytes hold",
                 hint="Every digit is 255. Rounding instead of flooring would carry past 255."),
            Case((np.array([[0.0, 0.25], [0.999, 2.0 ** -20]]),), name="an array of values",
                 hint="The result has shape (..., 4): stack the four digits on a new axis."),
            Case((1.0,), name="values outside [0, 1) (1 does not fit)",
                 raises="ValueError",
                 hint="Four base-256 digits hold [0, 1): 1.0 would need a fifth."),
            Case((-0.1,), name="values outside [0, 1) (negative)", raises="ValueError"),
        ),
    ),
    Exercise(
        "imaging.accumulate",
        reference=imaging.accumulate,
        points=2.0,
        hint="Convert every frame to float first (uint8 frames: divide by 255), then add "
             "weight × frame; equal weights 1/N unless weights are given (normalise them).",
        cases=(
            Case(([np.zeros((2, 2)), np.ones((2, 2))],), name="mean of black and white"),
            Case(([_u8, _u8[::-1]],), name="two uint8 frames",
                 hint="Adding uint8 arrays wraps around at 256: convert to float first."),
            Case(([np.zeros((1, 3)), np.ones((1, 3))],), {"weights": [3, 1]},
                 name="weights 3 and 1", hint="Normalise the weights to sum to 1."),
            Case(([np.zeros((2, 2)), np.zeros((3, 3))],),
                 name="the frames differ in shape (2×2 and 3×3)",
                 raises="ValueError"),
        ),
    ),
]

#: The reference solution of the shader exercise: the standard (1-2-1) Sobel operator on
#: the sampler `image`, gradient magnitude times the uniform `gain`. `d` is one texel.
SOBEL_GLSL = """\
  // x to the right, y up (texture coordinates); weights 1-2-1 across the edge
  vec4 gx = texture(image, tc + vec2(d.x, d.y)) + 2.0 * texture(image, tc + vec2(d.x, 0.0))
          + texture(image, tc + vec2(d.x, -d.y)) - texture(image, tc + vec2(-d.x, d.y))
          - 2.0 * texture(image, tc + vec2(-d.x, 0.0)) - texture(image, tc + vec2(-d.x, -d.y));
  vec4 gy = texture(image, tc + vec2(-d.x, d.y)) + 2.0 * texture(image, tc + vec2(0.0, d.y))
          + texture(image, tc + vec2(d.x, d.y)) - texture(image, tc + vec2(-d.x, -d.y))
          - 2.0 * texture(image, tc + vec2(0.0, -d.y)) - texture(image, tc + vec2(d.x, -d.y));
  return gain * sqrt(gx * gx + gy * gy);
"""

EXERCISES.append(Exercise(
    "imaging.sobel_glsl",
    glsl=GLSL("vec4 sobel(vec2 tc, vec2 d)", solution=SOBEL_GLSL,
              host=SobelShaderScene,
              call="fragOutput0 = vec4(sobel(tcoordVCVSOutput, labkitD).rgb, 1.0);",
              uniforms=("image", "gain"),
              size=(128, 128), name="sobel"),
    points=2.0,
    # 8-bit frames of the same float math: rounding moves a pixel by 1/255 at most; a
    # 1-3-1 kernel is 25% brighter on every edge, a missing neighbour far more.
    pixel_tolerance=3 / 255,
    pixel_fraction=0.99,
    hint="gx = (right column − left column) with weights 1, 2, 1 (tc ± d.x), gy likewise "
         "for the rows above and below (tc ± d.y); return gain · sqrt(gx² + gy²).",
    cases=(
        Case(kwargs=dict(image="squares", gain=0.125), name="a checkerboard, gain ⅛",
             hint="Across a 0→1 edge the standard kernel gives 1 + 2 + 1 = 4: 4 · ⅛ = ½."),
        Case(kwargs=dict(image="terrain", gain=1.0), name="terrain, gain 1",
             hint="Edges in every direction: gx and gy each need all six neighbours, and the "
                  "magnitude is sqrt(gx² + gy²), not |gx| + |gy|."),
        Case(kwargs=dict(image="sinc", gain=2.0), name="the sinc hat, gain 2",
             hint="Multiply the magnitude by gain; the frame buffer clips it to [0, 1]."),
    ),
))
