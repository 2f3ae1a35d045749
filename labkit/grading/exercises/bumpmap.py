"""The exercises of ``02_bump_maps``.

Normals from heights, Blinn's perturbed normal, the light in tangent space, and the bump
shader's diffuse term.
"""

from __future__ import annotations

import numpy as np

from labkit import bumpmap
from labkit.grading.exercise import Case, Exercise
from labkit.grading.shader_exercise import GLSL
from labkit.render.bumpmap.exercise import BumpShaderScene

__all__ = ["EXERCISES"]

_ramp = [[0.0, 1.0, 2.0], [0.0, 1.0, 2.0], [0.0, 1.0, 2.0]]
_step = [[0.0, 0.0, 0.0], [0.0, 1.0, 1.0], [0.0, 1.0, 1.0]]

EXERCISES = [
    Exercise(
        "bumpmap.height_to_normals",
        reference=bumpmap.height_to_normals,
        points=3.0,
        hint="Use the slides' backward differences d[r, c] − d[r, c−1] (along x) and "
             "d[r, c] − d[r−1, c] (along y), divided by spacing, with the edge value "
             "repeated beyond the border (so the first column's x-slope is 0); the normal "
             "is (−∂d/∂x, −∂d/∂y, 1) made unit length.",
        cases=(
            Case((np.zeros((3, 4)),), name="flat ground",
                 hint="No slope: every normal is (0, 0, 1); the result has shape (H, W, 3)."),
            Case((_ramp,), name="ramp rising along +x (columns)",
                 hint="Columns run along +x: the slope along a row tilts the normal to −x."),
            Case((np.array(_ramp).T.tolist(),), name="ramp rising along +y (rows)"),
            Case((_ramp, 0.5), name="spacing 0.5 doubles the slope"),
            Case((_step,), name="a raised corner"),
            Case(([1.0, 2.0, 3.0],), raises="ValueError",
                 name="a height map that is not 2-D (1-D)",
                 hint="A height map must be 2-D: raise ValueError."),
            Case(([[0.0, np.nan], [0.0, 0.0]],), raises="ValueError",
                 name="a NaN or infinite height (NaN)",
                 hint="Reject NaN and infinite heights with ValueError."),
            Case((_ramp, 0.0), raises="ValueError", name="spacing ≤ 0 (0)",
                 hint="spacing must be > 0: raise ValueError."),
        ),
    ),
    Exercise(
        "bumpmap.perturb_normal",
        reference=bumpmap.perturb_normal,
        points=3.0,
        hint="n' ∝ p_u × p_v + d_u (n × p_v) + d_v (p_u × n) with n = unit(p_u × p_v) — "
             "note p_u × n, not the slide's n × p_u — then normalise. Work over the last "
             "axis so arrays of points work too.",
        cases=(
            Case(([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.0, 0.0), name="flat plane",
                 hint="Without slope the normal is unit(p_u × p_v)."),
            Case(([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.5, 0.0), name="plane, slope in u",
                 hint="For p = (u, v, 0) the answer is unit(−d_u, −d_v, 1)."),
            Case(([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.0, 0.5), name="plane, slope in v",
                 hint="The slide's n × p_u gives +d_v here: the sign must be p_u × n."),
            Case(([2.0, 0.0, 0.0], [0.0, 0.0, -1.0], 0.3, -0.2),
                 name="the lecture's square (p_v = −z), p_u of length 2"),
            Case((np.array([[0.0, 1.0, 0.0], [-0.6, 0.0, 0.8]]),
                  np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]),
                  np.array([0.1, -0.4]), np.array([0.2, 0.0])),
                 name="two points at once", hint="Cross products and norms over axis −1."),
            Case(([1.0, 0.0, 0.0], [3.0, 0.0, 0.0], 0.1, 0.1), raises="ValueError",
                 name="p_u and p_v are parallel (p_v = 3 p_u)",
                 hint="p_u × p_v = 0 has no normal: raise ValueError."),
        ),
    ),
    Exercise(
        "bumpmap.light_to_tangent_space",
        reference=bumpmap.light_to_tangent_space,
        points=2.0,
        hint="Build the frame: T = p_u/|p_u|, N = (p_u × p_v)/|p_u × p_v|, B = N × T; then "
             "return (T·L, B·L, N·L), each a sum over the last axis.",
        cases=(
            Case(([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 2.0, 0.0]),
                 name="the lecture's square, light straight above",
                 hint="For the square T = +x, B = −z, N = +y: the light above is (0, 0, 2)."),
            Case(([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [2.5, 2.0, 5.0]),
                 name="the lecture's square, light at the side"),
            Case(([3.0, 0.0, 0.0], [0.0, 0.5, 0.0], [1.0, 2.0, 3.0]),
                 name="tangents of any length", hint="Normalise T and N; only B comes out unit "
                                                     "by itself."),
            Case(([2.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 2.0, 3.0]),
                 name="tangents that are not perpendicular",
                 hint="B is N × T, not p_v: a sheared patch's p_v leans toward T."),
            Case((np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
                  np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
                  np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])),
                 name="two points at once"),
            Case(([1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 1.0]), raises="ValueError",
                 name="p_u and p_v are parallel (p_v = 2 p_u)",
                 hint="p_u × p_v = 0: raise ValueError."),
        ),
    ),
]

#: The reference solution of the shader exercise: the lecture's bump shader, diffuse in
#: tangent space, the light taken into the square's frame per fragment.
BUMP_GLSL = """\
  // the map holds 0.5 n + 0.5 in tangent space (x along T, y along B, z along N)
  vec3 N = normalize(texture(normalMap, st).rgb * 2.0 - 1.0);
  vec3 L = normalize(vec3(dot(frameT, toLight), dot(frameB, toLight), dot(frameN, toLight)));
  float kd = max(dot(N, L), 0.0);
  return vec3(diffuseProduct * kd);
"""

EXERCISES.append(Exercise(
    "bumpmap.bump_glsl",
    glsl=GLSL("vec3 bumpShade(vec2 st, vec3 toLight)", solution=BUMP_GLSL,
              host=BumpShaderScene,
              call=("//VTK::Light::Impl\n"
                    "  gl_FragData[0] = vec4(clamp(bumpShade(tcoordVCVSOutput, "
                    "lightPositionMC - bumpPositionMC), 0.0, 1.0), 1.0);"),
              uniforms=("normalMap", "frameT", "frameB", "frameN", "diffuseProduct"),
              size=(192, 192), name="bump"),
    points=2.0,
    # The reference's own arithmetic in float32: a level of rounding at most. The bump is
    # the outline of a square, 0.3% of the frame: swapped s and t change only those
    # pixels (by ~110 levels), so at most 0.1% may be off.
    pixel_tolerance=3 / 255,
    pixel_fraction=0.999,
    hint="N = normalize(2·texture(normalMap, st).rgb − 1); L = normalize(toLight in the "
         "frame (frameT, frameB, frameN)); return diffuseProduct · max(N·L, 0).",
    cases=(
        Case(kwargs=dict(theta=0.0), name="light in front",
             hint="Decode the map (2c − 1) and normalise both vectors: an unnormalised "
                  "toLight is far longer than 1."),
        Case(kwargs=dict(theta=90.0), name="light to the right",
             hint="The light must be in tangent space: (T·L, B·L, N·L). st is (s, t) in "
                  "that order."),
        Case(kwargs=dict(theta=225.0), name="light behind and to the left",
             hint="max(N·L, 0): a face turned away from the light is black, not negative."),
    ),
))
