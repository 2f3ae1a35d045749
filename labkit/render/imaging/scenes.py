"""Lecture 4's scenes: image operators as fragment passes, ping-pong, accumulated renders.

The accumulation scene's multirendering effects average real renders in floating point.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from labkit import imaging
from labkit.render.controls import Control, Dropdown, Slider
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene
from labkit.render.textures import texture

__all__ = ["AccumulationScene", "ImageOperatorScene", "PingPongScene"]


def _image_size(image: np.ndarray, size: Any) -> tuple[int, int]:
    """Return the size of a scene drawn texel for texel: its image's, or an error."""
    shape = (image.shape[1], image.shape[0])
    if size is not None and tuple(size) != shape:
        raise ValueError(f"size must be the image's (width, height) {shape}; got {size!r}")
    return shape


class ImageOperatorScene(Scene):
    """An image on a full-screen quad, one texel a fragment, through one GLSL operator.

    Parameters: ``operator`` ("original", "enhance", "sobel", "pseudo-colour"),
    ``gain`` (the enhancer's 10, or the Sobel output scale), ``sobel_weights``
    ("standard" 1-2-1 or the lecture's "lecture" 1-3-1) and ``spacing`` (d, in texels).
    The window is the image's size; construct with the image: ``ImageOperatorScene(img)``.
    """

    preview_scale = 2  # a preview of every other texel, each exact (frame_texels)
    lighting = None
    background = "black"

    def __init__(self, image: Any = None, **params: Any) -> None:
        self.image = imaging.as_image("image", imaging.synthetic_terrain(256)
                                      if image is None else image)
        super().__init__(size=_image_size(self.image, params.pop("size", None)), **params)

    def controls(self) -> list[Control]:
        """Offer the operator, its gain, the Sobel weights and the texel spacing d."""
        return [
            Dropdown("operator", ("original", "enhance", "sobel", "pseudo-colour"), "enhance",
                     description="operator"),
            Slider("gain", 0.0, 20.0, 10.0, step=0.25, description="gain"),
            Dropdown("sobel_weights", ("standard", "lecture"), "standard",
                     description="Sobel weights"),
            Slider("spacing", 1, 4, 1, step=1, description="d (texels)"),
        ]

    def open(self) -> Any:
        """Make the texture pass, whose own plotter brings the quad, camera and float texture."""
        # the quad, its camera and its float texture come from TexturePass's own plotter
        from labkit.render.imaging.gpu import TexturePass

        if self.plotter is None:
            self.gpu = TexturePass(self.size[0], self.size[1], "imaging_operators.frag",
                                   {"image": self.image}, constants={"op": 0})
            self.plotter = self.gpu.plotter
        return self.plotter

    def update(self, *, operator: str, gain: float, sobel_weights: str, spacing: float,
               **_: Any) -> None:
        """Pick the operator (a constant, one program each) and set its uniforms."""
        from labkit.render.imaging.gpu import OPERATORS

        self.gpu.set_constants(op=OPERATORS[operator])
        self.gpu.set_uniforms(gain=float(gain), centre=imaging.SOBEL_WEIGHTS[sobel_weights],
                              spacing=float(spacing))

    def drawn_size(self, size: tuple[int, int]) -> None:
        """Frame the quad one texel a pixel for the viewport drawn next."""
        self.gpu.frame_viewport(size)

    def close(self) -> None:
        """Close the texture pass's window."""
        if self.plotter is not None:
            self.gpu.close()
            self.plotter = None


class PingPongScene(Scene):
    """Show the render-to-texture demo: each pass averages every texel's 4 neighbours.

    Each pass reads the float texture the previous pass wrote. ``iterations`` is the
    slider.
    """

    preview_scale = 1  # passes() goes on from the ping-pong texture instead
    lighting = None
    background = "black"

    def __init__(self, image: Any = None, **params: Any) -> None:
        if image is None:
            rng = np.random.default_rng(3)
            image = (rng.random((192, 192)) > 0.985).astype(float)
            image[90:102, 40:152] = 1.0
        self.image = imaging.as_image("image", image)
        super().__init__(size=_image_size(self.image, params.pop("size", None)), **params)

    def controls(self) -> list[Control]:
        """Offer the number of passes."""
        return [Slider("iterations", 0, 200, 10, step=1, description="iterations")]

    def open(self) -> Any:
        """Make the ping-pong, whose window lends its OpenGL context; return that plotter."""
        from labkit.render.imaging.gpu import PingPong

        if self.plotter is None:
            self.pingpong = PingPong(self.image)
            self.plotter = self.pingpong.plotter
        return self.plotter

    def render(self, **changes: Any) -> np.ndarray:
        """Run the passes from the start and show the float result stretched to 8 bits."""
        self.set(**changes)
        self.open()
        self.pingpong.run(int(self.params["iterations"]))
        return self._picture()

    def _picture(self) -> np.ndarray:
        # the float result stretched to the window's 8 bits, so spreading stays visible
        values = self.pingpong.result()
        top = max(float(values.max()), 1e-6)
        # 255 · clip(values / top, 0, 1), rounded, in place (a first pass has little time)
        np.divide(values, top, out=values)
        np.clip(values, 0, 1, out=values)
        np.rint(np.multiply(values, 255, out=values), out=values)
        frame = np.empty((*values.shape, 3), np.uint8)
        frame[...] = values[..., None]
        return frame

    def passes(self, **changes: Any) -> Iterator[np.ndarray | None]:
        """Draw the passes a few at a time; the last frame is :meth:`render`'s exactly.

        Go on from the texture on screen when the slider moved up (start over when it
        moved down), showing the texture as it spreads.
        """
        self.set(**changes)
        self.open()
        target = int(self.params["iterations"])
        pingpong = self.pingpong
        if target == 0 or pingpong.iterations > target or pingpong._last < 0:
            pingpong.run(0)
        step, since = 1, -np.inf  # the first step's texture is shown at once
        while pingpong.iterations < target:
            start = time.perf_counter()
            pingpong.advance(min(step, target - pingpong.iterations))
            pingpong.finish()  # OpenGL draws when asked to finish: time the passes themselves
            took = time.perf_counter() - start
            step = int(np.clip(step * self.step_s / max(took, 1e-4), 1, 64))
            if pingpong.iterations < target and time.perf_counter() - since >= self.show_every_s:
                since = time.perf_counter()
                yield self._picture()
            else:
                yield None
        yield self._picture()

    def result(self) -> np.ndarray:
        """Return the exact float32 texture after the last render."""
        return self.pingpong.result()

    def close(self) -> None:
        """Free the ping-pong's textures and close its window."""
        if self.plotter is not None:
            self.pingpong.close()
            self.plotter = None


class AccumulationScene(Scene):
    """Multirendering: average several real renders in floating point.

    ``effect`` picks what moves between the renders:

    * ``"antialias"`` — the projection by a sub-pixel jitter (``vtkCamera.SetWindowCenter``);
    * ``"depth of field"`` — the eye over a disk of radius ``aperture``, with the window
      shifted so the plane at ``focus`` maps to the same pixels every time;
    * ``"motion blur"`` — the red ball along its path during the ``shutter`` time.

    ``samples`` renders are averaged with :func:`labkit.imaging.accumulate`.
    """

    size = (400, 300)
    eye = (0.0, 1.4, 6.0)  # the camera at rest, looking at `target`
    target = (0.0, 0.0, 0.0)
    view_angle = 40.0
    background = (0.93, 0.95, 1.0)

    def controls(self) -> list[Control]:
        """Offer the effect, the number of renders and each effect's setting."""
        return [
            Dropdown("effect", ("antialias", "depth of field", "motion blur"), "antialias",
                     description="effect"),
            Slider("samples", 1, 32, 8, step=1, description="samples"),
            Slider("aperture", 0.0, 0.6, 0.25, step=0.01, description="aperture"),
            Slider("focus", 3.0, 12.0, 6.0, step=0.1, description="focus distance"),
            Slider("shutter", 0.0, 1.0, 0.5, step=0.05, description="shutter"),
        ]

    def build(self, plotter: Any) -> None:
        """Add the checkered ground, four boxes, the ball (and a coarser one), the camera."""
        import pyvista as pv

        # The ground: one quad, x in [-10, 10], z in [-12, 4], with a checker of unit
        # squares as a 20 × 16 texture read texel by texel. Its pixels are those of a
        # 20 × 16 grid of cells coloured by scalars, whose 640 triangles (most of them
        # far off screen) llvmpipe would set up every frame.
        ground = pv.Plane(center=(0, -0.5, -4), direction=(0, 1, 0), i_size=16, j_size=20)
        # the plane's texture coordinates: s = (4 − z) / 16, t = (10 − x) / 20
        rows, cols = np.mgrid[0:20, 0:16]
        checker = (np.floor(10 - rows - 0.5) + np.floor(4 - cols - 0.5)) % 2
        squares = np.array([[0x3b, 0x4a, 0x6b], [0xe8, 0xe2, 0xd0]], np.uint8)
        plotter.add_mesh(ground, texture=texture(squares[checker.astype(int)], origin="lower"),
                         ambient=0.3)
        for i, z in enumerate((0.0, -3.0, -6.0, -9.0)):
            plotter.add_mesh(pv.Cube(center=(-1.6 + 1.1 * i, 0.1, z), x_length=0.9,
                                     y_length=1.2, z_length=0.9),
                             color=("#e0a030", "#50a060", "#4070c0", "#a050a0")[i],
                             ambient=0.2)
        # the ball, and a coarser one for previews (at 1/3 of the resolution it is 13
        # pixels across; llvmpipe sets up each of the fine one's 3040 triangles)
        self.ball, self._preview_ball = (
            plotter.add_mesh(pv.Sphere(radius=0.4, theta_resolution=n, phi_resolution=n),
                             color="#d03020", smooth_shading=True, specular=0.5, ambient=0.2)
            for n in (40, 16))
        self._preview_ball.VisibilityOff()
        place_camera(plotter, self.eye, self.target, view_angle=self.view_angle,
                     clipping=(0.5, 40.0))

    def _ball_at(self, t: float) -> None:
        self.ball.position = (-1.2 + 2.4 * t, 0.6, 1.0)

    def _preview(self, k: int) -> np.ndarray:
        """Draw the unmoved scene at 1/k of the resolution, the coarser ball in place."""
        self._preview_ball.position = self.ball.position
        self.ball.VisibilityOff()
        self._preview_ball.VisibilityOn()
        try:
            return self.draw(scale=k)
        finally:
            self._preview_ball.VisibilityOff()
            self.ball.VisibilityOn()

    def _pose(self, offset: tuple[float, float] = (0.0, 0.0), eye: tuple[float, float] =
              (0.0, 0.0), focus: float = 6.0) -> None:
        rest, target = np.array(self.eye), np.array(self.target)
        forward = (target - rest) / np.linalg.norm(target - rest)
        right = np.cross(forward, (0.0, 1.0, 0.0))
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        shift = eye[0] * right + eye[1] * up
        place_camera(self.plotter, rest + shift, rest + shift + focus * forward, up,
                     view_angle=self.view_angle, clipping=(0.5, 40.0))
        # the plane at distance `focus` spans ±focus·tan(θ/2) vertically: moving the eye by
        # `shift` moves it by −shift in view, which this window offset undoes
        half_h = focus * np.tan(np.radians(self.view_angle) / 2)
        aspect = self.size[0] / self.size[1]
        width, height = self.size
        self.plotter.renderer.GetActiveCamera().SetWindowCenter(
            2.0 * offset[0] / width - eye[0] / (half_h * aspect),
            2.0 * offset[1] / height - eye[1] / half_h)

    def frames(self, **changes: Any) -> list[np.ndarray]:
        """Return the renders that :meth:`render` averages, each ``(H, W, 3)`` uint8."""
        self.set(**changes)
        self.open()
        p = self.params
        frames = self._frames(p["effect"], int(p["samples"]), float(p["aperture"]),
                              float(p["focus"]), float(p["shutter"]))
        self._pose()
        self._ball_at(0.5)
        return frames

    def _frames(self, effect: str, samples: int, aperture: float, focus: float,
                shutter: float) -> list[np.ndarray]:
        return list(self._each_frame(effect, samples, aperture, focus, shutter))

    def _each_frame(self, effect: str, samples: int, aperture: float, focus: float,
                    shutter: float) -> Iterator[np.ndarray]:
        from labkit.render.plotter import grab

        if effect == "antialias":
            self._ball_at(0.5)
            for dx, dy in imaging.jitter_offsets(samples):
                self._pose(offset=(dx, dy))
                yield grab(self.plotter)
        elif effect == "depth of field":
            self._ball_at(0.5)
            offsets = imaging.jitter_offsets(samples, seed=1)
            # the stratified square samples, mapped onto the lens disk (concentric-ish)
            radius = np.sqrt(np.clip(np.hypot(*offsets.T) / np.sqrt(0.5), 0, 1))
            angle = np.arctan2(offsets[:, 1], offsets[:, 0])
            for r, a in zip(radius, angle, strict=True):
                lens = (aperture * r * np.cos(a), aperture * r * np.sin(a)) if samples > 1 \
                    else (0.0, 0.0)
                self._pose(eye=lens, focus=focus)
                yield grab(self.plotter)
        else:
            self._pose()
            times = np.linspace(0.5 - shutter / 2, 0.5 + shutter / 2, samples) \
                if samples > 1 else [0.5]
            for t in times:
                self._ball_at(float(t))
                yield grab(self.plotter)

    def render(self, **changes: Any) -> np.ndarray:
        """Average the effect's renders in floating point and round once to 8 bits."""
        return np.rint(255 * imaging.accumulate(self.frames(**changes))).astype(np.uint8)

    def passes(self, **changes: Any) -> Iterator[np.ndarray | None]:
        """Draw a preview, then one render at a time; the last frame is :meth:`render`'s.

        The preview's resolution follows :meth:`preview_factor`; the running mean is shown
        as it settles, and the last frame averages the same renders the same way.
        """
        first = self.plotter is not None
        self.set(**changes)
        self.open()
        if first:  # the unmoved scene at a fraction of the resolution first
            k, start = self.preview_factor(), time.perf_counter()
            preview = self._preview(k)
            self._last_preview = (k, time.perf_counter() - start)
            yield preview
        p = self.params
        samples = int(p["samples"])
        frames: list[np.ndarray] = []
        total = np.zeros((self.size[1], self.size[0], 3))
        since = time.perf_counter()
        try:
            begun = time.perf_counter()
            for frame in self._each_frame(p["effect"], samples, float(p["aperture"]),
                                          float(p["focus"]), float(p["shutter"])):
                # one render's time: what the next preview's fraction follows
                self._exact_s, begun = time.perf_counter() - begun, time.perf_counter()
                frames.append(frame)
                total += frame
                if len(frames) < samples and (
                        len(frames) == 1 or time.perf_counter() - since >= self.show_every_s):
                    since = time.perf_counter()
                    yield np.rint(total / len(frames)).astype(np.uint8)
                else:
                    yield None
        finally:
            self._pose()
            self._ball_at(0.5)
        yield np.rint(255 * imaging.accumulate(frames)).astype(np.uint8)

