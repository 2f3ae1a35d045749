"""A scene: actors in one reused off-screen plotter, steered by named parameters.

Each lecture's renders are :class:`Scene` subclasses. The same object serves the live
view (:class:`labkit.widgets.LiveView`), the gallery, the tests and the benchmarks::

    class Spinning(Scene):
        def controls(self):
            return [Slider("angle", 0, 360, 0, step=1, description="angle")]
        def build(self, plotter):
            self.actor = plotter.add_mesh(pyvista.Cube(), color="tomato")
        def update(self, *, angle, **_):
            self.actor.orientation = (0, angle, 0)

    image = Spinning(size=(256, 256)).render(angle=30)      # (256, 256, 3) uint8

The contract every scene keeps:

* ``Scene(size=(width, height), **params)``: the size is per instance (the class
  attribute is the default), the parameters are the controls' names.
* Model state (what a played frame has turned, say) is made in ``__init__`` and changed
  in :meth:`set` (through :meth:`advance`), never in :meth:`build` or :meth:`update`:
  the state is the same whether or not the scene was ever drawn.
* Where the camera moves with the parameters, one pure method computes it from them,
  and both :meth:`update` and the CPU twin call it.
* A scene that has a CPU twin names it ``cpu_render(**changes)``: like :meth:`render`,
  it applies `changes` and returns the frame for the current parameters, computed in
  numpy (``(H, W, 3)`` uint8).
* :meth:`update` names the parameters it reads as keyword-only arguments and takes the
  rest as ``**_`` (the base's ``(*args, **params)`` lets a type checker accept that).
  A scene that extends another scene's update takes ``**params``, hands them to
  ``super().update(**params)`` and reads its own from them, since an override that
  requires a name its base does not is not a valid override.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from labkit._validation import check_int
from labkit.render.controls import Button, Control, Slider

if TYPE_CHECKING:
    from labkit.render.plotter import Lighting

__all__ = ["Scene"]

_SceneT = TypeVar("_SceneT", bound="Scene")


def _check_size(size: Any) -> tuple[int, int]:
    try:
        width, height = size
    except (TypeError, ValueError):
        raise ValueError(f"size must be a pair (width, height); got {size!r}") from None
    return (check_int("width", width, minimum=1, maximum=8192),
            check_int("height", height, minimum=1, maximum=8192))


class Scene:
    """Base class of every labkit scene.

    Parameters
    ----------
    size : (int, int), optional
        Width and height of the frame in pixels; the class's `size` if not given.
    **params
        Starting values of the scene's parameters (see :meth:`controls`).

    Subclasses set `size`, `background`, `anti_aliasing`, `lighting` as class attributes,
    and override :meth:`controls`, :meth:`build` and :meth:`update` (and :meth:`advance`
    where played frames change the model).
    """

    size: tuple[int, int] = (512, 512)
    background: Any = "white"
    anti_aliasing: bool | str = False
    lighting: Lighting = "light kit"
    #: Parameters a mouse drag turns (horizontal, vertical), in degrees, for scenes
    #: that place their camera from sliders (None for an axis the drag leaves alone);
    #: None lets a drag turn the camera itself.
    orbit_params: tuple[str | None, str | None] | None = None
    #: For scenes that draw in :meth:`passes`: the work one pass may do before it
    #: yields (seconds), and how often a refinement shows a new frame.
    step_s: float = 0.012
    show_every_s: float = 0.1
    #: A live view's first pass during a drag draws the scene at a fraction of the
    #: resolution (the window's lower-left part: at 1/2, a quarter of the fragments) and
    #: shows that smaller frame; the exact frame follows once the controls rest. Only
    #: when the scene's exact frame took longer than :meth:`preview_over` the last time
    #: (a frame that cheap is shown exactly at once), and at the least fraction 1/k,
    #: 2 ≤ k ≤ `preview_scale`, that brings that time under it (see
    #: :meth:`preview_factor`). 1: never. `preview_over_s` is the limit of a frame of
    #: 512² pixels or more; a smaller frame's is in proportion to its pixels, down to a
    #: quarter, since a smaller frame costs a live view less to show, while its fixed
    #: costs stay. A shader that reads ``gl_FragCoord`` gets the size it is drawn at
    #: through :meth:`drawn_size`.
    preview_scale: int = 3
    preview_over_s: float = 0.006

    def __init__(self, *, size: tuple[int, int] | None = None, **params: Any) -> None:
        self.plotter: Any = None
        self._orbit_rest: dict[str, float] = {}  # what a drag's integer sliders still owe
        self._scale = 1  # > 1 while render() draws a preview
        self._exact_s = 0.0  # how long the last exact frame took
        self._last_preview = (0, 0.0)  # the last preview's k and time
        self.preview_was_exact = False  # whether the last preview() drew the exact frame
        #: While :meth:`update` runs for a preview, the preview's scale (else 1): a
        #: scene may do cheaper work for a frame drawn at a fraction of the resolution.
        self.drawing_scale = 1
        if size is not None:
            self.size = _check_size(size)
        self.params: dict[str, Any] = {
            c.name: c.value for c in self.controls() if not isinstance(c, Button)}
        self.set(**params)

    # -- to override ---------------------------------------------------------------
    def controls(self) -> list[Control]:
        """Return the controls a live view shows; their values are the scene's parameters."""
        return []

    def build(self, plotter: Any) -> None:
        """Add actors, textures, shaders and the camera to a fresh plotter."""
        raise NotImplementedError

    def update(self, *args: Any, **params: Any) -> None:
        """Change actors and uniforms to match `params` (all parameters, every time).

        :meth:`draw` calls it as ``update(**self.params)``, never with a positional
        argument. A subclass names the parameters it reads as keyword-only arguments
        and takes the rest as ``**_``: ``def update(self, *, angle, **_)``. The base
        takes ``*args: Any, **params: Any`` because a type checker accepts any
        override of that signature, which keyword-only ones need (each one requires
        names the base does not).
        """

    def advance(self, before: dict[str, Any]) -> None:
        """Change the model state that follows from the parameters' last change.

        `before` holds the parameters before it, :attr:`params` after (a played frame
        turning the model, say); :meth:`set` calls it after every change. Scenes
        without such state leave it alone.
        """

    # -- provided --------------------------------------------------------------------
    def set(self, **changes: Any) -> None:
        """Change parameters (unknown names are an error listing the known ones)."""
        unknown = set(changes) - set(self.params)
        if unknown and self.params:
            known = ", ".join(sorted(self.params))
            raise TypeError(f"{type(self).__name__} has no parameter "
                            f"{', '.join(sorted(unknown))}; its parameters are {known}")
        before = dict(self.params)
        self.params.update(changes)
        self.advance(before)

    def press(self, button: Button) -> Any:
        """Apply a button press to the parameters; returns the parameter's new value."""
        value = button.pressed(self.params.get(button.name))
        self.set(**{button.name: value})
        return value

    def orbit(self, dx: float, dy: float) -> dict[str, Any] | None:
        """Turn the view for a mouse drag of (dx, dy) pixels: half a degree a pixel.

        With `orbit_params` it returns the changed parameters (clipped to their
        sliders' ranges) for the view to set, so the sliders follow the drag;
        otherwise it turns the plotter's camera and returns None. An integer slider
        moves to the nearest whole value and keeps the rest for the next move, so a
        drag made of many small moves turns it as far as the same drag at once.
        """
        if self.orbit_params is not None:
            ranges = {c.name: (c.min, c.max) for c in self.controls() if isinstance(c, Slider)}
            changes = {}
            for name, delta in zip(self.orbit_params, (-0.5 * dx, 0.5 * dy), strict=True):
                if name is None:
                    continue
                low, high = ranges.get(name, (-np.inf, np.inf))
                kind = type(self.params[name])
                wanted = min(max(self.params[name] + self._orbit_rest.get(name, 0.0) + delta,
                                 low), high)
                changes[name] = kind(round(wanted)) if kind is int else kind(wanted)
                self._orbit_rest[name] = wanted - changes[name]
            return changes
        camera = self.open().camera
        camera.Azimuth(-0.5 * dx)
        camera.Elevation(0.5 * dy)
        camera.OrthogonalizeViewUp()
        return None

    def open(self) -> Any:
        """Make the plotter and build the scene (once); return the plotter."""
        if self.plotter is None:
            from labkit.render.plotter import make_plotter

            plotter = make_plotter(self.size, background=self.background,
                                   anti_aliasing=self.anti_aliasing, lighting=self.lighting)
            try:
                self.build(plotter)
            except BaseException:
                plotter.close()
                raise
            self.plotter = plotter
        return self.plotter

    def render(self, **changes: Any) -> np.ndarray:
        """Apply `changes`, update the scene and return the frame, ``(H, W, 3)`` uint8."""
        start = time.perf_counter()
        self.set(**changes)
        self.open()
        scale, self._scale = self._scale, 1  # a preview asked for; consumed here
        frame = self.draw(scale=scale)
        if scale == 1:
            self._exact_s = time.perf_counter() - start
        return frame

    def draw(self, *, scale: int = 1) -> np.ndarray:
        """Update the open scene from its parameters and grab the frame.

        With `scale` > 1 the frame is drawn at 1/`scale` of the resolution, in the
        window's lower-left part, and is ``(H // scale, W // scale, 3)``.
        """
        from labkit.render.plotter import grab

        plotter = self.plotter
        self.drawing_scale = scale
        try:
            self.update(**self.params)
        finally:
            self.drawing_scale = 1
        if scale == 1:
            return grab(plotter, context=type(self).__name__)
        width, height = self.size
        small = (max(width // scale, 1), max(height // scale, 1))
        renderer = plotter.renderer
        try:
            renderer.SetViewport(0.0, 0.0, small[0] / width, small[1] / height)
            self.drawn_size(small)
            return grab(plotter, context=type(self).__name__, region=small)
        finally:
            renderer.SetViewport(0.0, 0.0, 1.0, 1.0)
            self.drawn_size(self.size)

    def drawn_size(self, size: tuple[int, int]) -> None:
        """Take the size (width, height) of the part of the window the next frame fills.

        :meth:`draw` calls it before a preview and with :attr:`size` after it. Scenes
        whose shaders read ``gl_FragCoord`` pass it on to them; others need nothing.
        """

    def passes(self, **changes: Any) -> Iterator[np.ndarray | None]:
        """Yield the frame for the parameters a little at a time, for a live view.

        Yields frames of rising quality, and ``None`` after a step of work with no new
        frame to show, so a live view can look for newer events between steps and drop
        the rest. A frame before the last may be smaller than :attr:`size` (a preview at
        a fraction of the resolution; a live view shows it at its own size). The last
        item is always the frame :meth:`render` returns, exactly.
        A scene whose frame costs more than a live view's budget (many renders, a CPU
        twin) overrides this so its first frame comes quickly; by default it yields
        :meth:`render`'s frame, after a :meth:`preview` when :attr:`refines`.
        """
        if self.refines:
            frame = self.preview(**changes)
            yield frame
            if self.preview_was_exact:  # the scene's render() drew it exactly
                return
        yield self.render(**changes)

    @property
    def refines(self) -> bool:
        """Whether :meth:`passes` yields more than the exact frame now.

        True for a preview (the last exact frame was slow) or a scene's own passes: a
        live view then waits for the controls to rest before it draws past the first.
        """
        if type(self).passes is not Scene.passes:
            return True
        return (self.preview_scale > 1 and self.plotter is not None
                and self._exact_s > self.preview_over())

    def preview_over(self) -> float:
        """Return the time (seconds) over which an exact frame calls for a preview.

        It is `preview_over_s` for a frame of 512² pixels or more, in proportion to the
        pixels below, and at least a quarter of it.

        Examples
        --------
        >>> Scene(size=(512, 512)).preview_over(), Scene(size=(256, 256)).preview_over()
        (0.006, 0.0015)
        """
        width, height = self.size
        return self.preview_over_s * min(1.0, max(0.25, width * height / 512 ** 2))

    def preview(self, **changes: Any) -> np.ndarray:
        """Return :meth:`render`'s frame drawn at a fraction of the resolution.

        The frame is ``(H // k, W // k, 3)`` uint8, k from :meth:`preview_factor`, at
        most :attr:`preview_scale` (a live view shows it at its full size, and sends a
        quarter of the bytes). A scene whose own :meth:`render` calls the base one keeps
        what it does to the frame; one whose :meth:`render` does not gives its exact
        frame (:attr:`preview_was_exact`).
        """
        self._scale = k = self.preview_factor()
        start = time.perf_counter()
        try:
            frame = self.render(**changes)
            self._last_preview = (k, time.perf_counter() - start)
        finally:
            # still set when render() never reached the base one: the frame is exact
            self.preview_was_exact = self._scale > 1
            self._scale = 1
        return frame

    def preview_factor(self) -> int:
        """Return the k of the next :meth:`preview`, drawn at 1/k of the resolution.

        The fragments' work falls as k², so k is the least k ≥ 2 with the last exact
        frame's time / k² under :meth:`preview_over`, at most :attr:`preview_scale`; one
        coarser when the last preview, at that k or coarser, still took longer than
        that, and the last one's k while it took more than half of it.

        Examples
        --------
        >>> scene = Scene()
        >>> scene._exact_s = 0.020; scene.preview_factor()  # 20 ms / 4 = 5 ms
        2
        >>> scene._exact_s = 0.050; scene.preview_factor()  # 50 ms / 9 = 5.6 ms
        3
        """
        if self.preview_scale <= 1:
            return 1
        over = self.preview_over()
        need = math.inf if over <= 0 else math.ceil(math.sqrt(self._exact_s / over))
        last_k, last_s = self._last_preview
        if last_k >= need:  # a frame's fixed costs do not shrink with k: mind the last
            if last_s > over:
                need = last_k + 1  # still too slow: one step coarser
            elif last_s > over / 2:
                need = last_k  # within, but not by enough to go finer (no flicker)
        return int(min(self.preview_scale, max(2, need)))

    def close(self) -> None:
        """Close the plotter and free its window's memory; :meth:`open` makes a new one."""
        if self.plotter is not None:
            self.plotter.close()
            self.plotter = None

    def __enter__(self: _SceneT) -> _SceneT:
        """Return the scene itself, for ``with Scene() as scene``."""
        return self

    def __exit__(self, *exc: object) -> None:
        """Close the plotter (:meth:`close`), whether or not the block raised."""
        self.close()

