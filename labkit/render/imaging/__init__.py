"""Lecture 4's scenes: image operators, ping-pong passes and the accumulation buffer;
the GPU passes they use are in :mod:`~labkit.render.imaging.gpu`. The scenes are
re-exported here."""

from labkit.render.imaging import scenes
from labkit.render.imaging.scenes import *

__all__ = [*scenes.__all__]
