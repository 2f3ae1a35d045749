"""One answer per exercise, written from its statement in the master notebook alone.

Each answer follows what the exercise's markdown says (its formulas, the conventions it
names, the inputs it says to reject) and nothing of the reference's code, so that
``tests/grading/test_registry_statements.py`` can check that the statement is enough
for full marks on the public and the hidden cases. Each value is the source of a
solution cell: it stands alone after ``import numpy as np``, as the grader runs it; a
shader answer assigns the GLSL string.
"""

from __future__ import annotations

__all__ = ["ANSWERS"]

ANSWERS: dict[str, str] = {}

ANSWERS["basics.lambert"] = '''
def lambert(N, L):
    # the dot product over the last axis only, clamped at 0
    dots = np.einsum("...i,...i->...", np.asarray(N, float), np.asarray(L, float))
    return np.clip(dots, 0.0, None)
'''

ANSWERS["envmap.reflect"] = '''
def reflect(I, N):
    I = np.asarray(I, float)
    N = np.asarray(N, float)
    along = (N * I).sum(axis=-1)[..., np.newaxis]
    return I - 2.0 * along * N
'''

_FACE_ST = '''
def _face_st(R):
    """(face, s, t) from the GL table; ties go to x, then y, then z (np.argmax)."""
    R = np.asarray(R, float)
    if np.any(np.abs(R).max(axis=-1) == 0):
        raise ValueError("a zero vector points nowhere")
    rx, ry, rz = R[..., 0], R[..., 1], R[..., 2]
    axis = np.argmax(np.abs(R), axis=-1)
    major = np.take_along_axis(R, axis[..., np.newaxis], axis=-1)[..., 0]
    face = 2 * axis + (major < 0).astype(int)
    table = {0: (-rz, -ry), 1: (rz, -ry), 2: (rx, rz), 3: (rx, -rz), 4: (rx, -ry),
             5: (-rx, -ry)}
    sc = np.zeros_like(major)
    tc = np.zeros_like(major)
    for number, (s_c, t_c) in table.items():
        sc = np.where(face == number, s_c, sc)
        tc = np.where(face == number, t_c, tc)
    ma = np.abs(major)
    return face, (sc / ma + 1.0) / 2.0, (tc / ma + 1.0) / 2.0
'''

ANSWERS["envmap.cube_face_uv"] = _FACE_ST + '''

def cube_face_uv(R):
    return _face_st(R)
'''

ANSWERS["envmap.sample_cube"] = _FACE_ST + '''

def sample_cube(faces, R):
    cube = np.stack([np.asarray(face, float) for face in faces])   # (6, n, n, C)
    face, s, t = _face_st(R)
    n = cube.shape[1]
    i = np.clip(np.floor(s * n).astype(int), 0, n - 1)   # column i follows s
    j = np.clip(np.floor(t * n).astype(int), 0, n - 1)   # row j follows t
    return cube[face, j, i]
'''

ANSWERS["envmap.normal_matrix"] = '''
def normal_matrix(M):
    M = np.asarray(M, float)
    if M.shape not in ((3, 3), (4, 4)):
        raise ValueError(f"M must be 3x3 or 4x4; got shape {M.shape}")
    # a singular 3x3 makes np.linalg.inv raise LinAlgError, a ValueError
    return np.linalg.inv(M[:3, :3]).T
'''

ANSWERS["envmap.refract"] = '''
def refract(I, N, eta):
    I = np.asarray(I, float)
    N = np.asarray(N, float)
    cos_i = (N * I).sum(axis=-1, keepdims=True)
    k = 1.0 - eta * eta * (1.0 - cos_i * cos_i)
    with np.errstate(invalid="ignore"):
        bent = eta * I - (eta * cos_i + np.sqrt(k)) * N
    return np.where(k < 0.0, 0.0, bent)
'''

ANSWERS["envmap.sphere_map_uv"] = '''
def sphere_map_uv(R):
    R = np.asarray(R, float)
    length = np.sqrt((R * R).sum(axis=-1))
    if np.any(length == 0):
        raise ValueError("R must not be a zero vector")
    R = R / length[..., np.newaxis]
    m = 2.0 * np.sqrt(R[..., 0] ** 2 + R[..., 1] ** 2 + (R[..., 2] + 1.0) ** 2)
    return R[..., 0] / m + 0.5, R[..., 1] / m + 0.5
'''

ANSWERS["envmap.mirror_glsl"] = '''
mirror_glsl = """
vec3 mirror(vec3 P, vec3 N, vec3 eye)
{
  vec3 n = normalize(N);
  vec3 incident = P - eye;
  vec3 r = incident - 2.0 * dot(n, incident) * n;
  return texture(actortexture, r).rgb;
}
"""
'''

ANSWERS["bumpmap.height_to_normals"] = '''
def height_to_normals(d, spacing=1.0):
    d = np.asarray(d, float)
    if d.ndim != 2:
        raise ValueError("the height map must be 2-D")
    if not np.all(np.isfinite(d)):
        raise ValueError("heights must be finite")
    if not spacing > 0:
        raise ValueError("spacing must be > 0")
    left = np.concatenate([d[:, :1], d[:, :-1]], axis=1)     # d[r, c - 1], edge repeated
    previous = np.concatenate([d[:1, :], d[:-1, :]], axis=0)  # d[r - 1, c]
    slope_x = (d - left) / spacing
    slope_y = (d - previous) / spacing
    n = np.dstack([-slope_x, -slope_y, np.ones_like(d)])
    return n / np.sqrt((n * n).sum(axis=-1, keepdims=True))
'''

ANSWERS["bumpmap.perturb_normal"] = '''
def perturb_normal(p_u, p_v, d_u, d_v):
    p_u = np.asarray(p_u, float)
    p_v = np.asarray(p_v, float)
    base = np.cross(p_u, p_v)
    size = np.linalg.norm(base, axis=-1)
    if np.any(size == 0):
        raise ValueError("p_u and p_v are parallel: no normal")
    n = base / size[..., np.newaxis]
    du = np.asarray(d_u, float)[..., np.newaxis]
    dv = np.asarray(d_v, float)[..., np.newaxis]
    bent = base + du * np.cross(n, p_v) + dv * np.cross(p_u, n)
    return bent / np.linalg.norm(bent, axis=-1, keepdims=True)
'''

ANSWERS["bumpmap.light_to_tangent_space"] = '''
def light_to_tangent_space(p_u, p_v, L):
    p_u = np.asarray(p_u, float)
    p_v = np.asarray(p_v, float)
    L = np.asarray(L, float)
    normal = np.cross(p_u, p_v)
    size = np.linalg.norm(normal, axis=-1, keepdims=True)
    if np.any(size == 0):
        raise ValueError("p_u and p_v are parallel")
    N = normal / size
    T = p_u / np.linalg.norm(p_u, axis=-1, keepdims=True)
    B = np.cross(N, T)
    return np.stack([(T * L).sum(-1), (B * L).sum(-1), (N * L).sum(-1)], axis=-1)
'''

ANSWERS["bumpmap.bump_glsl"] = '''
bump_glsl = """
vec3 bumpShade(vec2 st, vec3 toLight)
{
  vec3 n = normalize(2.0 * texture(normalMap, st).xyz - vec3(1.0));
  vec3 l = normalize(vec3(dot(toLight, frameT), dot(toLight, frameB), dot(toLight, frameN)));
  return vec3(diffuseProduct * max(dot(n, l), 0.0));
}
"""
'''

ANSWERS["blending.blend"] = '''
def blend(src, dst, sfactor, dfactor):
    s = np.asarray(src, float)
    d = np.asarray(dst, float)
    for name, colour in (("src", s), ("dst", d)):
        if colour.ndim == 0 or colour.shape[-1] != 4:
            raise ValueError(f"{name} must end in an axis of 4 (RGBA)")
        if np.any((colour < 0) | (colour > 1)):
            raise ValueError(f"{name} must lie in [0, 1]")
    s, d = np.broadcast_arrays(s, d)
    four = np.ones_like(s)
    saturate = np.minimum(s[..., 3], 1.0 - d[..., 3])
    constant = np.zeros(4)                       # gl.blendColor's default
    named = {
        "ZERO": 0.0 * four, "ONE": four,
        "SRC_COLOR": s, "DST_COLOR": d,
        "SRC_ALPHA": s[..., 3:] * four, "DST_ALPHA": d[..., 3:] * four,
        "CONSTANT_COLOR": constant * four, "CONSTANT_ALPHA": constant[3] * four,
        "SRC_ALPHA_SATURATE": np.stack([saturate, saturate, saturate,
                                        np.ones_like(saturate)], axis=-1),
    }
    for base in ("SRC_COLOR", "DST_COLOR", "SRC_ALPHA", "DST_ALPHA", "CONSTANT_COLOR",
                 "CONSTANT_ALPHA"):
        named["ONE_MINUS_" + base] = 1.0 - named[base]
    for which, factor in (("sfactor", sfactor), ("dfactor", dfactor)):
        if factor not in named:
            raise ValueError(f"{which} {factor!r} is unknown; valid: {sorted(named)}")
    return np.clip(named[sfactor] * s + named[dfactor] * d, 0.0, 1.0)
'''

ANSWERS["blending.over"] = '''
def over(src, dst):
    s = np.asarray(src, float)
    d = np.asarray(dst, float)
    if np.any((s < 0) | (s > 1)) or np.any((d < 0) | (d > 1)):
        raise ValueError("values must lie in [0, 1]")
    a_s, a_d = s[..., 3:], d[..., 3:]
    alpha = a_s + (1.0 - a_s) * a_d
    colour = s[..., :3] * a_s + (1.0 - a_s) * (d[..., :3] * a_d)   # premultiplied
    rgb = np.where(alpha > 0, colour / np.where(alpha > 0, alpha, 1.0), 0.0)
    return np.concatenate([rgb, alpha], axis=-1)
'''

ANSWERS["blending.fog_factor"] = '''
def fog_factor(z, mode="linear", *, start=0.0, end=1.0, density=1.0):
    z = np.asarray(z, float)
    if mode not in ("linear", "exp", "exp2"):
        raise ValueError(f"mode must be 'linear', 'exp' or 'exp2'; got {mode!r}")
    if mode == "linear" and end == start:
        raise ValueError("linear fog needs end != start")
    factors = {"linear": lambda: (end - z) / (end - start),
               "exp": lambda: np.exp(-density * z),
               "exp2": lambda: np.exp(-np.square(density * z))}
    return np.clip(factors[mode](), 0.0, 1.0)
'''

ANSWERS["blending.back_to_front"] = '''
def back_to_front(polygons):
    depth = [float(np.mean([vertex[2] for vertex in polygon])) for polygon in polygons]
    return sorted(range(len(depth)), key=lambda index: -depth[index])  # sorted is stable
'''

ANSWERS["blending.fog_glsl"] = '''
fog_glsl = """
vec3 applyFog(vec3 colour, float z)
{
  float f = 1.0;
  if (fogMode == 0)
    f = (fogEnd - z) / (fogEnd - fogStart);
  if (fogMode == 1)
    f = exp(-fogDensity * z);
  if (fogMode == 2)
  {
    float q = fogDensity * z;
    f = exp(-q * q);
  }
  f = clamp(f, 0.0, 1.0);
  return mix(fogColor, colour, f);
}
"""
'''

ANSWERS["imaging.enhance"] = '''
def enhance(img):
    f = np.asarray(img, float)
    if f.ndim not in (2, 3):
        raise ValueError("img must be 2-D or 3-D")
    h, w = f.shape[:2]
    g = np.pad(f, [(1, 1), (1, 1)] + [(0, 0)] * (f.ndim - 2), mode="edge")
    right, left = g[1:h + 1, 2:w + 2], g[1:h + 1, 0:w]
    up, down = g[2:h + 2, 1:w + 1], g[0:h, 1:w + 1]
    out = np.clip(10.0 * np.abs(right - left) + 10.0 * np.abs(up - down), 0.0, 1.0)
    if f.ndim == 3 and f.shape[2] == 4:
        out[..., 3] = 1.0
    return out
'''

ANSWERS["imaging.sobel"] = '''
def sobel(img):
    f = np.asarray(img, float)
    if f.ndim not in (2, 3):
        raise ValueError("img must be 2-D or 3-D")
    h, w = f.shape[:2]
    g = np.pad(f, [(1, 1), (1, 1)] + [(0, 0)] * (f.ndim - 2), mode="edge")

    def near(row, col):          # the neighbour `row` rows and `col` columns away
        return g[1 + row:1 + row + h, 1 + col:1 + col + w]

    gx = sum(weight * (near(row, 1) - near(row, -1))
             for row, weight in ((-1, 1.0), (0, 2.0), (1, 1.0)))
    gy = sum(weight * (near(1, col) - near(-1, col))
             for col, weight in ((-1, 1.0), (0, 2.0), (1, 1.0)))
    out = np.hypot(gx, gy)
    if f.ndim == 3 and f.shape[2] == 4:
        out[..., 3] = 1.0
    return out
'''

ANSWERS["imaging.pseudo_color"] = '''
def pseudo_color(img):
    a = np.asarray(img, float)
    if a.ndim == 2:
        a = np.repeat(a[..., np.newaxis], 3, axis=-1)
    elif a.ndim != 3 or a.shape[-1] not in (3, 4):
        raise ValueError("img must be (H, W), (H, W, 3) or (H, W, 4)")
    out = a.copy()
    green = a[..., 1]
    out[..., 1] = np.where(green < 0.5, 2.0 * green, 2.0 - 2.0 * green)
    out[..., 2] = 1.0 - a[..., 2]
    return out
'''

ANSWERS["imaging.float_to_rgba8"] = '''
def float_to_rgba8(x):
    x = np.asarray(x, float)
    if np.any(x < 0) or np.any(x >= 1):
        raise ValueError("x must lie in [0, 1)")
    digits = [np.floor(x * 256.0 ** k) % 256 for k in (1, 2, 3, 4)]
    return np.stack(digits, axis=-1).astype(np.uint8)
'''

ANSWERS["imaging.accumulate"] = '''
def accumulate(frames, weights=None):
    images = []
    for frame in frames:
        frame = np.asarray(frame)
        images.append(frame / 255.0 if frame.dtype == np.uint8 else frame.astype(float))
    if len({image.shape for image in images}) > 1:
        raise ValueError("the frames differ in shape")
    w = np.ones(len(images)) if weights is None else np.asarray(weights, float)
    w = w / w.sum()
    return sum(weight * image for weight, image in zip(w, images))
'''

ANSWERS["imaging.sobel_glsl"] = '''
sobel_glsl = """
vec4 sobel(vec2 tc, vec2 d)
{
  vec4 gx = vec4(0.0);
  vec4 gy = vec4(0.0);
  for (int k = -1; k <= 1; ++k)
  {
    float w = (k == 0) ? 2.0 : 1.0;
    float o = float(k);
    gx += w * (texture(image, tc + vec2(d.x, o * d.y)) - texture(image, tc + vec2(-d.x, o * d.y)));
    gy += w * (texture(image, tc + vec2(o * d.x, d.y)) - texture(image, tc + vec2(o * d.x, -d.y)));
  }
  return gain * sqrt(gx * gx + gy * gy);
}
"""
'''

ANSWERS["fractals.escape_count"] = '''
def escape_count(cx, cy, max_iter=100):
    x = y = 0.0
    for k in range(max_iter):
        x, y = x * x - y * y + cx, 2.0 * x * y + cy     # both from the old pair
        if x * x + y * y > 4.0:
            return k
    return max_iter
'''

ANSWERS["fractals.mandelbrot_numpy"] = '''
def mandelbrot_numpy(width, height, center=(-0.5, 0.0), size=3.0, max_iter=100):
    cx, cy = center
    tall = size * height / width
    x = np.linspace(cx - size / 2, cx + size / 2, width)
    y = np.linspace(cy - tall / 2, cy + tall / 2, height)     # row 0 at the bottom
    c = x[np.newaxis, :] + 1j * y[:, np.newaxis]
    z = np.zeros_like(c)
    counts = np.full(c.shape, max_iter)
    alive = np.ones(c.shape, dtype=bool)
    for k in range(max_iter):
        z[alive] = z[alive] ** 2 + c[alive]
        out = alive & (z.real ** 2 + z.imag ** 2 > 4.0)
        counts[out] = k
        alive &= ~out
    return counts
'''

ANSWERS["fractals.chaos_game_path"] = '''
def chaos_game_path(start, vertices, choices):
    corners = np.asarray(vertices, float)
    picks = np.asarray(choices)
    if not np.all(np.isin(picks, (0, 1, 2))):
        raise ValueError("choices must be 0, 1 or 2")
    p = np.asarray(start, float)
    visited = []
    for corner in picks:
        p = (p + corners[corner]) / 2.0
        visited.append(p)
    return np.array(visited)
'''

ANSWERS["fractals.mandelbrot_glsl"] = '''
mandelbrot_glsl = """
vec4 mandelbrot(vec2 fragCoord)
{
  float i = fragCoord.x - 0.5;
  float j = fragCoord.y - 0.5;
  float w = pixels.x;
  float h = pixels.y;
  float cx = center.x + size * (i / (w - 1.0) - 0.5);
  float cy = center.y + size * (h / w) * (j / (h - 1.0) - 0.5);
  float x = 0.0;
  float y = 0.0;
  int count = maxIter;
  for (int k = 0; k < maxIter; ++k)
  {
    float next = x * x - y * y + cx;
    y = 2.0 * x * y + cy;
    x = next;
    if (x * x + y * y > 4.0)
    {
      count = k;
      break;
    }
  }
  return vec4(vec3(float(count) / float(maxIter)), 1.0);
}
"""
'''
