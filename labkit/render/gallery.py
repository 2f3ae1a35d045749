"""The gallery: every lecture's key figures, rendered headless to PNG.

A lecture registers a figure with the :func:`figure` decorator in a module of its
package under :mod:`labkit.render` (``labkit/render/<lecture>/``); the function returns
the image as an ``(H, W, 3|4)`` uint8 array. ``labkit gallery OUTDIR`` renders them all.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from PIL.ImageFont import FreeTypeFont

__all__ = ["Figure", "caption_font", "figure", "figures", "labelled_row", "render_gallery",
           "side_by_side", "stack_rows"]


@dataclass(frozen=True)
class Figure:
    """One gallery figure: its PNG's name, its lecture, the function that draws it."""

    filename: str
    lecture: str
    make: Callable[[], np.ndarray]
    description: str = ""


_REGISTRY: dict[str, Figure] = {}


def figure(filename: str, *, lecture: str, description: str = ""
           ) -> Callable[[Callable[[], np.ndarray]], Callable[[], np.ndarray]]:
    """Register a gallery figure: ``@figure("envmap_sphere.png", lecture="01")``."""
    if not filename.endswith(".png"):
        raise ValueError(f"filename must end in .png; got {filename!r}")

    def register(make: Callable[[], np.ndarray]) -> Callable[[], np.ndarray]:
        existing = _REGISTRY.get(filename)
        if existing is not None and existing.make.__qualname__ != make.__qualname__:
            raise ValueError(f"two gallery figures are named {filename!r}")
        _REGISTRY[filename] = Figure(filename, lecture, make, description)
        return make

    return register


def figures() -> dict[str, Figure]:
    """Return all registered figures, by lecture and file name.

    Every module of the lecture packages under ``labkit.render`` is imported first.
    """
    from labkit.render.catalog import lecture_modules

    lecture_modules()  # importing them registers their figures
    return dict(sorted(_REGISTRY.items(), key=lambda item: (item[1].lecture, item[0])))


def _check_image(name: str, image: np.ndarray) -> np.ndarray:
    image = np.asarray(image)
    if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] not in (3, 4):
        raise ValueError(f"gallery figure {name} must be an (H, W, 3|4) uint8 array; got "
                         f"{image.dtype} of shape {image.shape}")
    if int(image[..., :3].max()) == int(image[..., :3].min()):
        raise ValueError(f"gallery figure {name} is blank (every pixel is "
                         f"{image[0, 0, :3].tolist()})")
    return image


def render_gallery(outdir: str | Path, *, only: list[str] | None = None,
                   log: Callable[[str], None] | None = print) -> list[Path]:
    """Render figures (all, or those whose file name or lecture is in `only`) to PNG."""
    from PIL import Image

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    chosen = [f for f in figures().values()
              if only is None or f.filename in only or f.lecture in only]
    if only is not None and not chosen:
        known = ", ".join(figures())
        raise ValueError(f"only must name figures or lectures; none of {only} is known. "
                         f"Figures: {known}")
    written = []
    for fig in chosen:
        start = time.perf_counter()
        image = _check_image(fig.filename, fig.make())
        path = out / fig.filename
        Image.fromarray(image).save(path)
        written.append(path)
        if log is not None:
            log(f"  {fig.filename:40s} {image.shape[1]}×{image.shape[0]}  "
                f"{time.perf_counter() - start:5.2f} s")
    return written


@lru_cache(maxsize=4)
def caption_font(size: int) -> FreeTypeFont:
    """Return DejaVu Sans at `size` pixels for captions.

    Pillow's built-in bitmap font has no Greek (an α comes out as a box); matplotlib, a
    dependency, ships this one.
    """
    from matplotlib import font_manager
    from PIL import ImageFont

    return ImageFont.truetype(font_manager.findfont("DejaVu Sans"), size=size)


def side_by_side(panels: Sequence[NDArray[np.uint8]], captions: Sequence[str], *,
                 gap: int = 8, font_size: int = 14) -> NDArray[np.uint8]:
    """``(H, W, 3)`` uint8 panels in a row on white, each under its caption.

    Shorter panels are padded below; a caption wider than its panel widens the column
    and the panel is centred in it. :func:`labkit.widgets.show` lays out its pictures
    with this, and side-by-side gallery figures too.

    Examples
    --------
    >>> side_by_side([np.zeros((4, 40, 3), np.uint8)] * 2, ["a", "b"], gap=2).shape
    (26, 82, 3)
    """
    from PIL import Image, ImageDraw

    if len(panels) != len(captions):
        raise ValueError(f"captions must have one entry per panel ({len(panels)}); got "
                         f"{len(captions)}")
    tallest = max(p.shape[0] for p in panels)
    top = font_size + 8 if any(captions) else 0
    font: Any = caption_font(font_size) if top else None
    widths = []
    for panel, caption in zip(panels, captions, strict=True):
        text = int(np.ceil(font.getlength(caption))) + 8 if font is not None and caption else 0
        widths.append(max(panel.shape[1], text))
    canvas = Image.new("RGB", (sum(widths) + gap * (len(panels) - 1), tallest + top),
                       (255, 255, 255))
    draw = ImageDraw.Draw(canvas)
    x = 0
    for panel, caption, width in zip(panels, captions, widths, strict=True):
        canvas.paste(Image.fromarray(np.ascontiguousarray(panel[..., :3])),
                     (x + (width - panel.shape[1]) // 2, top))
        if caption:
            draw.text((x + 4, 3), caption, fill="black", font=font)
        x += width + gap
    return np.asarray(canvas)


def labelled_row(images: Sequence[np.ndarray], labels: Sequence[str], *, gap: int = 6,
                 font_size: int = 14) -> np.ndarray:
    """Images ``(H, W, 3)`` uint8 of one height side by side, a caption above each."""
    from PIL import Image, ImageDraw

    height = max(im.shape[0] for im in images)
    width = sum(im.shape[1] for im in images) + gap * (len(images) - 1)
    top = font_size + 10
    canvas = Image.new("RGB", (width, height + top), "white")
    draw = ImageDraw.Draw(canvas)
    x = 0
    for image, label in zip(images, labels, strict=True):
        canvas.paste(Image.fromarray(np.ascontiguousarray(image[..., :3])), (x, top))
        draw.text((x + 4, 3), label, fill="black", font=caption_font(font_size))
        x += image.shape[1] + gap
    return np.asarray(canvas)


def stack_rows(rows: Sequence[np.ndarray], gap: int = 6) -> np.ndarray:
    """Stack rows of pictures ``(H, W, 3)`` uint8, padded white to the widest."""
    width = max(r.shape[1] for r in rows)
    padded = [np.pad(r, ((0, gap), (0, width - r.shape[1]), (0, 0)), constant_values=255)
              for r in rows]
    return np.concatenate(padded)[:-gap]
