"""Choosing the OpenGL window VTK renders into, before VTK makes one.

With no display, OSMesa is the course's default (it is what CI and conda's VTK build
use), EGL the fallback; with a display, X. ``LABKIT_GL=osmesa|egl|x`` overrides. The
choice is checked against the libraries that can actually be loaded, so a machine that
can render nothing gets a :class:`~labkit.RenderError` naming the fix instead of a
segfault inside VTK.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import os
from dataclasses import dataclass

from labkit._errors import RenderError

__all__ = ["BACKENDS", "Backend", "available_backends", "choose_backend", "configure"]


@dataclass(frozen=True)
class Backend:
    name: str
    window_class: str
    libraries: tuple[str, ...]
    fix: str


BACKENDS = {
    "osmesa": Backend(
        "osmesa", "vtkOSOpenGLRenderWindow", ("OSMesa",),
        "install Mesa's off-screen library: `sudo apt-get install libosmesa6` (Debian/Ubuntu), "
        "or use the conda environment (`conda env create -f environment.yml`), whose VTK is "
        "built for OSMesa"),
    "egl": Backend(
        "egl", "vtkEGLRenderWindow", ("EGL",),
        "install EGL: `sudo apt-get install libegl1 libgl1-mesa-dri` (Debian/Ubuntu)"),
    "x": Backend(
        "x", "vtkXOpenGLRenderWindow", ("X11", "GL"),
        "start an X server or set DISPLAY, and install `libgl1 libx11-6`; on a headless "
        "machine use LABKIT_GL=osmesa instead"),
}

_ENV = "LABKIT_GL"
_chosen: str | None = None


@functools.cache
def _loadable(library: str) -> bool:
    # Once a process: find_library runs `ldconfig -p` in a subprocess each time (four a
    # window before), which a sandboxed grading process may not start.
    found = ctypes.util.find_library(library)
    if found is None:
        return False
    try:
        ctypes.CDLL(found)
    except OSError:
        return False
    return True


def available_backends() -> dict[str, bool]:
    """Which of OSMesa, EGL and X could be used here (X also needs ``DISPLAY``).

    Examples
    --------
    >>> sorted(available_backends())
    ['egl', 'osmesa', 'x']
    """
    found = {name: all(_loadable(lib) for lib in b.libraries) for name, b in BACKENDS.items()}
    found["x"] = found["x"] and bool(os.environ.get("DISPLAY"))
    return found


def choose_backend() -> Backend:
    """Return the backend labkit will use, honouring ``LABKIT_GL``; raises RenderError if none."""
    found = available_backends()
    wanted = os.environ.get(_ENV, "").strip().lower()
    if wanted:
        if wanted not in BACKENDS:
            raise RenderError(f"{_ENV} must be one of {', '.join(BACKENDS)}; got {wanted!r}")
        backend = BACKENDS[wanted]
        if not found[wanted]:
            missing = ("DISPLAY is not set" if wanted == "x" and os.environ.get("DISPLAY") is None
                       else "lib" + "/lib".join(backend.libraries) + " cannot be loaded")
            raise RenderError(f"{_ENV}={wanted} was asked for, but {missing}. Fix: "
                              f"{backend.fix}.")
        return backend
    order = ("x", "osmesa", "egl") if os.environ.get("DISPLAY") else ("osmesa", "egl")
    for name in order:
        if found[name]:
            return BACKENDS[name]
    raise RenderError(
        "labkit cannot render on this machine: no OpenGL library for off-screen rendering "
        "was found (looked for libOSMesa and libEGL"
        + (", and X through DISPLAY" if os.environ.get("DISPLAY") else "; DISPLAY is not set")
        + f"). Fix: {BACKENDS['osmesa'].fix}.")


def configure() -> Backend:
    """Point VTK at the chosen window class and keep its log off the student's screen.

    Called by every labkit function that makes a window; cheap after the first call.
    """
    global _chosen
    backend = choose_backend()
    os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = backend.window_class
    if _chosen is None:
        from labkit.render._pyvista import import_plotting
        from labkit.render._vtklog import install

        import_plotting()  # without matplotlib's pyplot: a third of a kernel's start
        install()
    _chosen = backend.name
    return backend
