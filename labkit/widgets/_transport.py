"""Carry a live view's frames and slider moves between the kernel and the browser.

ipywidgets lets a widget have one state message in flight: a slider's next value waits
until the kernel has answered the last one and its "idle" has come back, so during a
drag the kernel hears a value once per round trip, however fast it draws. Where
`anywidget <https://anywidget.dev>`_ is installed (its front end ships in its wheel, so
JupyterLab, Notebook 7 and Voilà load it offline), the picture is therefore a small
widget of labkit's own, ``LiveImage`` (:func:`live_image_class`). Its front end forwards
the moves of the view's sliders (and its Play) as custom messages, which ipywidgets does
not throttle, paced by the frames that come back:

- each frame carries the number of moves the kernel had received, and a move that
  changed nothing is answered by a message of its own;
- at most three moves are on their way unanswered (one round trip on a loaded machine
  must not cap the drag at one frame per round trip), and meanwhile only the newest
  value of each slider is kept, to go when the next answer comes or after 500 ms of
  silence (a busy or restarted kernel);
- only the page's own moves are forwarded: a value that came from the kernel (a drag on
  the picture turning a slider, a move made in another tab showing the view) would
  arrive after newer ones and turn the view back.

The kernel renders the newest values it has (see :class:`~labkit.widgets.LiveView`), so
a drag shows as many frames as the kernel can draw, each of a value just moved to, and
nothing queues up on either side. The slider's own state message still follows, so the
kernel's widget ends on the final value either way; the view ignores a value it already
has. ``benchmarks/bench_browser.py`` measures a drag's frames with either transport.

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
    """Return the ``LiveImage`` widget class, or None where anywidget is not installed.

    The class is made on the first call, not at import: importing anywidget (and its
    psygnal) is left to the first live view, so ``import labkit.widgets`` stays cheap.
    """
    try:
        import anywidget
        import traitlets
    except ImportError:
        return None

    class LiveImage(anywidget.AnyWidget):
        """Hold a live view's picture and forward its sliders' moves from the page.

        Its traits are a frame's bytes, its format and size, the sliders whose moves
        the front end forwards (``{name: widget model id}``) and the number of moves
        the kernel had received when it sent the frame.
        """

        _esm = _ESM
        value = traitlets.Bytes(b"").tag(sync=True)
        format = traitlets.Unicode("jpeg").tag(sync=True)
        width = traitlets.Int(0).tag(sync=True)
        height = traitlets.Int(0).tag(sync=True)
        controls = traitlets.Dict().tag(sync=True)
        moves = traitlets.Int(0).tag(sync=True)  # slider moves received, as of this frame

    return LiveImage


def make_image(format: str, width: int, height: int, *, fast: bool = True) -> Any:
    """Make the picture widget of a live view.

    Parameters
    ----------
    format : {"jpeg", "png"}
        The encoding of the frames it will hold.
    width, height : int
        Its size on the page, in CSS pixels.
    fast : bool, default: True
        Make a ``LiveImage`` where anywidget is installed; with False (or without
        anywidget) an ``ipywidgets.Image``. Both hold the frame in ``.value``.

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
    """Tell whether a control's new value is the one it has.

    A slider's own message repeats a value the forwarded move already brought; that must
    not render again. ``True`` and ``1`` are different values here (a checkbox is not a
    slider), and values that cannot be compared (arrays) are never the same.

    Examples
    --------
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
    """Convert a forwarded slider move to the value `widget` would hold.

    The page's message is not trusted to be in range or of the right type: the value is
    clamped to the slider's range (a log slider's in its own units) and rounded for an
    integer slider or Play; anything that is not a finite number gives None.

    Examples
    --------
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
