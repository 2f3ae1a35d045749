"""Lecture 4's scenes, re-exported: image operators, ping-pong, the accumulation buffer.

The GPU passes they use are in :mod:`~labkit.render.imaging.gpu`.
"""

from labkit.render.imaging import scenes
from labkit.render.imaging.scenes import *

__all__ = [*scenes.__all__]
