"""Lecture 1's rendering pieces: cube-map textures, mirror actors, a skybox, cameras.

The mirror shader (``shaders/envmap_mirror.frag.glsl``) is our own GLSL ``reflect``
plus a cube-map look-up, not VTK's image-based lighting (far too slow in software: see
``labkit/render/README.md``). The modelling matrix goes to the shader as a uniform as
well as to the actor, so that the "as coded" normal matrix of Angel's example code can
differ from the correct one.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from labkit.render.effects import GLSLEffect, read_shader

__all__ = ["MODES", "MirrorActor", "add_skybox", "winding"]

#: Shading modes of the mirror shader.
MODES = {"reflect": 0, "refract": 1, "phong": 2}


_VERTEX = [dict(stage="vertex", tag="//VTK::Normal::Dec", code="envmap_world_dec.vert"),
           dict(stage="vertex", tag="//VTK::Normal::Impl", code="envmap_world_impl.vert"),
           dict(stage="fragment", tag="//VTK::Normal::Dec", code="envmap_world_dec.frag")]


def winding(mesh: Any) -> int:
    """Return how `mesh`'s triangles are wound, seen from the side their normals face.

    1 counter-clockwise (OpenGL's front faces), -1 clockwise (``tetrahedron_sphere``'s),
    0 mixed or not triangles.

    Examples
    --------
    >>> from labkit import envmap
    >>> from labkit.render.meshes import polydata
    >>> winding(polydata(*envmap.unit_cube())), winding(polydata(*envmap.tetrahedron_sphere(1)))
    (1, -1)
    """
    faces = np.asarray(mesh.faces)
    if faces.size == 0 or faces.size % 4 or np.any(faces[::4] != 3) or mesh.point_normals is None:
        return 0
    triangles = faces.reshape(-1, 4)[:, 1:]
    points = np.asarray(mesh.points, dtype=float)[triangles]
    normals = np.asarray(mesh.point_normals, dtype=float)[triangles].sum(axis=1)
    facing = np.einsum("ij,ij->i", np.cross(points[:, 1] - points[:, 0],
                                            points[:, 2] - points[:, 0]), normals)
    if np.all(facing > 0):
        return 1
    return -1 if np.all(facing < 0) else 0


def _mapper(mesh: Any) -> Any:
    from vtkmodules.vtkRenderingOpenGL2 import vtkOpenGLPolyDataMapper

    mapper = vtkOpenGLPolyDataMapper()
    mapper.SetInputData(mesh)
    mapper.ScalarVisibilityOff()
    # VTK shifts and scales vertexMC for precision unless told not to; the shader
    # needs the true model coordinates (0 = VTK's DISABLE_SHIFT_SCALE).
    mapper.SetVBOShiftScaleMethod(0)
    return mapper


class MirrorActor:
    """A mesh drawn with the mirror shader, reflecting (or refracting) a cube map.

    Parameters
    ----------
    plotter : pyvista.Plotter
        Must have lights (the shader reads ``normalMC``).
    mesh : pyvista.PolyData
        With point normals (see :func:`polydata`).
    texture : vtkTexture
        A cube map (:func:`labkit.render.textures.cube_texture`).
    fragment : str, default: "envmap_mirror.frag"
        The ``//VTK::Light::Impl`` replacement.
    closed : bool, default: False
        `mesh` is closed and seen from outside only: its far side is culled (the same
        picture; in software the sphere's triangles cost as much as its pixels).
    coarse : pyvista.PolyData, optional
        The same surface with fewer triangles, drawn instead while :meth:`use_coarse`
        says so (a preview at a fraction of the resolution).
    """

    def __init__(self, plotter: Any, mesh: Any, texture: Any, *,
                 fragment: str = "envmap_mirror.frag", mode: str = "reflect",
                 room: bool = False, closed: bool = False, coarse: Any = None) -> None:
        import pyvista as pv

        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}; got {mode!r}")
        self._winding = winding(mesh) if closed else 0
        if closed and not self._winding:
            raise ValueError("closed=True needs a mesh of triangles wound one way around "
                             "their normals")
        mapper = _mapper(mesh)
        # one mapper a mesh: each keeps its buffers, and both use the actor's shaders
        self._mappers = (mapper, _mapper(coarse) if coarse is not None else mapper)
        self.actor = pv.Actor(mapper=mapper)
        self._sent: dict[str, Any] = {}  # the uniforms last set, by name
        self.actor.prop.interpolation = "phong"  # passes normalMC to the shaders
        plotter.add_actor(self.actor, reset_camera=False)
        self.actor.SetTexture(texture)
        self.mode = mode
        # One compiled variant per mode: software rasterisers pay for untaken branches.
        code = (f"#define ENV_MODE {MODES[mode]}\n#define ENV_ROOM {int(bool(room))}\n"
                + read_shader(fragment))
        self.effect = GLSLEffect(self.actor, replacements=[
            *_VERTEX, dict(stage="fragment", tag="//VTK::Light::Impl", code=code)])
        self.set_model(np.eye(3))
        self.effect.set_uniforms(
            envEye=(0.0, 0.0, 1.0), envView=np.eye(3), envViewRotation=np.eye(3), envEta=1.0,
            envDispersion=0.0, envFresnel=0.0, envRoomHalf=0.0, envLight=(1.0, 1.0, 1.0),
            envAmbient=(0.2, 0.0, 0.2), envDiffuse=(1.0, 0.8, 0.0), envSpecular=(1.0, 1.0, 1.0),
            envShininess=20.0, envMapKind=0, envSky=0, envTint=(1.0, 1.0, 1.0))

    def set_texture(self, texture: Any) -> None:
        """Look up `texture` (a cube map, or a 2-D map for ``envmap_map2d.frag``)."""
        self.actor.SetTexture(texture)

    def set_model(self, model: ArrayLike, normal_matrix: ArrayLike | None = None) -> None:
        """Set the modelling matrix (3×3 or 4×4) on the actor and in the shader."""
        matrix = np.eye(4)
        model = np.asarray(model, dtype=float)
        matrix[:model.shape[0], :model.shape[1]] = model
        if normal_matrix is None:
            normal_matrix = np.linalg.inv(matrix[:3, :3]).T
        self.actor.user_matrix = matrix
        if self._winding:  # the far side: back faces, unless a mirroring turns them
            away = self._winding * np.sign(np.linalg.det(matrix[:3, :3])) > 0
            self.actor.prop.culling = "back" if away else "front"
        # VTK hands matrices to GLSL row by row, which GLSL reads as columns: transpose.
        self.effect.set_uniforms(stage="vertex", envModel=matrix,
                                 envNormalMatrix=np.asarray(normal_matrix, dtype=float))

    def set_view(self, eye: ArrayLike, view: np.ndarray, *, eye_space: bool = False) -> None:
        """Tell the shader where the eye is and the viewing rotation.

        With `eye_space` the map is looked up with R in eye coordinates, as the
        lecture's code does.
        """
        rotation = np.asarray(view, dtype=float)[:3, :3]
        self._set_changed(envEye=tuple(float(v) for v in np.asarray(eye, dtype=float)),
                          envView=rotation if eye_space else np.eye(3),
                          envViewRotation=rotation)

    def use_coarse(self, coarse: bool) -> None:
        """Draw the `coarse` mesh (if the actor has one) until told otherwise."""
        mapper = self._mappers[bool(coarse)]
        if self.actor.GetMapper() is not mapper:
            self.actor.SetMapper(mapper)

    def _set_changed(self, **uniforms: Any) -> None:
        """Set the fragment uniforms whose values differ from those last set."""
        changed = {}
        for name, value in uniforms.items():
            held = ((value.dtype.str, value.shape, value.tobytes())
                    if isinstance(value, np.ndarray) else (type(value), value))
            if self._sent.get(name) != held:
                self._sent[name] = held
                changed[name] = value
        if changed:
            self.effect.set_uniforms(**changed)

    def set(self, **uniforms: Any) -> None:
        """Set fragment uniforms by their names without the ``env`` prefix.

        ``eta=1/1.52``, ``fresnel=True``, ``dispersion=0.02``,
        ``room_half=0`` (environment at infinity), ``light``, ``ambient``, ...;
        for ``envmap_map2d.frag``: ``map_kind`` (0 sphere map, 1 lat-long), ``sky``.
        """
        names = {"eta": "envEta", "dispersion": "envDispersion",
                 "fresnel": "envFresnel", "room_half": "envRoomHalf", "light": "envLight",
                 "ambient": "envAmbient", "diffuse": "envDiffuse", "specular": "envSpecular",
                 "shininess": "envShininess", "map_kind": "envMapKind", "sky": "envSky",
                 "tint": "envTint"}
        values = {}
        for key, value in uniforms.items():
            if key not in names:
                raise TypeError(f"unknown mirror setting {key!r}; known: {', '.join(names)}")
            if key == "fresnel":
                value = float(bool(value))
            elif key in ("sky", "map_kind"):
                value = int(value)
            elif isinstance(value, (int, np.integer)) and not isinstance(value, bool):
                value = float(value)
            values[names[key]] = value
        self._set_changed(**values)


@functools.lru_cache(maxsize=8)
def _sky_sphere(radius: float, resolution: int) -> Any:
    """Return a skybox's sphere, made once (its actors only read it)."""
    import pyvista as pv

    return pv.Sphere(radius=radius, theta_resolution=resolution, phi_resolution=resolution)


def add_skybox(plotter: Any, texture: Any, *, radius: float = 50.0,
               fragment: str = "envmap_skybox.frag", room: bool = False) -> MirrorActor:
    """Add a sphere of `radius` around the origin showing the cube map along each view ray.

    The eye must stay inside it; call ``skybox.set_view(eye, view)`` with the camera.
    ``fragment="envmap_map2d.frag"`` (with ``set(map_kind=1, sky=1)``) shows a lat-long
    image instead.
    """
    # the sky's colour is the map along the ray from the eye to a point of it, whatever
    # the sphere's triangles: a preview's has a quarter of them
    sky = MirrorActor(plotter, _sky_sphere(float(radius), 24), texture, fragment=fragment,
                      room=room, coarse=_sky_sphere(float(radius), 12))
    sky.actor.pickable = False
    return sky
