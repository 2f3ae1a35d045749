"""A dynamic cube map: six 90° cameras at the mirror's centre, every frame.

A static map holds the room only; the balls circling the mirror are missing from it.
Rendering the scene (without the mirror) six times from the mirror's centre, one camera
per cube face, and using those pictures as the cube map puts them into the reflection,
as three.js's ``CubeCamera`` does.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator
from typing import Any

import numpy as np

from labkit.render import textures
from labkit.render.controls import Control, Dropdown, Slider, Toggle
from labkit.render.envmap.capture import capture_faces
from labkit.render.envmap.common import ENVIRONMENTS, MirrorScene, environment_faces, view_eye

__all__ = ["DynamicCubeMap"]

_BALLS = (((1.0, 0.45, 0.1), 0.0, 0.4), ((0.1, 0.75, 0.2), 120.0, -0.3),
          ((0.2, 0.35, 1.0), 240.0, 0.6))  # colour, phase (°), height


@functools.lru_cache(maxsize=1)
def _ball() -> Any:
    """One mesh for every ball (each actor places its own), made once."""
    import pyvista as pv

    return pv.Sphere(radius=0.45, theta_resolution=32, phi_resolution=32)


class DynamicCubeMap(MirrorScene):
    """A mirror sphere with three balls circling it in the labelled room.

    Parameters: ``orbit`` (degrees the balls have turned), ``dynamic`` (render the cube
    map from the mirror's centre each frame, or use the static room map), ``map_size``
    (pixels of each captured face), ``azimuth``, ``elevation``, ``environment``.
    """

    mesh = "sphere"
    ortho = None
    view_angle = 40.0
    skybox = True
    radius = 6.0
    orbit_params = ("azimuth", "elevation")

    def __init__(self, **params: Any) -> None:
        self._captures: dict[int, Any] = {}  # capture windows, by face size
        super().__init__(**params)

    def controls(self) -> list[Control]:
        """Return the balls' orbit, the dynamic toggle, the face size, eye and room."""
        return [
            Slider("orbit", 0, 360, 100, step=1, description="balls' orbit (°)"),
            Toggle("dynamic", True, "dynamic cube map (six cameras each frame)"),
            Dropdown("map_size", (64, 128, 256), 128, "captured face size"),
            Slider("azimuth", -180, 180, 25, step=1, description="azimuth (°)"),
            Slider("elevation", -80, 80, 15, step=1, description="elevation (°)"),
            Dropdown("environment", ENVIRONMENTS, "room", "environment"),
        ]

    def _add_balls(self, plotter: Any) -> list[Any]:
        """Add the three balls, their far sides culled, and return their actors.

        In software a ball's triangles cost as much as its pixels, hence the culling.
        One ball is made by PyVista; the others share its mapper, with a copy of its
        look in their colours, since an ``add_mesh`` costs far more than a plain actor.
        """
        import pyvista as pv
        from vtkmodules.vtkRenderingCore import vtkActor, vtkProperty

        first = plotter.add_mesh(_ball(), color=_BALLS[0][0], smooth_shading=True,
                                 ambient=0.25, diffuse=0.75, specular=0.3, culling="back")
        balls = [first]
        for colour, _, _ in _BALLS[1:]:
            ball = vtkActor()
            ball.SetMapper(first.GetMapper())
            look = vtkProperty()
            look.DeepCopy(first.GetProperty())
            look.SetColor(*pv.Color(colour).float_rgb)
            ball.SetProperty(look)
            plotter.renderer.AddActor(ball)
            balls.append(ball)
        return balls

    @staticmethod
    def _coarse_balls(plotter: Any, balls: list[Any]) -> list[Any]:
        """Add and return a preview's balls, hidden until :meth:`use_coarse`.

        They have a quarter of the triangles, each sharing its ball's look (its
        vtkProperty).
        """
        from vtkmodules.vtkFiltersSources import vtkSphereSource
        from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper

        source = vtkSphereSource()
        source.SetRadius(0.45)
        source.SetThetaResolution(16)
        source.SetPhiResolution(16)
        source.Update()
        coarse = []
        for ball in balls:
            mapper = vtkPolyDataMapper()
            mapper.SetInputData(source.GetOutput())
            mapper.ScalarVisibilityOff()
            actor = vtkActor()
            actor.SetMapper(mapper)
            actor.SetProperty(ball.GetProperty())
            actor.VisibilityOff()
            plotter.renderer.AddActor(actor)
            coarse.append(actor)
        return coarse

    @staticmethod
    def _light(plotter: Any) -> None:
        import pyvista as pv

        plotter.remove_all_lights()
        plotter.add_light(pv.Light(position=(3.0, 8.0, 9.0), focal_point=(0.0, 0.0, 0.0),
                                   light_type="scene light", intensity=1.0))
        plotter.add_light(pv.Light(position=(-6.0, -2.0, -4.0), focal_point=(0.0, 0.0, 0.0),
                                   light_type="scene light", intensity=0.5))

    def extra_build(self, plotter: Any) -> None:
        """Add the lights and the balls, fine and coarse; nothing is captured yet."""
        from labkit.render.plotter import make_plotter

        self._light(plotter)
        self.balls = self._add_balls(plotter)
        self.coarse_balls = self._coarse_balls(plotter, self.balls)
        self._coarse = False
        self._make_capture = make_plotter
        self.faces: np.ndarray | None = None
        # the six faces last captured, and for which (orbit, environment, map_size)
        self._captured_faces: np.ndarray | None = None
        self._captured_for: tuple[float, str, int] | None = None

    def _capture_faces(self, size: int, environment: str, positions: list[np.ndarray]
                       ) -> Iterator[np.ndarray]:
        """Yield the six faces seen from the mirror's centre, ``(size, size, 3)`` each.

        They are drawn in this window's lower-left corner with the mirror hidden (the
        same pixels as a window of their own, without its start-up), or in a window of
        their own where this one is smaller than `size`. The mirror is shown again when
        the last is drawn or the iterator is closed.
        """
        width, height = self.size
        if size <= min(width, height):
            self.use_coarse(False)
            self.mirror.actor.SetVisibility(False)
            try:
                yield from capture_faces(self._plotter, shaded=(self.sky,), size=size)
            finally:
                self.mirror.actor.SetVisibility(True)
            return
        plotter, sky, balls = self._capture_plotter(size)
        sky.set_texture(self._capture_textures[environment])
        for ball, position in zip(balls, positions, strict=True):
            ball.SetPosition(*position)
        yield from capture_faces(plotter, shaded=(sky,))

    def _keep_capture(self, faces: list[np.ndarray], key: tuple) -> None:
        self._captured_faces = np.stack(faces)
        self._dynamic_texture = textures.cube_texture(self._captured_faces, interpolate=True)
        self._captured_for = key

    def _capture_plotter(self, size: int) -> tuple[Any, Any, list[Any]]:
        from labkit.render.envmap import gpu

        if size not in self._captures:
            for old in self._captures.values():
                old[0].close()
            plotter = self._make_capture((size, size), background="white", lighting="light kit")
            self._light(plotter)
            # A vtkTexture belongs to one OpenGL context: the capture window gets its own.
            self._capture_textures = {name: textures.cube_texture(environment_faces(name))
                                      for name in ENVIRONMENTS}
            sky = gpu.add_skybox(plotter, self._capture_textures[self._environment])
            self._captures = {size: (plotter, sky, self._add_balls(plotter))}
        return self._captures[size]

    @staticmethod
    def ball_positions(orbit: float) -> list[np.ndarray]:
        """Return the three balls' centres once they have turned `orbit` degrees."""
        out = []
        for _, phase, height in _BALLS:
            a = np.radians(orbit + phase)
            out.append(np.array([1.8 * np.cos(a), height, -1.8 * np.sin(a)]))
        return out

    def camera(self, *, azimuth: float, elevation: float, **_: Any
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the eye at `radius`, turned and raised, looking at the mirror."""
        return view_eye(self.radius, azimuth, elevation), np.zeros(3), np.array(self.up)

    def update(self, *, orbit: float, dynamic: bool, map_size: int, environment: str,
               **params: Any) -> None:
        """Place the balls, capture the cube map when what the mirror sees changed."""
        self.set_environment(environment)
        positions = self.ball_positions(orbit)
        for ball, position in zip(self.balls + self.coarse_balls, positions * 2, strict=True):
            ball.SetPosition(*position)
        key = (float(orbit), environment, int(map_size))
        stale = getattr(self, "_stale_ok", False)  # a first pass: the last capture will do
        if dynamic and key != self._captured_for and not stale:
            # Capture only when what the mirror sees changed, not when the viewer moved.
            self._keep_capture(list(self._capture_faces(int(map_size), environment,
                                                        positions)), key)
        if dynamic and self._captured_for is not None:
            self.faces = self._captured_faces
            self.mirror.set_texture(self._dynamic_texture)
        else:  # the static map (also a first pass's, before the first capture)
            self.faces = environment_faces(environment)
            self.mirror.set_texture(self._textures[environment])
        self.look(*self.camera(**params))

    def use_coarse(self, coarse: bool) -> None:
        """Switch the mirror's and the balls' meshes to a preview's or the exact frame's."""
        super().use_coarse(coarse)
        if coarse != self._coarse:
            self._coarse = coarse
            for fine, rough in zip(self.balls, self.coarse_balls, strict=True):
                fine.SetVisibility(not coarse)
                rough.SetVisibility(coarse)

    def passes(self, **changes: Any) -> Iterator[np.ndarray | None]:
        """Yield a preview, the six captures a step each, then the exact frame.

        When what the mirror sees changed (the balls moved, another room or map size,
        the dynamic map turned on), the preview (:meth:`preview`) shows the mirror
        still with the last capture (the static map before the first), each capture
        is a step (``None``), and the exact frame follows; otherwise the preview and
        the exact frame, as :meth:`Scene.passes` gives them.
        """
        self.set(**changes)
        p = self.params
        key = (float(p["orbit"]), p["environment"], int(p["map_size"]))
        if p["dynamic"] and self.plotter is not None and self._captured_for != key:
            self._stale_ok = True
            try:
                yield self.preview()  # its update placed the balls, chose the room
            finally:
                self._stale_ok = False
            faces = []
            for face in self._capture_faces(key[2], key[1], self.ball_positions(key[0])):
                faces.append(face)
                yield None
            self._keep_capture(faces, key)
            yield self.render()
        else:
            yield from super().passes()

    def close(self) -> None:
        """Close the capture windows too."""
        for plotter, _, _ in self._captures.values():
            plotter.close()
        self._captures = {}
        super().close()
