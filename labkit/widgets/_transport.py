"""How a live view's frames and slider moves travel between the kernel and the browser.

Measured in JupyterLab on this machine, a 2 s drag at 30 mouse moves a second: the
kernel renders and encodes the 00 scene in 15–40 ms, a 512² JPEG is 12 kB, yet only
~10 new values a second reach it, and ~15 with no rendering at all. ipywidgets lets a
widget have one state message in flight: a slider's next value waits until the kernel
has answered the last one and its "idle" has come back (a 60–100 ms round trip on a
busy machine). The picture can only change as often as the kernel hears of a move.

So where `anywidget <https://anywidget.dev>`_ is installed (its front end ships in its
wheel: JupyterLab, Notebook 7 and Voilà load it offline), the picture is a small widget
of labkit's own, :class:`LiveImage`, whose front end

* forwards the moves of the view's sliders as custom messages (which ipywidgets does
  not throttle), paced by the frames that come back: at most two moves are on their
  way that no frame has answered yet; meanwhile only the newest value of each slider
  is kept, to go with the next frame (or after 300 ms of silence: a move that changed
  nothing brings no frame). The kernel renders the newest values it has (see
  :class:`~labkit.widgets.LiveView`), so a drag shows as many frames as the kernel
  can draw, each of a value just moved to, and nothing queues up on either side.
* The slider's own state message still follows, so the kernel's widget ends on the
  final value either way; the view ignores a value it already has.

Without anywidget the view falls back on ``ipywidgets.Image`` and ipywidgets' own slider
messages. Either way the frame is an ``<img class="labkit-live-image">`` holding the
JPEG or PNG bytes, and the view's output carries the still frame for pages with no
kernel.
"""

from __future__ import annotations

import functools
from typing import Any

__all__ = ["live_image_class", "make_image", "same_value", "slider_value"]

# The front end. `initialize` runs once per widget model (forwarding slider moves must
# not be repeated by every view of it); `render` once per displayed view.
_ESM = r"""
const AHEAD = 2;          // moves sent that no frame has answered yet, at most
const SILENCE_MS = 300;   // a move the kernel did not answer (no change): go on after

function initialize({ model }) {
  let stops = [];
  let generation = 0;
  const waiting = new Map();  // control name -> its newest value not yet sent
  let ahead = 0;
  let watchdog = null;
  const flush = () => {
    if (!waiting.size || ahead >= AHEAD) return;
    for (const [name, value] of waiting) model.send({ control: name, value });
    waiting.clear();
    ahead += 1;
    clearTimeout(watchdog);
    watchdog = setTimeout(() => { ahead = 0; flush(); }, SILENCE_MS);
  };
  const answered = () => {  // a frame arrived: the kernel has taken a move
    ahead = Math.max(0, ahead - 1);
    if (!ahead) clearTimeout(watchdog);
    flush();
  };
  const listen = () => {
    stops.forEach((stop) => stop());
    stops = [];
    const mine = ++generation;
    for (const [name, id] of Object.entries(model.get("controls") || {})) {
      model.widget_manager.get_model(id).then((control) => {
        if (mine !== generation) return;  // the controls changed meanwhile, or closed
        const moved = () => { waiting.set(name, control.get("value")); flush(); };
        control.on("change:value", moved);
        stops.push(() => control.off("change:value", moved));
      }, () => {});
    }
  };
  listen();
  model.on("change:controls", listen);
  model.on("change:value", answered);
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
