"""Textures for VTK from numpy arrays: one 2-D factory and one cube-map factory.

Every texture here clamps at its edges (unless asked to repeat) with
``SetWrap(vtkTexture.ClampToEdge)``. A new ``vtkTexture`` repeats, and ``EdgeClampOn()``
alone leaves it repeating: coordinates past an edge, and linear look-ups at it, then read
the opposite edge (``tests/render/test_textures.py`` shows both by pixels). Mipmaps are off, so
a look-up reads the texels given and no others.

Rows: ``gl.texImage2D`` receives row 0 as t = 0, the *bottom* of the image, while a
picture (and :func:`labkit.render.grab`) has row 0 on top. :func:`texture` says which
with `origin`, as ``matplotlib.pyplot.imshow`` does: ``"lower"`` for GL's order,
``"upper"`` for a picture's.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from labkit._validation import check_choice

__all__ = ["ORIGINS", "cube_texture", "replace_texels", "texture"]

#: Where row 0 of an array goes: "lower" at t = 0 (GL's order), "upper" at t = 1.
ORIGINS = ("lower", "upper")


def _image_data(rows: np.ndarray) -> Any:
    """Return a ``vtkImageData`` whose first row is `rows[0]` (t = 0)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import VTK_FLOAT, VTK_UNSIGNED_CHAR
    from vtkmodules.vtkCommonDataModel import vtkImageData

    height, width, channels = rows.shape
    image = vtkImageData()
    image.SetDimensions(width, height, 1)
    kind = VTK_UNSIGNED_CHAR if rows.dtype == np.uint8 else VTK_FLOAT
    scalars = numpy_to_vtk(np.ascontiguousarray(rows).reshape(-1, channels), deep=True,
                           array_type=kind)
    image.GetPointData().SetScalars(scalars)
    return image


def _texels(name: str, array: ArrayLike) -> np.ndarray:
    """`array` as (H, W, C) uint8 or float32 texels, or a clear error."""
    texels = np.asarray(array)
    if texels.ndim == 2:
        texels = texels[..., None]
    if texels.ndim != 3 or not 1 <= texels.shape[2] <= 4 or 0 in texels.shape:
        raise ValueError(f"{name} must be an (H, W) or (H, W, C) array with 1 ≤ C ≤ 4; "
                         f"got shape {texels.shape}")
    if texels.dtype == np.uint8:
        return texels
    if texels.dtype.kind != "f":
        raise ValueError(f"{name} must be uint8 or float; got {texels.dtype}")
    if texels.shape[2] < 3:
        # VTK uploads floats as floats only with three or four components.
        raise ValueError(f"a float {name} must have 3 or 4 channels; got {texels.shape[2]}")
    if not np.all(np.isfinite(texels)):
        raise ValueError(f"{name} must contain only finite values")
    return texels.astype(np.float32)


def _new_texture() -> Any:
    # pyvista's subclass of vtkTexture: a plain vtkTexture on an actor that pyvista's
    # add_mesh made crashes the first render (VTK 9.7, PyVista 0.49).
    import pyvista as pv

    return pv.Texture()


def _settings(texture: Any, *, interpolate: bool, repeat: bool) -> Any:
    texture.SetColorModeToDirectScalars()
    texture.SetInterpolate(bool(interpolate))
    texture.MipmapOff()
    texture.SetWrap(texture.Repeat if repeat else texture.ClampToEdge)
    return texture


def texture(array: ArrayLike, *, origin: str, interpolate: bool = False,
            repeat: bool = False) -> Any:
    """Return a 2-D ``vtkTexture`` holding `array` texel for texel.

    Parameters
    ----------
    array : (H, W) or (H, W, C) array_like, 1 ≤ C ≤ 4
        uint8 texels (read as [0, 1] by the shader), or floats with three or four
        channels, uploaded as 32-bit floats and read back unchanged (any sign or size).
    origin : {"lower", "upper"}
        Where row 0 goes: ``"lower"`` puts it at t = 0 (the order ``gl.texImage2D``
        takes), ``"upper"`` at the top, t = 1 (a picture's order).
    interpolate : bool, default: False
        Linear filtering; nearest-texel look-ups by default.
    repeat : bool, default: False
        Wrap coordinates outside [0, 1] around; by default they clamp to the edge texels.

    Returns
    -------
    vtkTexture
        It belongs to the one window it is first drawn in: make one per plotter.

    Examples
    --------
    >>> texture(np.zeros((2, 2, 3), np.uint8), origin="upper").GetWrap() == 0   # clamp
    True
    """
    check_choice("origin", origin, ORIGINS)
    texels = _texels("array", array)
    result = _new_texture()
    result.SetInputData(_image_data(texels if origin == "lower" else texels[::-1]))
    return _settings(result, interpolate=interpolate, repeat=repeat)


def replace_texels(texture: Any, array: ArrayLike, *, origin: str) -> None:
    """Give `texture` (made by :func:`texture`) new texels, of any size.

    The next render uploads them.

    Examples
    --------
    >>> t = texture(np.zeros((2, 2, 3), np.uint8), origin="lower")
    >>> replace_texels(t, np.zeros((4, 8, 3), np.uint8), origin="lower")
    >>> t.GetInput().GetDimensions()
    (8, 4, 1)
    """
    check_choice("origin", origin, ORIGINS)
    texels = _texels("array", array)
    texture.SetInputData(_image_data(texels if origin == "lower" else texels[::-1]))


def cube_texture(faces: Sequence[ArrayLike] | ArrayLike, *, interpolate: bool = False) -> Any:
    """Return a cube-map ``vtkTexture`` from six uint8 faces in the order +x, −x, +y, −y, +z, −z.

    Each face's row 0 is t = 0, as ``gl.texImage2D`` receives a face (the convention
    of :mod:`labkit.envmap`). `interpolate` selects linear filtering; the lecture's map
    uses nearest. A texture belongs to the one window it is first drawn in.

    Examples
    --------
    >>> cube_texture(np.zeros((6, 2, 2, 3), np.uint8)).GetCubeMap()
    True
    """
    # an array iterates over its first axis, a sequence over its faces
    items = list(cast(Sequence[ArrayLike], faces))
    if len(items) != 6:
        raise ValueError(f"faces must hold 6 faces (+x, -x, +y, -y, +z, -z); got {len(items)}")
    cube = [np.asarray(face) for face in items]
    for index, face in enumerate(cube):
        if face.dtype != np.uint8 or face.ndim != 3 or face.shape[2] not in (3, 4):
            raise ValueError(f"faces must be uint8 RGB or RGBA (n, n, 3|4) arrays; face "
                             f"{index} is {face.dtype} of shape {face.shape}")
        if face.shape != cube[0].shape or face.shape[0] != face.shape[1]:
            raise ValueError(f"faces must be six square faces of one size; face {index} is "
                             f"{face.shape}, face 0 is {cube[0].shape}")
    result = _new_texture()
    result.CubeMapOn()
    for index, face in enumerate(cube):
        result.SetInputDataObject(index, _image_data(face))
    return _settings(result, interpolate=interpolate, repeat=False)
