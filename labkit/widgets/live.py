"""``LiveView``: a scene in a notebook, re-rendered as its controls move.

One off-screen plotter per view, reused for every frame. Control events only record
the newest parameters, under a lock no render holds, so the kernel goes on taking events
while a frame is drawn; a worker thread renders whenever the scene is behind, with every
change that arrived meanwhile at once. A fast drag costs one render per frame the machine
can make, never a queue of stale ones. A scene whose frame costs more than that budget
draws it in passes (:meth:`labkit.render.Scene.passes`): the first comes quickly, the
next ones refine it while the controls rest, and a newer event ends the refinement.

In the browser (see :mod:`labkit.widgets._transport`) slider moves reach the kernel as
they happen, paced by the frames that come back, so a drag shows as many frames as
the kernel can draw, each of the newest parameters.
"""

from __future__ import annotations

import base64
import html
import threading
import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from labkit._validation import check_choice
from labkit.render.controls import Button, Dropdown, Play, Slider, Toggle
from labkit.render.scene import Scene
from labkit.widgets._encode import encode
from labkit.widgets._transport import make_image, same_value, slider_value

__all__ = ["LiveView"]


def _make_widget(control: Any) -> Any:
    import ipywidgets as w

    label = control.description or getattr(control, "name", "")
    style = {"description_width": "initial"}
    if isinstance(control, Slider):
        if control.log:
            return w.FloatLogSlider(value=control.value, min=np.log10(control.min),
                                    max=np.log10(control.max), step=control.step or 0.01,
                                    description=label, style=style, continuous_update=True)
        kind = w.IntSlider if control.is_int else w.FloatSlider
        extra = {"step": control.step} if control.step is not None else {}
        return kind(value=control.value, min=control.min, max=control.max, description=label,
                    style=style, continuous_update=True, **extra)
    if isinstance(control, Toggle):
        return w.Checkbox(value=control.value, description=label, style=style, indent=False)
    if isinstance(control, Dropdown):
        return w.Dropdown(options=list(control.options), value=control.value, description=label,
                          style=style)
    if isinstance(control, Play):
        return w.Play(value=control.value, min=control.min, max=control.max,
                      interval=control.interval_ms, description=label)
    if isinstance(control, Button):
        return w.Button(description=control.description)
    raise TypeError(f"unknown control {control!r}")


def _close(passes: Iterator[Any]) -> None:
    """End a scene's passes early, so that the scene tidies up now.

    A generator's ``finally`` then runs at once, not whenever the garbage collector finds
    it. :meth:`labkit.render.Scene.passes` promises an iterator; a generator has
    ``close``.
    """
    close = getattr(passes, "close", None)
    if close is not None:
        close()


class LiveView:
    """Show `scene` with its controls; every change re-renders it.

    Parameters
    ----------
    scene : labkit.render.Scene
        The scene to show; the view owns it from now on and closes it with itself.
    threaded : bool, default: True
        Render in a worker thread, coalescing rapid changes. ``False`` renders inside
        each change (useful in tests that count renders).
    format : {"jpeg", "png"}, default: "jpeg"
        How frames travel to the browser: JPEG is smaller and faster to encode, PNG
        exact.
    quality : int, default: 85
        JPEG's quality.
    orbit : bool, default: True
        Drag on the image to orbit the camera (needs the optional ``ipyevents``).
    transport : {"fast", "ipywidgets"}, default: "fast"
        ``"fast"``: slider moves forwarded as they happen, paced by the frames that
        come back (needs ``anywidget``; without it, as ``"ipywidgets"``).
        ``"ipywidgets"``: an ``ipywidgets.Image`` and the sliders' own messages, which
        ipywidgets sends one at a time, each after the kernel answered the last.

    Examples
    --------
    A notebook cell ending in ``view`` shows the image and its sliders; here the view is
    driven as a student would drive it:

    >>> from labkit.render.basics import LitScene
    >>> view = LiveView(LitScene(size=(96, 64)), threaded=False)
    >>> view.set(rotation=90); view.frame().shape
    (64, 96, 3)
    >>> view.renders                          # the first frame, then one for the change
    2
    >>> view.set(rotation=90); view.renders   # the value it already had: no change
    2
    >>> view.close()
    """

    def __init__(self, scene: Scene, *, threaded: bool = True, format: str = "jpeg",
                 quality: int = 85, orbit: bool = True, transport: str = "fast") -> None:
        import ipywidgets as w

        if not isinstance(scene, Scene):
            raise TypeError(f"scene must be a labkit.render.Scene; got {type(scene).__name__}")
        check_choice("transport", transport, ("fast", "ipywidgets"))
        self.scene = scene
        self.format = format
        self.quality = quality
        self.threaded = threaded
        self.renders = 0  # frames drawn to the end of their refinement
        self.last_render_s = 0.0  # the last frame's time, first pass to final one
        # Two locks: _state (held for microseconds) guards the pending changes and the
        # versions; _render (held while a frame is drawn) guards the scene and its plotter.
        self._state = threading.Lock()
        self._wake = threading.Condition(self._state)
        self._render = threading.RLock()
        self._pending: dict[str, Any] = {}
        self._wanted = 0  # version of the newest parameters
        self._shown = -1  # version of the frame on screen
        self._frame: np.ndarray | None = None
        self._refined = False  # whether the frame on screen is the scene's final one
        self.first_pass_s = 0.0  # the last frame's first pass, from its event's turn
        #: How long the controls must rest before a scene that refines draws past its
        #: first pass (seconds).
        self.rest_s = 0.06
        self._error: BaseException | None = None
        self._closed = False
        self._worker: threading.Thread | None = None
        self.frames_sent = 0  # frames encoded for the browser, passes included
        self.moves_forwarded = 0  # slider moves that came by the fast transport
        self._moves_received = 0  # messages of moves, understood or not

        width, height = scene.size
        self.image = make_image(format, width, height, fast=transport == "fast")
        self.fast = hasattr(self.image, "controls")
        self.status = w.HTML()
        self.controls: dict[str, Any] = {}
        buttons = []
        for control in scene.controls():
            widget = _make_widget(control)
            if isinstance(control, Button):
                widget.on_click(lambda _b, c=control: self._press(c))
                buttons.append(widget)
            else:
                widget.observe(lambda change, n=control.name: self._changed(n, change["new"]),
                               names="value")
                self.controls[control.name] = widget
        rows = [w.HBox(buttons)] if buttons else []
        if self.fast:
            self.image.add_class("labkit-live-picture")
            self.image.controls = {name: widget.model_id
                                   for name, widget in self.controls.items()
                                   if isinstance(widget, (w.IntSlider, w.FloatSlider,
                                                          w.FloatLogSlider, w.Play))}
            self.image.on_msg(self._message)
        self.widget = w.VBox([self.image, *self.controls.values(), *rows, self.status])
        self.widget.add_class("labkit-live-view")
        self._orbit = self._attach_orbit() if orbit else None
        self._render_now(complete=True)  # the exact frame, also the output's still

    # -- events -----------------------------------------------------------------------
    def _changed(self, name: str, value: Any) -> bool:
        if name not in self.scene.params:
            self.scene.set(**{name: value})  # the scene's error, naming its parameters
        with self._state:
            if same_value(value, self._pending.get(name, self.scene.params.get(name))):
                return False  # e.g. the slider's own message, after its forwarded move
            self._pending[name] = value
        self._request()
        return True

    def _message(self, _widget: Any, content: Any, _buffers: Any) -> None:
        """Take a slider move forwarded by the picture's front end.

        The next frame answers it (it carries the count of moves received); a move that
        changes nothing, or is not understood, is answered at once, so the page's count
        of unanswered moves never sticks.
        """
        if not isinstance(content, dict) or "control" not in content:
            return
        with self._state:
            self._moves_received += 1
        name = content["control"]
        value = slider_value(self.controls[name], content.get("value")) \
            if name in self.controls else None
        if value is not None:
            self.moves_forwarded += 1
        if value is None or not self._changed(name, value):
            self.image.send({"moves": self._moves_received})

    def _current(self, name: str) -> Any:
        with self._state:
            return self._pending.get(name, self.scene.params.get(name))

    def _press(self, control: Button) -> None:
        value = control.pressed(self._current(control.name))
        widget = self.controls.get(control.name)
        if widget is not None:
            if widget.value != value:
                widget.value = value  # its observer records the change
        else:
            self._changed(control.name, value)

    def _attach_orbit(self) -> Any:
        try:
            from ipyevents import Event
        except ImportError:
            return None
        event = Event(source=self.image, watched_events=["mousedown", "mouseup", "mousemove"],
                      prevent_default_action=True)
        state: dict[str, Any] = {"down": None}

        def handle(e: dict) -> None:
            if e["type"] == "mousedown":
                state["down"] = (e["relativeX"], e["relativeY"])
            elif e["type"] == "mouseup":
                state["down"] = None
            elif e["type"] == "mousemove" and state["down"] is not None:
                x0, y0 = state["down"]
                state["down"] = (e["relativeX"], e["relativeY"])
                self.orbit(e["relativeX"] - x0, e["relativeY"] - y0)

        event.on_dom_event(handle)
        return event

    def orbit(self, dx: float, dy: float) -> None:
        """Apply a mouse drag of (dx, dy) pixels on the picture.

        The scene turns its camera, or moves the sliders it aims its camera by (see
        :meth:`labkit.render.Scene.orbit`); either way the next frame shows it.
        """
        with self._render:
            self._apply_pending()
            changes = self.scene.orbit(dx, dy)
        if changes:
            self.set(**changes)
        else:
            self._request()

    # -- rendering --------------------------------------------------------------------
    def _request(self) -> None:
        with self._state:
            self._wanted += 1
            if self.threaded:
                if self._worker is None or not self._worker.is_alive():
                    self._worker = threading.Thread(target=self._work, daemon=True,
                                                    name="labkit-live-view")
                    self._worker.start()
                self._wake.notify_all()
        if not self.threaded:
            self._render_now()

    def _work(self) -> None:
        while True:
            with self._state:
                while not self._closed and self._shown >= self._wanted:
                    if not self._wake.wait(timeout=5.0) and self._shown >= self._wanted:
                        # idle: let the thread end; the next change starts another
                        self._worker = None
                        return
                if self._closed:
                    return
            self._render_now()

    def _apply_pending(self) -> int:
        """Hand the changes recorded so far to the scene; returns their version."""
        with self._state:
            changes, self._pending = self._pending, {}
            version = self._wanted
        if changes:
            self.scene.set(**changes)
        return version

    def _render_now(self, *, complete: bool = False) -> None:
        """Draw the newest parameters through the scene's :meth:`~Scene.passes`.

        Threaded, each frame a pass yields goes on screen at once, and a newer event ends
        the refinement between two passes (the worker then draws the newer parameters).
        A scene that :attr:`~Scene.refines` shows its first pass, then waits until the
        controls rest for :attr:`rest_s` (without holding the scene, so events and orbit
        drags go on) before it refines: during a drag only first passes are drawn.
        Unthreaded, or with `complete` (the first frame, :meth:`frame`), the scene's
        :meth:`~Scene.render` draws the exact frame at once.
        """
        progressive = self.threaded and not complete
        with self._render:
            if self._closed:
                return
            version = self._apply_pending()
            if self._shown >= version and self._frame is not None and self._refined:
                return  # another thread drew this version already
            start = time.perf_counter()
            passes = self.scene.passes() if progressive else self._exact()
            if not self._draw(passes, version, start, progressive=progressive,
                              pause=progressive and self.scene.refines):
                return
        rested = self._rested(version)
        with self._render:
            if not rested or self._closed:
                _close(passes)  # an abandoned refinement tidies up the scene now
                return
            self._draw(passes, version, start, progressive=True, pause=False)

    def _draw(self, passes: Iterator[np.ndarray | None], version: int, start: float, *,
              progressive: bool, pause: bool) -> bool:
        """Show what `passes` yields.

        Returns True when it stopped, as `pause` asks, after the first frame with the
        rest of the passes still to come; False when they ended, failed (the error goes
        under the image) or a newer event superseded them.
        """
        try:
            for frame in passes:
                if frame is not None:
                    first = self._shown < version or self._refined
                    self._show(frame, version)
                    if first:
                        self.first_pass_s = time.perf_counter() - start
                        if pause:
                            return True
                if progressive and self._superseded(version):
                    _close(passes)
                    return False
        except Exception as exc:  # shown under the image; frame() re-raises it
            _close(passes)
            self._error = exc
            self._shown = version
            self._refined = True
            self.status.value = (f"<pre class='labkit-error' style='color:#b3261e'>"
                                 f"{html.escape(type(exc).__name__)}: "
                                 f"{html.escape(str(exc))}</pre>")
            return False
        self._refined = True
        self.renders += 1
        self.last_render_s = time.perf_counter() - start
        return False

    def _rested(self, version: int) -> bool:
        """Wait until no event came for :attr:`rest_s`; False as soon as one comes."""
        deadline = time.perf_counter() + self.rest_s
        with self._state:
            while self._wanted == version and not self._closed:
                left = deadline - time.perf_counter()
                if left <= 0:
                    return True
                self._wake.wait(left)
            return False

    def _exact(self) -> Iterator[np.ndarray]:
        yield self.scene.render()

    def _superseded(self, version: int) -> bool:
        with self._state:
            return self._wanted > version

    def _show(self, frame: np.ndarray, version: int) -> None:
        self._error = None
        self._frame = frame
        self._refined = False
        data = encode(frame, format=self.format, quality=self.quality)
        if self.fast:
            with self.image.hold_sync():  # one message: the frame and the moves it answers
                self.image.moves = self._moves_received
                self.image.value = data
        else:
            self.image.value = data
        self.frames_sent += 1
        self._shown = version
        if self.status.value:
            self.status.value = ""

    def set(self, **values: Any) -> None:
        """Move controls as a student would (names as in the scene's controls).

        As in the browser, setting a control to the value it already has is no change:
        nothing renders, and `renders` and `last_render_s` stay as they were.
        """
        for name, value in values.items():
            if name in self.controls:
                self.controls[name].value = value
            else:
                self._changed(name, value)

    def frame(self) -> np.ndarray:
        """Return the image for the current parameters, ``(H, W, 3)`` uint8.

        Renders the exact frame first if the one on screen is behind the controls or not
        yet refined. Raises the error of the last render, if it failed (a shader that
        does not compile, say), so a test or a notebook cell sees it.
        """
        with self._render:
            with self._state:
                behind = self._shown < self._wanted or not self._refined
            if behind:
                self._render_now(complete=True)
            if self._error is not None:
                raise self._error
            assert self._frame is not None
            return self._frame.copy()

    def close(self) -> None:
        """Close the plotter and the widgets."""
        with self._state:
            self._closed = True
            self._wake.notify_all()
        with self._render:
            self.scene.close()
        if self._orbit is not None:
            self._orbit.close()
        self.widget.close()
        for widget in (self.image, self.status, *self.controls.values()):
            widget.close()

    def still(self) -> bytes:
        """Return the frame on screen, encoded as the view sends it (JPEG or PNG bytes)."""
        return self.image.value

    def _repr_mimebundle_(self, **kwargs: Any) -> Any:
        """Return the widget, and beside it the frame on screen as a plain image.

        A page with no kernel and no widget state (GitHub, nbviewer, nbconvert's HTML)
        shows the image instead of "VBox(...)"; it is the frame at the time the view is
        displayed.
        """
        bundle = self.widget._repr_mimebundle_(**kwargs)
        data, metadata = bundle if isinstance(bundle, tuple) else (bundle, {})
        data = dict(data or {})
        if self.image.value:
            data[f"image/{self.format}"] = base64.b64encode(self.image.value).decode("ascii")
        data["text/plain"] = f"<LiveView of {type(self.scene).__name__}>"
        return (data, metadata) if metadata else data
