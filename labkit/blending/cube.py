"""The lecture's cube (``cubet``) as arrays: its six quads, their colours, its rotation.

``cubet`` draws with no projection: the rotated vertices are the normalised device
coordinates themselves, x right, y up and *smaller z nearer* (the depth test keeps the
smaller window depth). VTK's camera looks down −z, so the scenes of
:mod:`labkit.render.blending` put the geometry through :data:`FLIP_Z` after the rotation
and view it with a parallel camera whose window spans [−1, 1]²: every pixel then shows
what the WebGL canvas would.
"""

from __future__ import annotations

from typing import TypedDict

import numpy as np
from numpy.typing import NDArray

__all__ = ["CUBE_COLORS", "CUBE_FACES", "FLIP_Z", "NDC_CAMERA", "NDC_DEPTH_RANGE",
           "cubet_rotation", "to_ndc", "user_matrix"]

_CORNERS = np.array([
    [-0.5, -0.5, 0.5], [-0.5, 0.5, 0.5], [0.5, 0.5, 0.5], [0.5, -0.5, 0.5],
    [-0.5, -0.5, -0.5], [-0.5, 0.5, -0.5], [0.5, 0.5, -0.5], [0.5, -0.5, -0.5],
])
# colorCube()'s quads in its draw order: z+, x+, y−, y+, z−, x−; each face takes the
# colour of its first corner: red, yellow, green, cyan, blue, magenta.
_QUADS = ((1, 0, 3, 2), (2, 3, 7, 6), (3, 0, 4, 7), (6, 5, 1, 2), (4, 5, 6, 7), (5, 4, 0, 1))
#: The six faces ``(6, 4, 3)`` of the ±0.5 cube, in the lecture's draw order.
CUBE_FACES = np.stack([_CORNERS[list(q)] for q in _QUADS])
#: Their RGBA colours, all α = 0.5, as in ``cubet``.
CUBE_COLORS = np.array([[1, 0, 0, 0.5], [1, 1, 0, 0.5], [0, 1, 0, 0.5], [0, 1, 1, 0.5],
                        [0, 0, 1, 0.5], [1, 0, 1, 0.5]])
CUBE_FACES.flags.writeable = False
CUBE_COLORS.flags.writeable = False


class _CameraPlacement(TypedDict):
    """The keyword arguments of ``place_camera`` that frame clip space."""

    eye: tuple[float, float, float]
    ortho: float
    clipping: tuple[float, float]


#: From clip space (smaller z nearer) to VTK's world (larger z nearer the camera).
FLIP_Z = np.diag([1.0, 1.0, -1.0])
#: A parallel camera looking down −z whose window is exactly [−1, 1]², as
#: :func:`labkit.render.plotter.place_camera` takes it.
NDC_CAMERA: _CameraPlacement = {"eye": (0.0, 0.0, 5.0), "ortho": 1.0, "clipping": (2.0, 8.0)}


def cubet_rotation(theta: tuple[float, float, float]) -> NDArray[np.float64]:
    """``rz · ry · rx`` exactly as cubet's vertex shader builds them (degrees).

    The shader writes each ``mat4`` column by column; read that way, its ``rz`` turns
    by −θz while ``rx`` and ``ry`` turn by +θ, and we keep it so.

    Examples
    --------
    >>> np.round(cubet_rotation((0, 0, 90)) @ [1, 0, 0], 6) + 0.0
    array([ 0., -1.,  0.])
    """
    c, s = np.cos(np.radians(theta)), np.sin(np.radians(theta))

    def from_columns(*columns: tuple[float, float, float]) -> NDArray[np.float64]:
        return np.array(columns, dtype=float).T

    rx = from_columns((1, 0, 0), (0, c[0], s[0]), (0, -s[0], c[0]))
    ry = from_columns((c[1], 0, -s[1]), (0, 1, 0), (s[1], 0, c[1]))
    rz = from_columns((c[2], -s[2], 0), (s[2], c[2], 0), (0, 0, 1))
    return rz @ ry @ rx


def to_ndc(faces: NDArray, rotation: NDArray, scale: float = 1.0) -> NDArray[np.float64]:
    """Faces ``(P, K, 3)`` after `scale` and `rotation`: their clip-space positions."""
    return np.einsum("ij,pkj->pki", rotation, np.asarray(faces) * scale)


def user_matrix(rotation: NDArray, scale: float = 1.0) -> NDArray[np.float64]:
    """Return the 4×4 actor matrix that draws model coordinates where cubet draws them."""
    m = np.eye(4)
    m[:3, :3] = FLIP_Z @ rotation * scale
    return m


#: The clip-space z of window depth 0 and 1 under the render layer's NDC camera (at
#: distance 5 from z = 0, near and far planes at 2 and 8), so depth = (z + 3) / 6.
NDC_DEPTH_RANGE = (-3.0, 3.0)
