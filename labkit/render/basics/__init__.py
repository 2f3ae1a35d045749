"""Lecture 0's scene: a lit shape to check that rendering works. Re-exported here."""

from labkit.render.basics import scenes
from labkit.render.basics.scenes import *

__all__ = [*scenes.__all__]
