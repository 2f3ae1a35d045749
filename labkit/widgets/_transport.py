"""How a live view's frames and slider moves travel between the kernel and the browser.

Where the frames went, measured in JupyterLab on this 2-core machine during a 2 s drag
of the 00 scene at 30 mouse moves a second (the load average 5–9): every value that
reached the kernel was drawn and shown, but only ~10 values a second reached it, ~15
with no rendering at all. ipywidgets lets a widget have one state message in flight:
a slider's next value waits until the kernel has answered the last one and its
"idle" has come back, a 60–100 ms round trip here. A 512² frame is 12 kB of JPEG at
quality 85 (8.5 kB at 50, 2–3 ms to encode either way), and Chromium's own CPU for a
drag is much the same with no frames at all, so neither the frame's size nor the
image's decode is what limits it: quality stays 85.

So where `anywidget <https://anywidget.dev>`_ is installed (its front end ships in its
wheel: JupyterLab, Notebook 7 and Voilà load it offline), the picture is a small widget
of labkit's own, ``LiveImage`` (:func:`live_image_class`). Its front end forwards the
moves of the view's sliders (and its Play) as custom messages, which ipywidgets does
not throttle, paced by the frames that come back: each frame carries the number of
moves the kernel had received (a move that changed nothing is answered by a message of
its own), at most three moves are on their way unanswered, and meanwhile only the newest
value of each slider is kept, to go when the next answer comes (or after 500 ms of
silence). Three, not two: with two, a move's round trip (90 ms and more on a loaded
machine) capped a drag at 0.75-0.77 frames a mouse move, 18.6-21.2 frames/s; with three
0.80-0.96, 20.7-22.1 frames/s and the last frame 93-135 ms after the release (four runs
each, load 2-4). The kernel renders the newest values it has (see
:class:`~labkit.widgets.LiveView`), so a drag shows as many frames as the kernel can
draw, each of a value just moved to, and nothing queues up on either side. The
slider's own state message still follows, so the kernel's widget ends on the final
value either way; the view ignores a value it already has. Only the page's own moves
are forwarded: a value that came from the kernel (a drag on the picture turning a
slider, a move made in another tab showing the view) is not sent back, where it
would arrive after newer ones and turn the view back.

Without anywidget (or with ``transport="ipywidgets"``) the view falls back on an
``ipywidgets.Image`` and ipywidgets' own slider messages. Either way the frame is an
``<img class="labkit-live-image">`` holding the JPEG or PNG bytes, and the view's
output carries the still frame for pages with no kernel.
"""

from __future__ import annotations

import functools
from typing import Any

__all__ = ["live_image_class", "make_image", "same_value", "slider_value"]

# The front end. `initialize` runs once per widget model (forwarding slider moves must
# not be repeated by every view of it); `render` once per displayed view.
_ESM = r"""
const AHEAD = 3;          // moves sent that the kernel has not answered yet, at most
const SILENCE_MS = 500;   // no answer for this long (a busy or restarted kernel): go on

function initialize({ model }) {
  let stops = [];
  let generation = 0;
  const waiting = new Map();  // control name -> its newest value not yet sent
  let sent = 0;      // moves this page sent
  let answered = 0;  // moves the kernel had when it sent its last frame or answer
  let watchdog = null;
  const flush = () => {
    if (!waiting.size || sent - answered >= AHEAD) return;
    for (const [name, value] of waiting) {
      model.send({ control: name, value });
      sent += 1;
    }
    waiting.clear();
    clearTimeout(watchdog);
    watchdog = setTimeout(() => { answered = sent; flush(); }, SILENCE_MS);
  };
  const answer = (moves) => {
    if (typeof moves !== "number") return;
    answered = Math.max(answered, moves);
    if (sent - answered <= 0) clearTimeout(watchdog);
    flush();
  };
  const listen = () => {
    stops.forEach((stop) => stop());
    stops = [];
    const mine = ++generation;
    for (const [name, id] of Object.entries(model.get("controls") || {})) {
      model.widget_manager.get_model(id).then((control) => {
        if (mine !== generation) return;  // the controls changed meanwhile, or closed
        const moved = () => {
          // A value the kernel set (an orbit drag turning the slider, a move made in
          // another tab) is the kernel's already; sent back late, it would undo the
          // moves made since. ipywidgets holds the kernel's state in _state_lock while
          // it applies it.
          const lock = control._state_lock;
          if (lock && Object.prototype.hasOwnProperty.call(lock, "value")) return;
          waiting.set(name, control.get("value"));
          flush();
        };
        control.on("change:value", moved);
        stops.push(() => control.off("change:value", moved));
      }, () => {});
    }
  };
  listen();
  model.on("change:controls", listen);
  // A frame says how many moves the kernel had; a move that changed nothing is
  // answered by a message of its own.
  model.on("change:moves", () => answer(model.get("moves")));
  model.on("msg:custom", (message) => answer(message && message.moves));
  return () => { generation++; clearTimeout(watchdog); stops.forEach((stop) => stop()); };
}

function render({ model, el }) {
  const img = document.createElement("img");
  img.className = "labkit-live-image";
  img.draggable = false;
  el.appendChild(img);
  let url = null;
  const size = () => {
    if (model.get("width")) img.width = model.get("width");
    if (model.get("height")) img.height = model.get("height");
  };
  const show = async () => {
    const value = model.get("value");
    if (!value || !value.byteLength) return;
    const next = URL.createObjectURL(
      new Blob([value], { type: "image/" + model.get("format") }));
    const previous = url;
    url = next;
    img.src = next;
    if (previous) {
      try { await img.decode(); } catch (error) { /* superseded by a newer frame */ }
      URL.revokeObjectURL(previous);
    }
  };
  size();
  show();
  model.on("change:value", show);
  model.on("change:width change:height", size);
  return () => { if (url) URL.revokeObjectURL(url); };
}

export default { initialize, render };
"""


@functools.cache
def live_image_class() -> type | None:
    """The :class:`LiveImage` widget class, or None without anywidget (imported on the
    first live view: anywidget and psygnal cost ~50-100 ms to import)."""
    try:
        import anywidget
        import traitlets
    except ImportError:
        return None

    class LiveImage(anywidget.AnyWidget):
        """The live view's picture: a frame's bytes, its format and size, and the
        sliders whose moves the front end forwards (``{name: widget model id}``)."""

        _esm = _ESM
        value = traitlets.Bytes(b"").tag(sync=True)
        format = traitlets.Unicode("jpeg").tag(sync=True)
        width = traitlets.Int(0).tag(sync=True)
        height = traitlets.Int(0).tag(sync=True)
        controls = traitlets.Dict().tag(sync=True)
        moves = traitlets.Int(0).tag(sync=True)  # slider moves received, as of this frame

    return LiveImage


def make_image(format: str, width: int, height: int, *, fast: bool = True) -> Any:
    """The picture widget of a live view: a :class:`LiveImage` where anywidget is
    installed and `fast`, else an ``ipywidgets.Image``; both hold the frame in
    ``.value``.

    Examples
    --------
    >>> make_image("jpeg", 64, 48, fast=False)._dom_classes
    ('labkit-live-image',)
    """
    live_image = live_image_class() if fast else None
    if live_image is not None:
        return live_image(format=format, width=width, height=height)
    import ipywidgets as w

    image = w.Image(format=format, width=width, height=height)
    image.add_class("labkit-live-image")
    return image


def same_value(a: Any, b: Any) -> bool:
    """Whether a control's new value is the one it has (True is not 1 here).

    >>> same_value(90, 90.0), same_value(True, 1), same_value("a", None)
    (True, False, False)
    """
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    try:
        return bool(a == b)
    except (TypeError, ValueError):  # e.g. arrays
        return False


def slider_value(widget: Any, value: Any) -> Any:
    """A forwarded slider move as the widget would hold it: clamped to its range, an
    int for an int slider; None if it is not a number.

    >>> import ipywidgets as w
    >>> slider_value(w.IntSlider(min=0, max=10), 12.4), slider_value(w.FloatSlider(), "x")
    (10, None)
    """
    import ipywidgets as w

    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != value:
        return None
    if isinstance(widget, w.FloatLogSlider):
        low, high = widget.base ** widget.min, widget.base ** widget.max
    else:
        low, high = widget.min, widget.max
    value = min(max(value, low), high)
    return round(value) if isinstance(widget, (w.IntSlider, w.Play)) else float(value)
