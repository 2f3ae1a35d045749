"""Lecture 3's gallery figures, and the pictures the notebook shows side by side."""

from __future__ import annotations

import numpy as np

from labkit.blending import FACTORS, FOG_MODES, blend
from labkit.render.gallery import caption_font, figure, labelled_row, stack_rows

__all__ = ["aa_comparison", "factor_grid", "translucency_comparison"]


def _grid_swatches(cell: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the source and destination swatches every grid cell blends.

    The source is an orange disc (α 0.7, transparent black outside), the destination a
    blue-to-yellow ramp, opaque on top and α 0.3 below.
    """
    v, u = np.mgrid[0:cell, 0:cell] / (cell - 1)
    dst = np.stack([u, 0.35 + 0.5 * u, 1 - u, np.where(v < 0.5, 1.0, 0.3)], -1)
    inside = (u - 0.5) ** 2 + (v - 0.5) ** 2 < 0.33 ** 2
    src = np.where(inside[..., None], [1.0, 0.45, 0.1, 0.7], 0.0)
    return src, dst


def factor_grid(cell: int = 40, gap: int = 4) -> np.ndarray:
    """Every ``blendFunc(source, destination)`` pair on one sheet: ``(H, W, 3)`` uint8.

    Rows are source factors, columns destination factors; each cell blends the same
    source swatch over the same destination (:func:`labkit.blending.blend`), and shows
    the RGB the frame buffer keeps.
    """
    from PIL import Image, ImageDraw

    src, dst = _grid_swatches(cell)
    n = len(FACTORS)
    margin = 190
    size = margin + n * (cell + gap)
    sheet = Image.new("RGB", (size, size), "white")
    draw = ImageDraw.Draw(sheet)
    font = caption_font(11)
    for r, sfactor in enumerate(FACTORS):
        for c, dfactor in enumerate(FACTORS):
            rgb = np.round(blend(src, dst, sfactor, dfactor)[..., :3] * 255).astype(np.uint8)
            step = cell + gap
            sheet.paste(Image.fromarray(rgb), (margin + c * step, margin + r * step))
        draw.text((4, margin + r * (cell + gap) + cell // 2 - 6), sfactor, fill="black", font=font)
    for c, dfactor in enumerate(FACTORS):
        label = Image.new("RGB", (margin - 8, cell), "white")
        ImageDraw.Draw(label).text((2, cell // 2 - 6), dfactor, fill="black", font=font)
        sheet.paste(label.rotate(90, expand=True), (margin + c * (cell + gap), 4))
    draw.text((4, 4), "rows: source factor", fill="black", font=font)
    draw.text((4, 20), "columns: destination", fill="black", font=font)
    return np.asarray(sheet)


def translucency_comparison(geometry: str = "cube", size: int = 256, **params: object
                            ) -> tuple[np.ndarray, dict[str, float]]:
    """Show every method of :class:`TranslucencyScene` beside the numpy ground truth.

    Below is a row of error images (``|render − truth|`` ×4). Returns the figure and each
    method's mean error in 8-bit levels.
    """
    from labkit.render.blending.translucency import METHODS, TranslucencyScene

    renders, errors, labels, mean = [], [], [], {}
    with TranslucencyScene(size=(size, size), geometry=geometry, **params) as scene:
        truth = scene.cpu_render()
        for method in METHODS:
            image = scene.render(method=method)
            diff = np.abs(image.astype(int) - truth).max(-1)
            mean[method] = float(diff.mean())
            renders.append(image)
            errors.append(np.repeat(np.clip(255 - 4 * diff, 0, 255).astype(np.uint8)[..., None],
                                    3, -1))
            labels.append(method)
    top = labelled_row([*renders, truth], [*labels, "numpy ground truth"])
    bottom = labelled_row(errors, [f"error: mean {mean[m]:.1f}/255" for m in labels])
    return stack_rows([top, bottom]), mean


def aa_comparison(zoom: int = 6) -> np.ndarray:
    """Show zoomed crops of the line and the triangle's edge for each antialiasing method.

    The last crop is the exact coverage.
    """
    from labkit.render.blending.antialias import AA_METHODS, AntialiasScene

    images = {}
    for method in AA_METHODS:
        with AntialiasScene(method) as scene:
            images[method] = scene.render()
            coverage = scene.coverage()
    images["numpy coverage"] = coverage
    crops = {"line": (slice(14, 46), slice(40, 72)), "edge": (slice(108, 140), slice(60, 92))}
    rows = []
    for name, where in crops.items():
        tiles = [np.kron(im[where], np.ones((zoom, zoom, 1), np.uint8)) for im in images.values()]
        rows.append(labelled_row(tiles, [f"{m} ({name})" for m in images]))
    return stack_rows(rows)


@figure("blend_factor_grid.png", lecture="03",
        description="every gl.blendFunc source × destination factor pair, in numpy")
def _factor_grid_figure() -> np.ndarray:
    return factor_grid()


@figure("blend_cubet_depth_on.png", lecture="03",
        description="cubet as in the lecture: draw order, depth test on, θ = (45, 45, 45)")
def _cubet_depth_on() -> np.ndarray:
    from labkit.render.blending.cubet import CubetScene

    with CubetScene() as scene:
        return scene.render()


@figure("blend_cubet_page.png", lecture="03",
        description="cubet's frame buffer beside what a white page shows of the canvas "
                    "(premultiplied alpha, the canvas α lowered by the blending)")
def _cubet_page() -> np.ndarray:
    from labkit.render.blending.cubet import CUBET_VIEWS, CubetScene

    with CubetScene(rotating=False) as scene:
        frames = [scene.render(view=view) for view in CUBET_VIEWS]
    return labelled_row(frames, ["frame buffer (what the views read back)",
                                 "as the page shows it (orange → 255, 255, 128)"])


@figure("blend_cubet_sorted.png", lecture="03",
        description="the same cube with depthMask(false) and faces sorted back to front")
def _cubet_sorted() -> np.ndarray:
    from labkit.render.blending.translucency import TranslucencyScene

    with TranslucencyScene(method="sorted", opaque_core=False, gray_background=True) as scene:
        return scene.render()


@figure("blend_peeling.png", lecture="03",
        description="depth test, read-only depth, sorting, depth peeling and VTK's OIT "
                    "beside the numpy ground truth, with error images")
def _peeling() -> np.ndarray:
    cube, _ = translucency_comparison("cube", size=200)
    quads, _ = translucency_comparison("two quads", size=200, blue_first=True)
    return stack_rows([labelled_row([cube], ["cubet's cube around an opaque core"], gap=0),
                   labelled_row([quads], ["two quads, α 0.5, blue (nearer) drawn first"],
                                gap=0)], gap=12)


@figure("blend_fog.png", lecture="03",
        description="a row of cubes without fog and with linear, exp and exp2 shader fog")
def _fog() -> np.ndarray:
    from labkit.render.blending.fog import FogScene

    with FogScene(size=(320, 320)) as scene:
        images = [scene.render(fog=False)] + [scene.render(fog=True, mode=m) for m in FOG_MODES]
    return labelled_row(images, ["no fog", *FOG_MODES])


@figure("blend_antialias.png", lecture="03",
        description="a thin line and a polygon edge: none, supersampling, MSAA, FXAA and "
                    "exact coverage, zoomed")
def _antialias() -> np.ndarray:
    return aa_comparison()
