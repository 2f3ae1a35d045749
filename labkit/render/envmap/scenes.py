"""Lecture 1's mirror scenes, each a :class:`~labkit.render.envmap.common.MirrorScene`.

The lecture's four demos (``reflectionMap``, ``reflectionMap2``, ``reflectingCube``,
``reflectingSphere``) with the demos' own parameters (sizes, clear colours, projections,
eyes, spin rates), each given in its class's docstring; then what the lecture points
to beyond them: a skybox, refraction, sphere and lat-long maps, and the limits of
environment mapping (a nearby room's parallax, a concave mirror's missing
self-reflection).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit import envmap
from labkit.render import textures
from labkit.render.controls import Button, Control, Dropdown, Play, Slider, Toggle
from labkit.render.envmap.common import (
    ENVIRONMENTS,
    MirrorScene,
    environment_faces,
    lecture_toggles,
    orbit_eye,
    view_eye,
)
from labkit.render.meshes import polydata

__all__ = ["ConcaveMirror", "MirrorSphere", "NearbyRoom", "ReflectingCube", "ReflectingSphere",
           "ReflectionMap", "ReflectionMap2", "RefractionSphere", "SphereMapScene",
           "corner_reflector"]


def _nudge(step: float) -> Any:
    """Return the action of one of the lecture's ±5° buttons: add `step` degrees."""
    return lambda value: value + step


class ReflectionMap(MirrorScene):
    """``reflectionMap``: a cube turning in the six-colour room.

    The demo's cube has corners ±0.5 and flat normals, drawn at 512² on a white clear
    colour through ``ortho(-2, 2, -2, 2, -10, 10)`` from the eye (0, 0, 1).

    Parameters: ``theta_x``, ``theta_y``, ``theta_z`` (degrees, added to the spin),
    ``axis`` and ``rotating`` (the Rotate X/Y/Z and Toggle Rotation buttons: while
    rotating, the chosen axis turns 2° a frame of the Play control), ``frame``,
    ``eye_space``, ``as_coded``, ``environment``.
    """

    mesh = "cube"
    eye = (0.0, 0.0, 1.0)

    def controls(self) -> list[Control]:
        """Return the three angles, the spin's axis and play control, and the buttons."""
        return [
            Slider("theta_x", -180, 180, 0, step=1, description="θx (°)"),
            Slider("theta_y", -180, 180, 0, step=1, description="θy (°)"),
            Slider("theta_z", -180, 180, 0, step=1, description="θz (°)"),
            Dropdown("axis", ("x", "y", "z"), "x", "spin axis"),
            Toggle("rotating", True, "rotating (2° a frame while playing)"),
            Play("frame", 0, 100_000, 0, interval_ms=50),
            *lecture_toggles(),
            Dropdown("environment", ENVIRONMENTS, "six colours", "environment"),
            Button("Rotate X", "axis", "x"), Button("Rotate Y", "axis", "y"),
            Button("Rotate Z", "axis", "z"), Button("Toggle Rotation", "rotating"),
        ]

    def __init__(self, **params: Any) -> None:
        self._spin = np.zeros(3)  # degrees the played frames have turned each axis
        super().__init__(**params)

    def advance(self, before: dict[str, Any]) -> None:
        """Spin the chosen axis 2° for every frame played while rotating."""
        p = self.params
        played = int(p["frame"]) - int(before["frame"])
        if p["rotating"] and played > 0:
            self._spin["xyz".index(p["axis"])] += 2.0 * played

    def angles(self, *, theta_x: float, theta_y: float, theta_z: float, **_: Any
               ) -> np.ndarray:
        """Return θ (degrees): the sliders plus the spin the played frames added."""
        return np.array([theta_x, theta_y, theta_z], dtype=float) + self._spin

    def update(self, *, eye_space: bool, as_coded: bool, environment: str,
               **params: Any) -> None:
        """Turn the cube by :meth:`angles` in the chosen environment."""
        self.set_environment(environment)
        self.set_model(envmap.rotation_xyz(self.angles(**params)), as_coded=as_coded)
        self.look(*self.camera(**params), eye_space=eye_space)

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Return the frame computed on the CPU by :func:`labkit.envmap.software_reflection`."""
        self.set(**changes)
        model = envmap.rotation_xyz(self.angles(**self.params))
        return self.mirror_cpu_render(model=model, normal_matrix=model.T
                                      if self.params["as_coded"] else None)


class ReflectionMap2(ReflectionMap):
    """``reflectionMap2``: the same on a sphere, seen from (0, 0, 2).

    The sphere is a tetrahedron subdivided 5 times. A turning sphere looks the same,
    unless the normals are turned the wrong way ("as coded").
    """

    mesh = "sphere"
    eye = (0.0, 0.0, 2.0)


class ReflectingCube(MirrorScene):
    """``reflectingCube``: a static cube, the eye orbiting at radius 3.

    Parameters: ``theta`` (from +z) and ``phi`` (around z) in degrees, the eye at
    ``3(sin θ cos φ, sin θ sin φ, cos θ)``; the ±5° buttons of the lecture add to them.
    With ``eye_space`` on, the map turns with the viewer, as the lecture's code does.
    """

    mesh = "cube"
    radius = 3.0
    orbit_params = ("theta", "phi")  # a drag on the picture moves the eye, as θ/φ do

    def controls(self) -> list[Control]:
        """Return the eye's two angles, the material's controls, toggles and ±5° buttons."""
        return [
            Slider("theta", -180, 180, 30, step=1, description="θ (°)"),
            Slider("phi", -180, 180, 30, step=1, description="φ (°)"),
            *self.surface_controls(),
            *lecture_toggles(),
            Dropdown("environment", ENVIRONMENTS, "six colours", "environment"),
            *(Button(f"{symbol} {sign}5°", name, _nudge(step))
              for symbol, name in (("θ", "theta"), ("φ", "phi"))
              for sign, step in (("+", 5), ("−", -5))),
        ]

    def surface_controls(self) -> list[Control]:
        """Return the controls of the mirror's material (none: a perfect mirror)."""
        return []

    def camera(self, *, theta: float, phi: float, **_: Any
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the orbiting eye at θ, φ looking at the origin, and its up vector."""
        eye, up = orbit_eye(self.radius, theta, phi)
        return eye, np.zeros(3), up

    def update(self, *, eye_space: bool, as_coded: bool, environment: str,
               **params: Any) -> None:
        """Move the eye to θ, φ in the chosen environment; the cube stays put."""
        self.set_environment(environment)
        self.set_model(np.eye(3), as_coded=as_coded)
        self.look(*self.camera(**params), eye_space=eye_space)

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Return the frame computed on the CPU by :func:`labkit.envmap.software_reflection`."""
        self.set(**changes)
        return self.mirror_cpu_render()


class ReflectingSphere(ReflectingCube):
    """``reflectingSphere``: Blinn–Phong times the cube-map colour on a sphere.

    The light is the lecture's (1, 1, 1, 0), a direction fixed to the eye; ambient
    0.2·(1, 0, 1), diffuse (1, 0.8, 0), specular white, shininess 20 (a slider).
    """

    mesh = "sphere"
    mirror_mode = "phong"

    def surface_controls(self) -> list[Control]:
        """Return the Blinn–Phong shininess slider."""
        return [Slider("shininess", 1, 200, 20, step=1, description="shininess")]

    def update(self, **params: Any) -> None:
        """Update as :class:`ReflectingCube` does, then the light and the shininess."""
        super().update(**params)
        # The light direction is given in eye coordinates; the shader works in world ones.
        light = self.view_matrix[:3, :3].T @ np.array([1.0, 1.0, 1.0])
        self.mirror.set(light=tuple(light), shininess=float(params["shininess"]))

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Refuse: Blinn–Phong times the map has no CPU twin."""
        raise NotImplementedError("the Blinn–Phong sphere has no CPU twin; "
                                  "ReflectingCube's cpu_render() is the pure mirror")


def _orbit_controls(azimuth: float = 30.0, elevation: float = 15.0) -> list[Control]:
    return [Slider("azimuth", -180, 180, azimuth, step=1, description="azimuth (°)"),
            Slider("elevation", -80, 80, elevation, step=1, description="elevation (°)")]


class MirrorSphere(MirrorScene):
    """A mirror sphere in the labelled room, seen in perspective with a skybox.

    The skybox and the reflection use one cube map and one convention: the sphere's
    centre, facing the camera, shows the wall behind the camera.
    Parameters: ``azimuth``, ``elevation`` (the eye at radius 4.5), ``eye_space``,
    ``as_coded`` (no effect on a sphere at rest), ``environment``.
    """

    mesh = "sphere"
    ortho = None
    view_angle = 40.0
    skybox = True
    radius = 4.5
    orbit_params = ("azimuth", "elevation")  # a drag on the picture moves the eye

    def controls(self) -> list[Control]:
        """Return the eye's azimuth and elevation, the toggles, the environment's menu."""
        return [*_orbit_controls(), *lecture_toggles(),
                Dropdown("environment", ENVIRONMENTS, "room", "environment")]

    def camera(self, *, azimuth: float, elevation: float, **_: Any
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the eye at `radius`, turned and raised, looking at the sphere."""
        return view_eye(self.radius, azimuth, elevation), np.zeros(3), np.array(self.up)

    def update(self, *, eye_space: bool = False, as_coded: bool = False,
               environment: str = "room", **params: Any) -> None:
        """Move the eye in the chosen environment (subclasses without the toggles too)."""
        self.set_environment(environment)
        self.set_model(np.eye(3), as_coded=as_coded)
        self.look(*self.camera(**params), eye_space=eye_space)

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Return the frame computed on the CPU by :func:`labkit.envmap.software_reflection`."""
        self.set(**changes)
        return self.mirror_cpu_render(background="skybox")


class RefractionSphere(MirrorSphere):
    """A glass (or water) sphere: the refracted ray looks up the map.

    The refraction is mixed with the reflection by Schlick's Fresnel term; dispersion
    refracts red, green and blue with slightly different η.

    Parameters: ``eta`` (n₁/n₂: air into glass 1/1.52, into water 1/1.33), ``fresnel``,
    ``dispersion`` (relative spread of η over the channels), ``azimuth``, ``elevation``.
    """

    mirror_mode = "refract"

    def controls(self) -> list[Control]:
        """Return η, the Fresnel toggle, the dispersion, the eye and the environment."""
        return [
            Slider("eta", 0.5, 1.0, round(1 / 1.52, 3), step=0.001,
                   description="η = n₁/n₂ (glass 0.658, water 0.752)"),
            Toggle("fresnel", True, "Fresnel mix (Schlick)"),
            Slider("dispersion", 0.0, 0.05, 0.0, step=0.001, description="dispersion"),
            *_orbit_controls(), Dropdown("environment", ENVIRONMENTS, "room", "environment"),
        ]

    def update(self, **params: Any) -> None:
        """Update as :class:`MirrorSphere` does, then η, the Fresnel mix and dispersion."""
        super().update(**params)
        self.mirror.set(eta=float(params["eta"]), fresnel=bool(params["fresnel"]),
                        dispersion=float(params["dispersion"]))

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Return the CPU twin without the Fresnel mix and dispersion: the refracted ray."""
        self.set(**changes)
        eta = float(self.params["eta"])

        def refracted(I: np.ndarray, N: np.ndarray) -> np.ndarray:
            unit = I / np.linalg.norm(I, axis=-1, keepdims=True)
            T = envmap.refract(unit, N, eta)
            bad = ~np.any(T != 0, axis=-1)
            T[bad] = envmap.reflect(unit[bad], N[bad])
            return T

        return self.mirror_cpu_render(background="skybox", space="world", reflect=refracted)


def _sphere_map(room: np.ndarray, view: np.ndarray) -> np.ndarray:
    """Return the sphere map of the room's faces for `view`, ``(256, 256, 3)`` uint8."""
    image = envmap.cube_to_sphere_map(room, 256, view=view, fill=255)
    return np.clip(np.rint(image), 0, 255).astype(np.uint8)


def _front_sphere_map() -> np.ndarray:
    """Return :func:`_sphere_map` of the room for the view from +z, kept on disk."""
    import PIL

    from labkit.envmap import core, maps
    from labkit.envmap import textures as made
    from labkit.render._cache import kept_arrays

    return kept_arrays(
        f"_sphere_map(room_faces(128), identity view) with Pillow {PIL.__version__}",
        lambda: (_sphere_map(environment_faces("room"), np.eye(4)),),
        code=(core, maps, made, _sphere_map))[0]


def _sky() -> np.ndarray:
    """Return ``latlong_sky(256)``, made once and kept on disk."""
    from labkit.envmap import maps
    from labkit.envmap import textures as made
    from labkit.render._cache import kept_arrays

    return kept_arrays("envmap.latlong_sky(256)", lambda: (made.latlong_sky(256),),
                       code=(maps, made))[0]


class SphereMapScene(MirrorSphere):
    """OpenGL's sphere map (and a Blinn–Newell lat-long map) on the mirror sphere.

    ``map`` chooses "sphere map" (a fisheye picture made for the view from +z, looked
    up with R in eye space: right only for that view) or "lat-long" (looked up with R in
    world space; the sky is drawn from the same lat-long image). ``view_for_map`` makes
    a new sphere map for the current eye, as the lecture says one must.
    """

    def controls(self) -> list[Control]:
        """Return the eye's angles, the map's menu and the remake-for-this-view toggle."""
        return [*_orbit_controls(0.0, 0.0),
                Dropdown("map", ("sphere map", "lat-long"), "sphere map", "map"),
                Toggle("view_for_map", False, "remake the sphere map for this view")]

    def build(self, plotter: Any) -> None:
        """Add the cube-map and lat-long skies and the mirror with its 2-D map."""
        from labkit.render.envmap import gpu

        self._plotter = plotter
        self._room = environment_faces("room")
        self._sphere_textures: dict[tuple, Any] = {}
        self._latlong = textures.texture(_sky(), origin="lower", interpolate=True,
                                         repeat=True)
        self._cube = textures.cube_texture(self._room)
        self.sky = gpu.add_skybox(plotter, self._cube)
        self.lat_sky = gpu.add_skybox(plotter, self._latlong, radius=49.0,
                                      fragment="envmap_map2d.frag")
        self.lat_sky.set(map_kind=1, sky=1)
        self.mirror = gpu.MirrorActor(plotter, texture=self._sphere_texture(np.eye(4)),
                                      fragment="envmap_map2d.frag", closed=self.closed,
                                      **self.mirror_meshes())
        self.look(*self.camera(**self.params))

    def _sphere_texture(self, view: np.ndarray) -> Any:
        """Return the sphere map's texture for `view`, keeping the last one made."""
        key = tuple(np.round(view[:3, :3], 6).ravel())
        if key not in self._sphere_textures:
            if np.array_equal(view[:3, :3], np.eye(3)):
                image = _front_sphere_map()  # the map as made for the default view: kept
            else:
                image = _sphere_map(self._room, view)
            self._sphere_textures = {key: textures.texture(image, origin="lower",
                                                           interpolate=True)}
        return self._sphere_textures[key]

    def shaded(self) -> list[Any]:
        """Return both skies and the mirror: each shader needs the eye."""
        return [a for a in (self.sky, getattr(self, "lat_sky", None), self.mirror)
                if a is not None]

    def update(self, **params: Any) -> None:
        """Move the eye and show the chosen map, remade for this view if asked."""
        view = self.look(*self.camera(**params))
        latlong = params["map"] == "lat-long"
        self.sky.actor.visibility = not latlong
        self.lat_sky.actor.visibility = latlong
        self.mirror.set(map_kind=int(latlong))
        if latlong:
            self.mirror.set_texture(self._latlong)
        else:
            self.mirror.set_texture(self._sphere_texture(view if params["view_for_map"]
                                                         else np.eye(4)))

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Refuse: the sphere map's render is compared with its numpy map instead."""
        raise NotImplementedError("the sphere-map scene has no CPU twin; compare "
                                  "envmap.cube_to_sphere_map with the render instead")


class NearbyRoom(MirrorScene):
    """The "environment at infinity" assumption made visible.

    A mirror sphere stands off-centre in a room only 4 units wide. Looked up with R
    alone (``at_infinity`` on) the reflection is what the room's centre would see far
    away: the grid lines in the mirror do not meet the room's. Following R to the wall
    it hits (``at_infinity`` off, a box-projected look-up) gives the true reflection.
    """

    mesh = "sphere"
    ortho = None
    view_angle = 60.0
    orbit_params = ("azimuth", None)
    room_half = 2.0
    centre = (0.9, -0.9, -0.6)
    sphere_radius = 0.6
    eye = (0.0, 0.2, 1.8)

    def controls(self) -> list[Control]:
        """Return the at-infinity toggle and the look-around slider."""
        return [Toggle("at_infinity", True, "environment at infinity (the lecture's map)"),
                Slider("azimuth", -40, 40, 0, step=1, description="look around (°)")]

    def geometry(self, *, coarse: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the mirror sphere, scaled and moved off-centre in the room."""
        v, f, n = super().geometry(coarse=coarse)
        return v * self.sphere_radius + np.array(self.centre), f, n

    def build(self, plotter: Any) -> None:
        """Add the room as a box around the eye and the mirror looking it up."""
        from labkit.render.envmap import gpu

        self._plotter = plotter
        texture = textures.cube_texture(environment_faces("room"))
        self.sky = gpu.MirrorActor(plotter, polydata(
            *envmap.unit_cube(self.room_half)), texture, fragment="envmap_skybox.frag",
            room=True)
        self.mirror = gpu.MirrorActor(plotter, texture=texture, room=True, closed=self.closed,
                                      **self.mirror_meshes())
        self.look(*self.camera(**self.params))

    def camera(self, *, azimuth: float, **_: Any
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the eye, which stays put, turned `azimuth` degrees about +y."""
        a = np.radians(azimuth)
        eye = np.array(self.eye)
        offset = np.array(self.centre) - eye
        turned = np.array([offset[0] * np.cos(a) + offset[2] * np.sin(a), offset[1],
                           -offset[0] * np.sin(a) + offset[2] * np.cos(a)])
        return eye, eye + turned, np.array(self.up)

    def update(self, *, at_infinity: bool, **params: Any) -> None:
        """Look the reflection up at infinity or at the room's walls, and turn the eye."""
        self.mirror.set(room_half=0.0 if at_infinity else self.room_half)
        self.look(*self.camera(**params))
        self._plotter.camera.clipping_range = (0.05, 20.0)


def corner_reflector(size: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return three square mirrors meeting at the origin: a concave mirror.

    The mirrors are the inside corner of a box, their normals into the open octant.
    Returns (vertices, triangles, normals).
    """
    vertices: list[np.ndarray] = []
    normals: list[np.ndarray] = []
    triangles: list[tuple[int, int, int]] = []
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        base = len(vertices)
        for a, b in ((0, 0), (1, 0), (1, 1), (0, 1)):
            point = np.zeros(3)
            point[u], point[v] = a * size, b * size
            normal = np.zeros(3)
            normal[axis] = 1.0
            vertices.append(point)
            normals.append(normal)
        triangles += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return np.array(vertices), np.array(triangles, dtype=np.int64), np.array(normals)


class ConcaveMirror(MirrorScene):
    """A corner of three mirrors, which environment mapping cannot show reflecting itself.

    Each mirror reflects the room once, never the other two mirrors (no
    self-reflection). The CPU twin with ``bounces=3`` shows what the corner really
    reflects: the wall behind the viewer.
    """

    ortho = None
    view_angle = 40.0
    skybox = True
    eye = (2.2, 2.0, 2.6)
    target = (0.3, 0.3, 0.3)
    tint = (0.75, 0.78, 0.85)  # slightly dark, bluish silver, so the mirrors stand out
    closed = False  # seen from inside the corner

    def controls(self) -> list[Control]:
        """Return the environment's menu."""
        return [Dropdown("environment", ENVIRONMENTS, "room", "environment")]

    def geometry(self, *, coarse: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return :func:`corner_reflector`, the same for a preview."""
        return corner_reflector()

    def extra_build(self, plotter: Any) -> None:
        """Tint the mirrors so they stand out from the room."""
        self.mirror.set(tint=self.tint)

    def update(self, *, environment: str, **_: Any) -> None:
        """Reflect the chosen environment from the fixed eye."""
        self.set_environment(environment)
        self.look(*self.camera(**self.params))

    def cpu_render(self, *, bounces: int = 1, **changes: Any) -> np.ndarray:
        """Return the frame computed on the CPU, following up to `bounces` reflections.

        ``bounces=3`` follows each ray from mirror to mirror, as environment mapping
        cannot.
        """
        self.set(**changes)
        return self.mirror_cpu_render(background="skybox", bounces=bounces, tint=self.tint)
