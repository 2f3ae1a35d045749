"""Lecture 3's scenes: cubet, translucency methods, fog, antialiasing, and their figures."""

from __future__ import annotations

from labkit.render.scenes.blending import figures as _figures  # noqa: F401  (registers them)
from labkit.render.scenes.blending.antialias import AntialiasComparison, AntialiasScene
from labkit.render.scenes.blending.cubet import CubetScene
from labkit.render.scenes.blending.fog import FogScene
from labkit.render.scenes.blending.translucency import METHODS, TranslucencyScene

__all__ = ["METHODS", "AntialiasComparison", "AntialiasScene", "CubetScene", "FogScene",
           "TranslucencyScene"]
