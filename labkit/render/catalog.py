"""Every lecture's render modules and scenes, found by walking ``labkit.render``.

The render core names no lecture: the gallery, the scene contract's tests and the live
views' benchmark find the lectures' figures and scenes here, by importing every module
of each lecture package under ``labkit.render``. Each package keeps the same roles
(``labkit/render/README.md``): its gallery figures in ``figures.py``, its scenes in
``scenes.py`` or a module per scene, what they share in ``common.py``, GL helpers in
``gpu.py``, the shader exercises' scenes in ``exercise.py`` and the GLSL in ``shaders/``.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from types import ModuleType

__all__ = ["lecture_modules", "scene_classes"]


def lecture_modules() -> list[ModuleType]:
    """Return every module of the lecture packages under ``labkit.render``, imported.

    They come in the order :func:`pkgutil.walk_packages` finds them.
    """
    import labkit.render as package

    found = []
    for lecture in pkgutil.iter_modules(package.__path__, prefix=package.__name__ + "."):
        if lecture.ispkg:
            module = importlib.import_module(lecture.name)
            found.append(module)
            found += [importlib.import_module(info.name) for info in
                      pkgutil.walk_packages(module.__path__, prefix=module.__name__ + ".")]
    return found


def scene_classes() -> list[type]:
    """Return every public :class:`~labkit.render.scene.Scene` subclass of the lectures.

    They are sorted by class name; a class re-exported by a package counts once.
    """
    from labkit.render.scene import Scene

    found = {}
    for module in lecture_modules():
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, Scene) and cls is not Scene and not cls.__name__.startswith("_"):
                found[cls.__qualname__] = cls
    return [found[name] for name in sorted(found)]
