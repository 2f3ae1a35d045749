"""What a student sees of a live view: its picture and its sliders, read in the page.

A slider is found by its description (the label ipywidgets shows), dragged with the
mouse like a student would, and the picture's pixels are read back through a canvas so
"it changed" means the pixels differ, not merely that a new frame arrived.
"""

from __future__ import annotations

import base64
import io
import re
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["JPEG_MEAN_ERROR", "browser_picture", "drag_frame_rate", "drag_picture",
           "drag_slider", "keep_image", "live_view", "slider_changes_picture",
           "wait_image_change", "wait_picture"]

#: How far a picture shown in the page may be from the kernel's frame it encodes: the
#: mean |browser - kernel| per channel, 0-255 (0.35 measured for JPEG at quality 85).
JPEG_MEAN_ERROR = 1.5


def _slider_label(page: Any, slider: str | None, selector: str = ".widget-slider .widget-label"
                  ) -> Any:
    if slider is None:
        return page.locator(selector)
    return page.locator(selector, has_text=re.compile("^" + re.escape(slider) + "$"))


def live_view(page: Any, slider: str | None, *, timeout: float = 60.0, nth: int = 0) -> Any:
    """The `nth` ``.labkit-live-view`` (the first by default) with a slider described
    `slider` (None: any)."""
    view = page.locator(".labkit-live-view").filter(has=_slider_label(page, slider)).nth(nth)
    view.wait_for(state="visible", timeout=timeout * 1000)
    return view


_PICTURE_JS = """img => {
  if (!img.complete || !img.naturalWidth) return null;
  const canvas = document.createElement('canvas');
  canvas.width = img.naturalWidth; canvas.height = img.naturalHeight;
  canvas.getContext('2d').drawImage(img, 0, 0);
  return canvas.toDataURL('image/png');
}"""


def browser_picture(image: Any) -> np.ndarray | None:
    """The pixels the page shows in `image` (an ``<img>`` locator), ``(H, W, 3)`` uint8;
    None until it has loaded."""
    from PIL import Image

    url = image.evaluate(_PICTURE_JS)
    if url is None:
        return None
    data = base64.b64decode(url.split(",", 1)[1])
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def wait_picture(image: Any, frame: np.ndarray, *, within: float = 20.0,
                 error: float = JPEG_MEAN_ERROR) -> tuple[np.ndarray | None, float]:
    """Poll until `image` shows `frame` within `error` (the mean per channel), at most
    `within` seconds. Returns the last picture read and its mean error (inf if it never
    loaded or its size differs)."""
    deadline = time.monotonic() + within
    while True:
        shown = browser_picture(image)
        away = (float(np.abs(shown.astype(float) - frame).mean())
                if shown is not None and shown.shape == frame.shape else float("inf"))
        if away <= error or time.monotonic() > deadline:
            return shown, away
        time.sleep(0.1)


def drag_picture(image: Any, dx: int, dy: int, *, steps: int = 16) -> tuple[int, int]:
    """Drag the mouse across `image` as a student orbits: press near its centre, move
    (dx, dy) pixels in `steps` real mouse moves, release. Whole pixels, so the moves the
    page reports add up to exactly (dx, dy). Returns the point pressed (page pixels)."""
    image.scroll_into_view_if_needed()
    box = image.bounding_box()
    assert box, "the picture is not visible"
    x0, y0 = round(box["x"] + box["width"] / 2 - dx / 2), round(box["y"] + box["height"] / 2
                                                                 - dy / 2)
    mouse = image.page.mouse
    mouse.move(x0, y0)
    mouse.down()
    mouse.move(x0 + dx, y0 + dy, steps=steps)
    mouse.up()
    return x0, y0


_IMAGE_JS = """(img, mode) => {
  if (!img.complete || !img.naturalWidth) return null;
  const canvas = document.createElement('canvas');
  canvas.width = img.naturalWidth; canvas.height = img.naturalHeight;
  const g = canvas.getContext('2d');
  g.drawImage(img, 0, 0);
  const data = g.getImageData(0, 0, canvas.width, canvas.height).data;
  if (mode === 'keep') { window.__labkitBefore = data; return data.length; }
  const before = window.__labkitBefore;
  if (!before || before.length !== data.length) return 1.0;
  let changed = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (Math.abs(data[i] - before[i]) > 8 || Math.abs(data[i + 1] - before[i + 1]) > 8
        || Math.abs(data[i + 2] - before[i + 2]) > 8) changed++;
  }
  return changed / (data.length / 4);
}"""


def keep_image(image: Any, timeout: float = 30.0) -> None:
    """Remember the image's current pixels (waits until it has loaded)."""
    deadline = time.monotonic() + timeout
    while image.evaluate(_IMAGE_JS, "keep") is None:
        if time.monotonic() > deadline:
            raise TimeoutError("the live image never loaded")
        time.sleep(0.05)


def wait_image_change(image: Any, *, within: float, since: float,
                      min_fraction: float = 0.001) -> tuple[float, float]:
    """Poll until the image's pixels differ from :func:`keep_image`'s.

    Returns ``(seconds since `since` (a perf_counter time), fraction of pixels changed)``;
    the fraction is 0.0 if nothing changed within `within` seconds of `since`.
    """
    while True:
        value = image.evaluate(_IMAGE_JS, "compare")
        now = time.perf_counter()
        if value is not None and value >= min_fraction:
            return now - since, float(value)
        if now - since > within:
            return now - since, float(value or 0.0)
        time.sleep(0.02)


def drag_slider(view: Any, slider: str | None, to_fraction: float, steps: int = 1
                ) -> tuple[str, str, float]:
    """Drag the slider described `slider` (None: the first) to `to_fraction` of its track.

    One step (the default) is one value change. Returns ``(its description, its readout
    after the drag, the perf_counter time just before the first move of the handle)``.

    """
    box = view.locator(".widget-slider").filter(
        has=_slider_label(view.page, slider, ".widget-label")).first
    box.scroll_into_view_if_needed()
    handle = box.locator(".noUi-handle").first
    track = box.locator(".noUi-base, .noUi-target").first.bounding_box()
    grip = handle.bounding_box()
    assert track and grip, f"slider {slider!r} has no visible track"
    mouse = view.page.mouse
    x0, y = grip["x"] + grip["width"] / 2, grip["y"] + grip["height"] / 2
    x1 = track["x"] + to_fraction * track["width"]
    mouse.move(x0, y)
    mouse.down()
    moved = time.perf_counter()
    for i in range(1, steps + 1):
        mouse.move(x0 + (x1 - x0) * i / steps, y)
    mouse.up()
    return (box.locator(".widget-label").first.inner_text(),
            box.locator(".widget-readout").first.inner_text(), moved)


def slider_changes_picture(view: Any, slider: str | None, to_fraction: float,
                           artifacts: Path, *, wait: float = 5.0) -> dict[str, Any]:
    """Drag a slider of `view` and time how long its picture takes to change.

    Screenshots the view before and after into `artifacts`. Returns the figures:
    ``slider``, ``readout``, ``drag_s`` (press to release, as the page was driven),
    ``slider_to_new_pixels_s`` (from the handle's move, so it includes the drag's own
    round trips; about ``wait`` if nothing changed) and ``pixels_changed`` (a fraction).
    """
    image = view.locator("img.labkit-live-image").first
    keep_image(image)
    view.screenshot(path=str(artifacts / "view_before.png"))
    pressed = time.perf_counter()
    label, readout, moved = drag_slider(view, slider, to_fraction)
    released = time.perf_counter()
    latency, fraction = wait_image_change(image, within=wait, since=moved)
    time.sleep(0.5)  # let the last frame of the drag land before the picture is kept
    view.screenshot(path=str(artifacts / "view_after.png"))
    return {"slider": label, "readout": readout, "drag_s": released - pressed,
            "slider_to_new_pixels_s": latency, "pixels_changed": fraction}


# A continuous drag at a real mouse's rate, dispatched from the page (playwright's own
# mouse.move is too slow a call to keep that rate): mousedown on the handle's touch
# area, mousemove and mouseup on the document, where noUiSlider listens. A
# MutationObserver notes each new picture (the image widget sets a new blob URL per frame).
_DRAG_JS = """async ([box, seconds, rate, from, to]) => {
  const img = box.closest('.labkit-live-view').querySelector('img.labkit-live-image');
  const handle = box.querySelector('.noUi-touch-area') || box.querySelector('.noUi-handle');
  const track = box.querySelector('.noUi-base') || box.querySelector('.noUi-target');
  const t = track.getBoundingClientRect(), h = handle.getBoundingClientRect();
  const y = h.top + h.height / 2;
  const frames = [];
  const observer = new MutationObserver(() => frames.push(performance.now()));
  observer.observe(img, {attributes: true, attributeFilter: ['src']});
  const at = f => t.left + f * t.width;
  const fire = (target, type, x) => target.dispatchEvent(new MouseEvent(type,
      {bubbles: true, cancelable: true, clientX: x, clientY: y, buttons: 1, view: window}));
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  fire(handle, 'mousedown', h.left + h.width / 2);
  const start = performance.now();
  let moves = 0;
  while (performance.now() - start < seconds * 1000) {
    const f = (performance.now() - start) / (seconds * 1000);
    fire(document.documentElement, 'mousemove', at(from + (to - from) * f));
    moves++;
    // the next move on the clock, not a period after this one: a busy page that runs
    // late catches up instead of dispatching fewer moves than a mouse would
    await sleep(Math.max(0, start + moves * 1000 / rate - performance.now()));
  }
  fire(document.documentElement, 'mousemove', at(to));
  fire(document.documentElement, 'mouseup', at(to));
  const released = performance.now();
  // wait until no new picture for 1.5 s (at most 15 s)
  while (performance.now() - released < 15000) {
    const last = frames.length ? frames[frames.length - 1] : released;
    if (performance.now() - Math.max(last, released) > 1500) break;
    await sleep(100);
  }
  observer.disconnect();
  const during = frames.filter(x => x >= start && x <= released).length;
  const after = frames.filter(x => x > released);
  return {drag_s: (released - start) / 1000, moves, frames_during: during,
          frames_after: after.length,
          last_frame_after_release_s:
            after.length ? (after[after.length - 1] - released) / 1000 : null,
          readout: box.querySelector('.widget-readout').innerText};
}"""


def drag_frame_rate(view: Any, slider: str | None, *, seconds: float = 2.0,
                    rate: float = 30.0, from_fraction: float = 0.1,
                    to_fraction: float = 0.9) -> dict[str, Any]:
    """Drag a slider of `view` continuously for `seconds` at `rate` moves a second.

    Returns ``drag_s``, ``moves``, ``frames_during`` (new pictures while the mouse was
    down), ``frames_per_s``, ``frames_after`` and ``last_frame_after_release_s`` (when
    the picture settled) and the slider's ``readout``.
    """
    box = view.locator(".widget-slider").filter(
        has=_slider_label(view.page, slider, ".widget-label")).first
    box.scroll_into_view_if_needed()
    handle = box.element_handle()
    result = view.page.evaluate(_DRAG_JS, [handle, seconds, rate, from_fraction, to_fraction])
    result["frames_per_s"] = result["frames_during"] / max(result["drag_s"], 1e-9)
    return result
