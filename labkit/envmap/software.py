"""The CPU "software reflection": what a perfect mirror shows, computed in numpy.

Re-exported by :mod:`labkit.envmap`. It is the CPU twin the GPU renders of
:mod:`labkit.render.envmap` are checked against, and the place a student's own
``reflect`` and ``sample_cube`` plug in. It rasterises the triangles with a depth
buffer, interpolates position and normal per pixel (perspective-correct) and, like the
lecture's shader, reflects the vector from the eye to the surface point.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, as_vectors, check_choice, check_positive
from labkit.envmap.core import cube_faces
from labkit.envmap.core import reflect as _reflect
from labkit.envmap.core import sample_cube as _sample

__all__ = ["look_at", "rotation_xyz", "software_reflection", "tetrahedron_sphere", "unit_cube"]


def rotation_xyz(theta: ArrayLike) -> NDArray[np.float64]:
    """Return the lecture's modelling rotation ``Rx(θx)·Ry(θy)·Rz(θz)`` (degrees), 3×3.

    Examples
    --------
    >>> np.round(rotation_xyz([90, 0, 0]) @ [0, 0, 1], 12) + 0.0   # +z turns to -y
    array([ 0., -1.,  0.])
    """
    theta = as_finite_array("theta", theta)
    if theta.shape != (3,):
        raise ValueError(f"theta must be three angles (x, y, z) in degrees; got shape "
                         f"{theta.shape}")
    cx, cy, cz = np.cos(np.radians(theta))
    sx, sy, sz = np.sin(np.radians(theta))
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rx @ ry @ rz


def look_at(eye: ArrayLike, target: ArrayLike = (0, 0, 0), up: ArrayLike = (0, 1, 0)
            ) -> NDArray[np.float64]:
    """Return the 4×4 viewing matrix of a camera at `eye` looking at `target` (like MV.js).

    Examples
    --------
    >>> look_at([0, 0, 1]) @ [0, 0, 0, 1]              # the origin is 1 in front
    array([ 0.,  0., -1.,  1.])
    """
    eye = as_vectors("eye", eye)
    forward = as_vectors("target", target) - eye
    if np.linalg.norm(forward) < 1e-12:
        raise ValueError("target must differ from eye")
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, as_vectors("up", up, nonzero=True))
    if np.linalg.norm(right) < 1e-9:
        raise ValueError(f"up must not be parallel to the viewing direction; got {up!r}")
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    view = np.eye(4)
    view[:3, :3] = np.stack([right, true_up, -forward])
    view[:3, 3] = -view[:3, :3] @ eye
    return view


def unit_cube(half: float = 0.5) -> tuple[NDArray, NDArray, NDArray]:
    """Return the lecture's cube, corners ±`half`, with flat normals.

    Returns
    -------
    vertices : (24, 3) ndarray
    triangles : (12, 3) int ndarray
    normals : (24, 3) ndarray

    Examples
    --------
    >>> v, f, n = unit_cube()
    >>> v.shape, f.shape, float(abs(v).max())
    ((24, 3), (12, 3), 0.5)
    """
    half = check_positive("half", half)
    vertices: list[np.ndarray] = []
    normals: list[np.ndarray] = []
    triangles: list[tuple[int, int, int]] = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1.0
            v = np.cross(normal, u)
            base = len(vertices)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                vertices.append(half * (normal + a * u + b * v))
                normals.append(normal)
            triangles += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return np.array(vertices), np.array(triangles, dtype=np.int64), np.array(normals)


def tetrahedron_sphere(subdivisions: int = 5) -> tuple[NDArray, NDArray, NDArray]:
    """Return a unit sphere made, as in the lecture, by subdividing a tetrahedron.

    Each step splits every triangle into four and pushes the new vertices out to the
    sphere; the normals are the vertex positions (smooth shading).

    Returns
    -------
    vertices : (V, 3) ndarray
    triangles : (4·4**subdivisions, 3) int ndarray
    normals : (V, 3) ndarray

    Examples
    --------
    >>> v, f, n = tetrahedron_sphere(2)
    >>> f.shape, bool(np.allclose(np.linalg.norm(v, axis=1), 1))
    ((64, 3), True)
    """
    if isinstance(subdivisions, bool) or not isinstance(subdivisions, (int, np.integer)) or \
            not 0 <= subdivisions <= 7:
        raise ValueError(f"subdivisions must be an integer in 0..7; got {subdivisions!r}")
    vertices = [np.array(p) / np.linalg.norm(p) for p in
                ((0.0, 0.0, -1.0), (0.0, 0.942809, 0.333333), (-0.816497, -0.471405, 0.333333),
                 (0.816497, -0.471405, 0.333333))]
    triangles = [(0, 1, 2), (3, 2, 1), (0, 3, 1), (0, 2, 3)]
    midpoints: dict[tuple[int, int], int] = {}

    def middle(a: int, b: int) -> int:
        key = (min(a, b), max(a, b))
        if key not in midpoints:
            point = vertices[a] + vertices[b]
            vertices.append(point / np.linalg.norm(point))
            midpoints[key] = len(vertices) - 1
        return midpoints[key]

    for _ in range(int(subdivisions)):
        finer = []
        for a, b, c in triangles:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            finer += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        triangles = finer
    points = np.array(vertices)
    return points, np.array(triangles, dtype=np.int64), points.copy()


def _project(eye_points: NDArray, size: tuple[int, int], ortho: float | None,
             view_angle: float | None) -> tuple[NDArray, NDArray]:
    """Pixel coordinates (x right, y down, pixel centres at integers) and depth."""
    width, height = size
    aspect = width / height
    depth = -eye_points[:, 2]
    if view_angle is None:
        assert ortho is not None  # software_reflection checked it: one of the two is given
        half_h = ortho
        x = eye_points[:, 0] / (half_h * aspect)
        y = eye_points[:, 1] / half_h
    else:
        scale = np.tan(np.radians(view_angle) / 2)
        x = eye_points[:, 0] / (depth * scale * aspect)
        y = eye_points[:, 1] / (depth * scale)
    return np.stack([(x + 1) * width / 2 - 0.5, (1 - y) * height / 2 - 0.5], axis=-1), depth


def _rasterise(pixels: NDArray, depth: NDArray, triangles: NDArray, size: tuple[int, int],
               perspective: bool) -> tuple[NDArray, NDArray]:
    """Per pixel: the nearest triangle (−1 for none) and its barycentric weights."""
    width, height = size
    zbuffer = np.full((height, width), np.inf)
    hit = np.full((height, width), -1, dtype=np.int64)
    weights = np.zeros((height, width, 3))
    for index, (a, b, c) in enumerate(triangles):
        if perspective and min(depth[a], depth[b], depth[c]) <= 0:
            continue  # behind the eye: the scenes never need clipping
        pa, pb, pc = pixels[a], pixels[b], pixels[c]
        area = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])
        if abs(area) < 1e-12:
            continue
        x0 = max(int(np.ceil(min(pa[0], pb[0], pc[0]))), 0)
        x1 = min(int(np.floor(max(pa[0], pb[0], pc[0]))), width - 1)
        y0 = max(int(np.ceil(min(pa[1], pb[1], pc[1]))), 0)
        y1 = min(int(np.floor(max(pa[1], pb[1], pc[1]))), height - 1)
        if x0 > x1 or y0 > y1:
            continue
        ys, xs = np.mgrid[y0:y1 + 1, x0:x1 + 1]
        w0 = ((pb[0] - xs) * (pc[1] - ys) - (pb[1] - ys) * (pc[0] - xs)) / area
        w1 = ((pc[0] - xs) * (pa[1] - ys) - (pc[1] - ys) * (pa[0] - xs)) / area
        w2 = 1.0 - w0 - w1
        inside = (w0 >= 0) & (w1 >= 0) & (w2 >= 0)
        if not inside.any():
            continue
        w = np.stack([w0, w1, w2], axis=-1)
        if perspective:  # screen-space weights -> weights of the 3-D attributes
            w = w / depth[[a, b, c]]
            z = 1.0 / w.sum(axis=-1)
            w = w * z[..., None]
        else:
            z = w @ depth[[a, b, c]]
        window = zbuffer[y0:y1 + 1, x0:x1 + 1]
        closer = inside & (z < window)
        window[closer] = z[closer]
        hit[y0:y1 + 1, x0:x1 + 1][closer] = index
        weights[y0:y1 + 1, x0:x1 + 1][closer] = w[closer]
    return hit, weights


def software_reflection(vertices: ArrayLike, triangles: ArrayLike, normals: ArrayLike,
                        faces: Sequence[ArrayLike] | ArrayLike, *,
                        model: ArrayLike | None = None, normal_matrix: ArrayLike | None = None,
                        eye: ArrayLike = (0, 0, 1), target: ArrayLike = (0, 0, 0),
                        up: ArrayLike = (0, 1, 0), ortho: float | None = 2.0,
                        view_angle: float | None = None, size: tuple[int, int] = (512, 512),
                        background: ArrayLike = (255, 255, 255), space: str = "world",
                        filter: str = "nearest",
                        reflect: Callable[[NDArray, NDArray], NDArray] | None = None,
                        sample: Callable[..., NDArray] | None = None,
                        bounces: int = 1, tint: ArrayLike | None = None) -> NDArray[np.uint8]:
    """Render a mirror-finished mesh reflecting the cube map `faces`, in numpy.

    Parameters
    ----------
    vertices, normals : (V, 3) array_like
        Positions and unit normals in model coordinates.
    triangles : (T, 3) int array_like
        Vertex indices.
    faces : six (n, n, 3) arrays or (6, n, n, 3)
        The cube map (uint8 colours), see :func:`labkit.envmap.sample_cube`.
    model : (3, 3) or (4, 4) array_like, optional
        Modelling matrix (default identity).
    normal_matrix : (3, 3) array_like, optional
        What turns model normals into world normals; default the inverse transpose of
        `model` (pass its transpose to reproduce the lecture's bug).
    eye, target, up : 3-vectors
        The camera (``lookAt``).
    ortho : float or None, default: 2.0
        Half-height of an orthographic view (the lecture's ``ortho(-2, 2, -2, 2)``).
    view_angle : float, optional
        Vertical field of view in degrees; when given the view is a perspective one.
    size : (int, int), default: (512, 512)
        Width and height in pixels.
    background : 3-vector or "skybox", default: white
        Colour where no triangle is hit, or the cube map seen along each pixel's ray.
    space : {"world", "eye"}, default: "world"
        Look the map up with R in world coordinates, or (as the lecture's code does)
        with R in eye coordinates.
    filter : {"nearest", "linear"}
    reflect, sample : callable, optional
        Replacements for :func:`labkit.envmap.reflect` and
        :func:`labkit.envmap.sample_cube` (called as ``sample(faces, R)``), e.g. your own.
    bounces : int, default: 1
        1 is environment mapping. More follows each reflected ray to the mesh again (a
        small ray tracer, brute force over the triangles: keep meshes small), which is
        what a concave mirror really shows.
    tint : 3-vector, optional
        The mirror's colour in [0, 1] (real mirrors reflect about 90%), applied once per
        reflection.

    Returns
    -------
    (H, W, 3) uint8 ndarray
        Top row first, like :func:`labkit.render.grab`.

    Examples
    --------
    >>> from labkit.envmap import unit_cube
    >>> six = [np.full((1, 1, 3), c, np.uint8) for c in
    ...        [(255, 0, 0), (0, 255, 0), (0, 0, 255), (0, 255, 255), (255, 255, 0),
    ...         (255, 0, 255)]]
    >>> image = software_reflection(*unit_cube(), six, size=(64, 64))
    >>> image[32, 32].tolist(), image[2, 2].tolist()       # yellow on white
    ([255, 255, 0], [255, 255, 255])
    """
    vertices = as_vectors("vertices", vertices)
    normals = as_vectors("normals", normals, unit=True, atol=1e-4)
    triangles = np.asarray(triangles)
    if triangles.ndim != 2 or triangles.shape[1] != 3 or triangles.dtype.kind not in "iu":
        raise ValueError(f"triangles must be a (T, 3) integer array; got {triangles.dtype} "
                         f"of shape {triangles.shape}")
    if vertices.ndim != 2 or normals.shape != vertices.shape:
        raise ValueError(f"vertices and normals must both be (V, 3); got {vertices.shape} "
                         f"and {normals.shape}")
    if triangles.size and (triangles.min() < 0 or triangles.max() >= len(vertices)):
        raise ValueError(f"triangles must index vertices 0..{len(vertices) - 1}")
    cube = cube_faces(faces)
    check_choice("space", space, ("world", "eye"))
    width, height = (int(v) for v in size)
    if view_angle is None:
        ortho = check_positive("ortho", ortho)
    else:
        view_angle = check_positive("view_angle", view_angle)
    matrix = np.eye(4)
    if model is not None:
        model = as_finite_array("model", model)
        if model.shape not in ((3, 3), (4, 4)):
            raise ValueError(f"model must be 3×3 or 4×4; got {model.shape}")
        matrix[:model.shape[0], :model.shape[1]] = model
    if normal_matrix is None:
        normal_matrix = np.linalg.inv(matrix[:3, :3]).T
    else:
        normal_matrix = as_finite_array("normal_matrix", normal_matrix)
        if normal_matrix.shape != (3, 3):
            raise ValueError(f"normal_matrix must be 3×3; got {normal_matrix.shape}")
    view = look_at(eye, target, up)
    world = vertices @ matrix[:3, :3].T + matrix[:3, 3]
    world_normals = normals @ np.asarray(normal_matrix).T
    eye_points = world @ view[:3, :3].T + view[:3, 3]
    pixels, depth = _project(eye_points, (width, height), ortho, view_angle)
    hit, weights = _rasterise(pixels, depth, triangles, (width, height),
                              perspective=view_angle is not None)

    if isinstance(background, str):
        check_choice("background", background, ("skybox",))
        image = _sky(cube, view, (width, height), ortho, view_angle, sample or _sample, filter)
    else:
        image = np.empty((height, width, 3))
        image[:] = as_finite_array("background", background)[:3]
    covered = hit >= 0
    if covered.any():
        corners = triangles[hit[covered]]
        w = weights[covered][..., None]
        position = (world[corners] * w).sum(axis=1)
        normal = (world_normals[corners] * w).sum(axis=1)
        normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
        camera = np.asarray(eye, dtype=float)
        R = np.asarray((reflect or _reflect)(position - camera, normal), dtype=float)
        reflections = np.ones(len(R))
        for _ in range(int(bounces) - 1):
            position, normal, again = _next_hit(position, R, world, world_normals, triangles)
            if not again.any():
                break
            R[again] = (reflect or _reflect)(R[again], normal[again])
            reflections += again
        if space == "eye":
            R = R @ view[:3, :3].T
        colours = (sample(cube, R) if sample is not None else _sample(cube, R, filter=filter))
        colours = np.asarray(colours, dtype=float)[..., :3]
        if tint is not None:
            tint = as_finite_array("tint", tint)
            colours = colours * tint[:3] ** reflections[:, None]
        image[covered] = colours
    return np.clip(np.rint(image), 0, 255).astype(np.uint8)


def _next_hit(origin: NDArray, direction: NDArray, world: NDArray, normals: NDArray,
              triangles: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """Follow rays to the nearest triangle (Möller–Trumbore).

    Every ray is tested against every triangle. Returns the hit points, interpolated
    unit normals and which rays hit.
    """
    a, b, c = (world[triangles[:, k]] for k in range(3))
    e1, e2 = b - a, c - a
    start = origin + 1e-6 * direction
    best = np.full(len(origin), np.inf)
    position = origin.copy()
    normal = np.zeros_like(origin)
    for index in range(len(triangles)):
        p = np.cross(direction, e2[index])
        det = p @ e1[index]
        ok = np.abs(det) > 1e-12
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        offset = start - a[index]
        u = np.sum(offset * p, axis=-1) * inv
        q = np.cross(offset, e1[index])
        v = np.sum(direction * q, axis=-1) * inv
        t = (q @ e2[index]) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6) & (t < best)
        if hit.any():
            best[hit] = t[hit]
            position[hit] = start[hit] + t[hit, None] * direction[hit]
            w = np.stack([1 - u[hit] - v[hit], u[hit], v[hit]], axis=-1)[..., None]
            n = (normals[triangles[index]][None] * w).sum(axis=1)
            normal[hit] = n / np.linalg.norm(n, axis=-1, keepdims=True)
    return position, normal, np.isfinite(best)


def _sky(cube: NDArray, view: NDArray, size: tuple[int, int], ortho: float | None,
         view_angle: float | None, sample: Callable[..., NDArray], filter: str) -> NDArray:
    """Return the cube map seen along each pixel's ray (world directions)."""
    width, height = size
    ys, xs = np.mgrid[0:height, 0:width]
    x = (xs + 0.5) / width * 2 - 1
    y = 1 - (ys + 0.5) / height * 2
    if view_angle is None:
        local = np.broadcast_to([0.0, 0.0, -1.0], (height, width, 3))
    else:
        scale = np.tan(np.radians(view_angle) / 2)
        local = np.stack([x * scale * width / height, y * scale, -np.ones_like(x)], axis=-1)
    directions = local @ view[:3, :3]  # rows of the view rotation are the camera axes
    try:
        colours = sample(cube, directions, filter=filter)
    except TypeError:
        colours = sample(cube, directions)
    return np.asarray(colours, dtype=float)[..., :3]
