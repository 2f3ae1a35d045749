"""labkit.render.catalog: it finds every lecture's modules and scenes, and each lecture
package keeps the file roles of labkit/render/README.md."""

from __future__ import annotations

import pkgutil

import labkit.render
from labkit.render.catalog import lecture_modules, scene_classes
from labkit.render.scene import Scene

#: Module names that say when a module was written or nothing of what it holds.
UNNAMED = ("base", "beyond", "lecture", "core", "misc", "utils")


def _lecture_packages() -> list[str]:
    return [info.name for info in pkgutil.iter_modules(labkit.render.__path__) if info.ispkg]


def test_every_lecture_has_its_figures_and_scenes_modules() -> None:
    found = {module.__name__ for module in lecture_modules()}
    for lecture in _lecture_packages():
        package = f"labkit.render.{lecture}"
        assert f"{package}.figures" in found, lecture
        own = [name for name in found if name.startswith(package + ".")]
        assert any(issubclass(cls, Scene) and cls.__module__ in own
                   for cls in scene_classes()), lecture


def test_no_lecture_module_is_named_for_when_it_was_written() -> None:
    names = [module.__name__.rpartition(".")[2] for module in lecture_modules()]
    assert not [name for name in names if name in UNNAMED]


def test_scene_classes_are_scenes_sorted_by_name_each_once() -> None:
    classes = scene_classes()
    assert all(issubclass(cls, Scene) and cls is not Scene for cls in classes)
    names = [cls.__qualname__ for cls in classes]
    assert names == sorted(set(names))
