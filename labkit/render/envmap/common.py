"""What lecture 1's scenes share: the mirror scene, its cube maps, the cameras, the toggles."""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit import envmap
from labkit.render import textures
from labkit.render.controls import Control, Dropdown, Toggle
from labkit.render.meshes import polydata
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["ENVIRONMENTS", "MirrorScene", "environment_faces", "lecture_toggles",
           "orbit_eye", "sphere_geometry", "view_eye", "view_matrix"]

#: The cube maps a scene can reflect.
ENVIRONMENTS = ("six colours", "room")


def environment_faces(name: str) -> np.ndarray:
    """Return the ``(6, n, n, 3)`` uint8 faces of the environment named `name`.

    The room's faces are drawn once, then kept on disk (:mod:`labkit.render._cache`).
    """
    from labkit.envmap import textures as made

    if name == "six colours":
        return made.six_colour_faces()
    if name == "room":
        import PIL

        from labkit.render._cache import kept_arrays

        # Pillow draws the face names: its version is part of the recipe.
        return kept_arrays(f"envmap.room_faces(128) with Pillow {PIL.__version__}",
                           lambda: (made.room_faces(128),), code=(made,))[0]
    raise ValueError(f"environment must be one of {ENVIRONMENTS}; got {name!r}")


def sphere_geometry(subdivisions: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the lecture's mirror sphere, ``envmap.tetrahedron_sphere(subdivisions)``.

    The (vertices, triangles, normals) are made once and kept on disk; the exact frame's
    sphere has 5 subdivisions, a preview's fewer.
    """
    from labkit.envmap import software
    from labkit.render._cache import kept_arrays

    vertices, triangles, normals = kept_arrays(
        f"envmap.tetrahedron_sphere({subdivisions})",
        lambda: software.tetrahedron_sphere(subdivisions), code=(software,))
    return vertices, triangles, normals


def orbit_eye(radius: float, theta: float, phi: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the lecture's orbiting eye and an up vector never parallel to the view.

    The eye is ``r(sin θ cos φ, sin θ sin φ, cos θ)``, `theta` and `phi` in degrees.
    """
    t, p = np.radians(theta), np.radians(phi)
    eye = radius * np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])
    up = np.array([0.0, 1.0, 0.0])
    if np.linalg.norm(np.cross(eye / radius, up)) < 1e-3:
        up = np.array([0.0, 0.0, -1.0 if eye[1] > 0 else 1.0])
    return eye, up


def view_eye(radius: float, azimuth: float, elevation: float) -> np.ndarray:
    """Return an eye at `radius` from the origin, turned about +y and raised.

    `azimuth` is in degrees around +y from +z, `elevation` in degrees up.
    """
    a, e = np.radians(azimuth), np.radians(elevation)
    return radius * np.array([np.cos(e) * np.sin(a), np.sin(e), np.cos(e) * np.cos(a)])


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    # np.cross's products and differences, in its order, without its axis handling
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def view_matrix(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """Return :func:`labkit.envmap.look_at` of three float64 3-vectors, computed faster.

    The same numbers, without checking the arguments or calling numpy's general cross
    product: a live view's camera moves on every frame of a drag (the benchmark
    ``bench_envmap.py`` compares the two). A camera look_at refuses goes to it for its
    error.

    Examples
    --------
    >>> eye, target, up = np.array([1.0, 2, 3]), np.zeros(3), np.array([0.0, 1, 0])
    >>> np.array_equal(view_matrix(eye, target, up), envmap.look_at(eye, target, up))
    True
    """
    forward = target - eye
    length = np.linalg.norm(forward)
    right = _cross(forward / length, up) if length >= 1e-12 else np.zeros(3)
    if np.linalg.norm(right) < 1e-9 or not np.all(np.isfinite(right)):
        return envmap.look_at(eye, target, up)  # raises, saying what is wrong
    forward /= length
    right /= np.linalg.norm(right)
    view = np.eye(4)
    view[:3, :3] = np.stack([right, _cross(right, forward), -forward])
    view[:3, 3] = -view[:3, :3] @ eye
    return view


def lecture_toggles() -> list[Control]:
    """Return the lecture's two toggles: eye-space reflection and Angel's normal matrix."""
    return [Toggle("eye_space", False, "eye space as in the lecture"),
            Toggle("as_coded", False, "as in Angel's example code")]


class MirrorScene(Scene):
    """A mirror mesh reflecting a cube map; subclasses choose mesh, camera and controls.

    Class attributes: `mesh` ("cube" or "sphere"), `eye`, `target`, `up` (the camera
    of a scene whose camera stays put), `ortho` (half-height of a parallel view, or None
    for perspective with `view_angle`), `skybox`. A scene whose camera moves with its
    parameters overrides :meth:`camera`, which both the render and the CPU twin
    (``cpu_render()``, where there is one) read.
    """

    mesh = "cube"
    eye: tuple[float, float, float] = (0.0, 0.0, 1.0)
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    ortho: float | None = 2.0
    view_angle = 40.0
    skybox = False
    mirror_mode = "reflect"  # or "refract", "phong": compiled into the mirror's shader
    lighting = "light kit"  # the shaders read normalMC, which exists only with lights
    #: The subdivisions of the sphere a preview draws (the exact frame's has 5, 4096
    #: triangles, each with a set-up cost in llvmpipe whatever its pixels; 1024 still
    #: look round at a preview's size).
    preview_subdivisions = 4
    #: The mirror is a closed surface seen from outside: its far side is culled.
    closed = True
    _looked: tuple[tuple[bytes, bytes, bytes, bool], int] | None = None
    _modelled: tuple[bytes, bool] | None = None
    sky: Any = None

    def controls(self) -> list[Control]:
        """Return the lecture's toggles and the environment's menu."""
        return [*lecture_toggles(),
                Dropdown("environment", ENVIRONMENTS, "six colours", "environment")]

    # -- building ------------------------------------------------------------------
    def geometry(self, *, coarse: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the mirror's (vertices, triangles, normals) in model coordinates.

        With `coarse`, the surface a preview draws (the sphere with fewer triangles).
        """
        if self.mesh == "cube":
            return envmap.unit_cube()
        return sphere_geometry(self.preview_subdivisions if coarse else 5)

    def mirror_meshes(self) -> dict[str, Any]:
        """Return the mirror's mesh, and as `coarse` a preview's where it has fewer triangles."""
        fine, coarse = self.geometry(), self.geometry(coarse=True)
        meshes = {"mesh": polydata(*fine)}
        if len(coarse[1]) < len(fine[1]):
            meshes["coarse"] = polydata(*coarse)
        return meshes

    def build(self, plotter: Any) -> None:
        """Add the mirror (and the skybox, and a subclass's extras) with every cube map."""
        from labkit.render.envmap import gpu

        self._plotter = plotter
        self._looked = self._modelled = None  # look()'s and set_model()'s last (a new plotter)
        self._textures = {name: textures.cube_texture(environment_faces(name))
                          for name in ENVIRONMENTS}
        self._environment = "six colours"
        texture = self._textures[self._environment]
        self.mirror = gpu.MirrorActor(plotter, texture=texture, mode=self.mirror_mode,
                                      closed=self.closed,
                                      **self.mirror_meshes())
        # The sky after the mirror, so the depth test spares the pixels the mirror covers.
        self.sky = gpu.add_skybox(plotter, texture) if self.skybox else None
        self.extra_build(plotter)
        self.look(*self.camera(**self.params))

    def extra_build(self, plotter: Any) -> None:
        """Add a subclass's further actors, after the mirror and the sky."""

    def camera(self, *args: Any, **params: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(eye, target, up)`` for the parameters, a pure function of them.

        This one is the class's fixed camera. Like :meth:`Scene.update` it is called with
        keywords only, and a subclass names the parameters it reads as keyword-only
        arguments (``camera(self, *, azimuth, **_)``).
        """
        return (np.array(self.eye, float), np.array(self.target, float),
                np.array(self.up, float))

    def look(self, eye: Any, target: Any = (0.0, 0.0, 0.0), up: Any = (0.0, 1.0, 0.0), *,
             eye_space: bool = False) -> np.ndarray:
        """Place the camera, tell the shaders, and return the viewing matrix.

        Nothing is done when the camera is where the last call put it: a control that
        leaves the camera alone costs no camera work.
        """
        camera = self._plotter.renderer.GetActiveCamera()
        eye, target, up = (np.asarray(a, dtype=float).reshape(3) for a in (eye, target, up))
        key = (eye.tobytes(), target.tobytes(), up.tobytes(), eye_space)
        if self._looked != (key, camera.GetMTime()):
            view = view_matrix(eye, target, up)
            place_camera(self._plotter, eye, target, up, ortho=self.ortho,
                         view_angle=self.view_angle,
                         clipping=(0.01, 20.0) if self.ortho else None)
            for actor in self.shaded():
                actor.set_view(eye, view, eye_space=eye_space)
            self.view_matrix = view
        if self.ortho is None:
            self._plotter.renderer.ResetCameraClippingRange()
        self._looked = (key, camera.GetMTime())
        return self.view_matrix

    def shaded(self) -> list[Any]:
        """Return every MirrorActor whose shader needs the eye (mirror, skybox, extras)."""
        return [a for a in (self.sky, self.mirror) if a is not None]

    def draw(self, *, scale: int = 1) -> np.ndarray:
        """Draw as :meth:`Scene.draw` does, a preview (`scale` > 1) with coarse meshes."""
        self.use_coarse(scale > 1)
        return super().draw(scale=scale)

    def use_coarse(self, coarse: bool) -> None:
        """Draw the meshes with fewer triangles (a preview's) or the exact frame's."""
        for actor in self.shaded():
            actor.use_coarse(coarse)

    # -- updating ------------------------------------------------------------------
    def set_environment(self, name: str) -> None:
        """Reflect the environment named `name` (one of :data:`ENVIRONMENTS`)."""
        if name not in self._textures:
            raise ValueError(f"environment must be one of {ENVIRONMENTS}; got {name!r}")
        if name != self._environment:
            self._environment = name
            for actor in self.shaded():
                actor.set_texture(self._textures[name])

    def set_model(self, model: np.ndarray, *, as_coded: bool) -> None:
        """Turn the mirror; "as coded" hands the shader the untransposed normal matrix."""
        key = (np.asarray(model, dtype=float).tobytes(), as_coded)
        if key == self._modelled:
            return
        normal = np.linalg.inv(model).T
        self.mirror.set_model(model, normal.T if as_coded else normal)
        self._modelled = key

    def mirror_cpu_render(self, **options: Any) -> np.ndarray:
        """Return :func:`labkit.envmap.software_reflection` of this scene's mirror.

        The mirror is seen by :meth:`camera` at the current parameters; `options` go to
        :func:`~labkit.envmap.software_reflection`.
        """
        p = self.params
        eye, target, up = self.camera(**p)
        options.setdefault("space", "eye" if p.get("eye_space") else "world")
        return envmap.software_reflection(
            *self.geometry(), environment_faces(p.get("environment", "room")), eye=eye,
            target=target, up=up, ortho=self.ortho,
            view_angle=None if self.ortho is not None else self.view_angle, size=self.size,
            **options)
