"""The exercises of ``01_environment_maps``.

Reflect, cube-map face selection and look-up, the normal matrix, refract, sphere-map
coordinates, and the mirror's shader.
"""

from __future__ import annotations

import numpy as np

from labkit import envmap
from labkit.grading.exercise import Case, Exercise
from labkit.grading.shader_exercise import GLSL
from labkit.render.envmap.exercise import MirrorShaderScene

_s = float(np.sqrt(0.5))
_ROT_X30 = envmap.rotation_xyz([30.0, 0.0, 0.0])
_ROT_SCALE = envmap.rotation_xyz([0.0, 40.0, 20.0]) @ np.diag([1.0, 3.0, 0.5])
_MODEL_VIEW = np.eye(4)
_MODEL_VIEW[:3, :3] = envmap.rotation_xyz([10.0, 20.0, 30.0]) @ np.diag([2.0, 2.0, 1.0])
_MODEL_VIEW[:3, 3] = (0.0, 0.0, -3.0)

# The lecture's room: six one-texel faces, +x red ... -z magenta.
_SIX = [[[[255, 0, 0]]], [[[0, 255, 0]]], [[[0, 0, 255]]], [[[0, 255, 255]]],
        [[[255, 255, 0]]], [[[255, 0, 255]]]]
# Six 2×2 faces whose texel [j][i] of face f is (f, j, i): the answer says which texel.
_NUMBERED = [[[[f, j, i] for i in range(2)] for j in range(2)] for f in range(6)]

EXERCISES = [
    Exercise(
        "envmap.reflect",
        reference=envmap.reflect,
        points=2.0,
        hint="GLSL's reflect(I, N) is I - 2 (N·I) N, with I pointing from the eye to the "
             "surface. Sum N*I over the last axis only and keep that axis for broadcasting.",
        cases=(
            Case(([0.0, 0.0, -1.0], [0.0, 0.0, 1.0]), name="head-on mirror",
                 hint="Looking straight at a mirror you see straight back: (0, 0, 1)."),
            Case(([1.0, -1.0, 0.0], [0.0, 1.0, 0.0]), name="45° onto the floor"),
            Case(([0.3, 0.2, -0.5], [0.0, 0.0, 1.0]), name="the lecture's front face",
                 hint="On the front face R = (x, y, 0.5): the minus sign of I − 2(N·I)N "
                      "matters."),
            Case((np.array([[0.0, 0.0, -1.0], [1.0, 2.0, 3.0]]),
                  np.array([[0.0, 0.0, 1.0], [_s, _s, 0.0]])), name="two at once",
                 hint="Work on (..., 3) arrays: np.sum(N * I, axis=-1, keepdims=True)."),
        ),
    ),
    Exercise(
        "envmap.cube_face_uv",
        reference=envmap.cube_face_uv,
        points=3.0,
        hint="The largest |component| picks the face (0..5 = +x, -x, +y, -y, +z, -z); "
             "then s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2 with sc, tc from the GL table. "
             "Return a tuple (face, s, t).",
        cases=(
            Case(([0.2, 0.5, 1.0],), name="+z face", hint="On +z: sc = rx, tc = -ry."),
            Case(([-2.0, 0.5, 1.0],), name="-x face", hint="On -x: sc = +rz, tc = -ry."),
            Case(([0.25, 1.0, -0.5],), name="+y face", hint="On +y: sc = rx, tc = +rz."),
            Case(([0.1, -0.2, -4.0],), name="-z face", hint="On -z: sc = -rx, tc = -ry."),
            Case((np.array([[1.0, 0.3, -0.6], [0.0, -1.0, 0.5]]),), name="two at once",
                 hint="Vectorise: face, s and t are arrays over the leading axes."),
            Case(([0.0, 0.0, 0.0],), name="zero vector", raises="ValueError",
                 hint="A zero vector points nowhere: raise ValueError."),
        ),
    ),
    Exercise(
        "envmap.sample_cube",
        reference=envmap.sample_cube,
        points=2.0,
        blocks=("labkit.envmap.cube_face_uv",),
        hint="Find (face, s, t), then take texel faces[face][j][i] with i = floor(s·n) and "
             "j = floor(t·n), clamped to 0..n-1 (nearest filtering).",
        cases=(
            Case((_SIX, [0.1, 0.2, 0.5]), name="the lecture's room: +z is yellow"),
            Case((_SIX, [0.0, -1.0, 0.2]), name="the floor is cyan"),
            Case((_NUMBERED, [0.3, 0.6, 1.0]), name="which texel on +z",
                 hint="Row j follows t, column i follows s."),
            Case((_NUMBERED, [1.0, 0.5, -0.9]), name="which texel on +x"),
            Case((_NUMBERED, [1.0, 0.2, -1.0]), name="at the very edge",
                 hint="s or t can be exactly 1 (here s = 1 on +x): clamp the index to n - 1."),
            Case((_NUMBERED, np.array([[0.0, 0.0, -1.0], [0.2, 1.0, 0.1]])), name="two at once"),
        ),
    ),
    Exercise(
        "envmap.normal_matrix",
        reference=envmap.normal_matrix,
        points=2.0,
        hint="Take the upper-left 3×3 of M (translations do not move directions), invert "
             "it and transpose: (M⁻¹)ᵀ. Raise ValueError when M is not 3×3 or 4×4 and "
             "when the 3×3 cannot be inverted.",
        cases=(
            Case((_ROT_X30,), name="a rotation",
                 hint="For a rotation the normal matrix is the rotation itself; the inverse "
                      "alone (the slip in Angel's reflectionMap.js) turns normals the other "
                      "way."),
            Case((np.diag([2.0, 1.0, 0.5]),), name="a non-uniform scale",
                 hint="Squash z by ½ and a slanted normal must tilt *toward* z: "
                      "scale normals by 2 there, not by ½."),
            Case((_ROT_SCALE,), name="rotation times scale",
                 hint="Here neither M, nor M⁻¹, nor Mᵀ is right: only (M⁻¹)ᵀ."),
            Case((_MODEL_VIEW,), name="a 4×4 model-view with a translation",
                 hint="Use M[:3, :3]: the translation column does not act on normals."),
            Case((np.diag([1.0, 0.0, 1.0]),), name="a singular matrix (it flattens y)",
                 raises="ValueError"),
        ),
    ),
    Exercise(
        "envmap.refract",
        reference=envmap.refract,
        points=1.0,
        hint="GLSL: k = 1 - η²(1 - (N·I)²); if k < 0 return the zero vector, else "
             "η I - (η (N·I) + √k) N.",
        cases=(
            Case(([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], 1 / 1.52), name="head-on into glass",
                 hint="Straight in, no bending: (0, 0, -1)."),
            Case(([0.6, 0.0, -0.8], [0.0, 0.0, 1.0], 1 / 1.5), name="37° into glass"),
            Case(([0.6, 0.0, -0.8], [0.0, 0.0, 1.0], 1 / 1.33), name="37° into water"),
            Case(([0.8, 0.0, -0.6], [0.0, 0.0, 1.0], 1.5), name="total internal reflection",
                 hint="Past the critical angle k < 0: return (0, 0, 0)."),
            Case((np.array([[0.0, 0.6, -0.8], [0.8, 0.0, -0.6]]), [0.0, 0.0, 1.0], 1.5),
                 name="two at once, one reflected totally",
                 hint="Use np.where(k < 0, 0, ...) so each vector gets its own answer."),
        ),
    ),
    Exercise(
        "envmap.sphere_map_uv",
        reference=envmap.sphere_map_uv,
        points=1.0,
        hint="Normalise R, then m = 2·sqrt(Rx² + Ry² + (Rz + 1)²), s = Rx/m + ½, "
             "t = Ry/m + ½ (GL_SPHERE_MAP). Return the pair (s, t).",
        cases=(
            Case(([0.0, 0.0, 1.0],), name="straight back to the eye",
                 hint="R = (0, 0, 1) is the centre of the map: (½, ½)."),
            Case(([1.0, 0.0, 0.0],), name="to the right",
                 hint="m = 2√2 here, so s = 1/(2√2) + ½ ≈ 0.854."),
            Case(([0.0, -0.6, 0.8],), name="down and back"),
            Case(([0.0, 3.0, 4.0],), name="not a unit vector",
                 hint="Normalise R first: (0, 3, 4) is the direction (0, 0.6, 0.8)."),
            Case((np.array([[0.6, 0.0, -0.8], [0.0, 0.0, 1.0]]),), name="two at once"),
            Case(([0.0, 0.0, 0.0],), name="zero vector", raises="ValueError"),
        ),
    ),
]

#: The reference solution of the shader exercise: the lecture's reflection map in the
#: fragment shader, in world coordinates.
MIRROR_GLSL = """\
  // the incident vector runs from the eye to the surface, as in the lecture
  vec3 I = P - eye;
  vec3 R = reflect(I, normalize(N));
  return texture(actortexture, R).rgb;
"""

EXERCISES.append(Exercise(
    "envmap.mirror_glsl",
    glsl=GLSL("vec3 mirror(vec3 P, vec3 N, vec3 eye)", solution=MIRROR_GLSL,
              host=MirrorShaderScene,
              call=("fragOutput0 = vec4(clamp(mirror(envPosition, envNormal, envEye), 0.0, 1.0), "
                    "1.0);"),
              uniforms=("actortexture",),
              size=(192, 192), live_size=(320, 320), name="mirror"),
    points=2.0,
    # Nearest-texel look-ups of the same vector: only where two texels meet can float
    # rounding pick the other one (a few pixels); a wrong direction moves whole walls.
    pixel_tolerance=8 / 255,
    pixel_fraction=0.98,
    hint="I = P − eye (from the eye to the surface), R = reflect(I, normalize(N)), then "
         "texture(actortexture, R).rgb, all in world coordinates.",
    cases=(
        Case(kwargs=dict(azimuth=0.0, elevation=0.0), name="seen head-on",
             hint="The centre of the sphere faces the eye and shows the wall behind the "
                  "eye: the incident vector points from the eye to the surface."),
        Case(kwargs=dict(azimuth=30.0, elevation=15.0), name="from the side and above",
             hint="Look the map up with the world-space R: P, N and eye are all in world "
                  "coordinates; no view matrix."),
        Case(kwargs=dict(azimuth=-120.0, elevation=-40.0), name="from behind and below",
             hint="From below, the floor and the ceiling swap if R is turned by the view: "
                  "look up the world-space R."),
    ),
))
