"""Lecture 4: the fragment shader as an image operator, GPGPU and accumulation, timed.

* Sobel on a 1024² image as a GLSL pass (texture already on the GPU, 8-bit read-back
  included; and again with the upload), against labkit's numpy and scikit-image, measured
  turn about in the same run; the speed ratios are rows of their own.
* The operator view at 512²: first frame and the median update (a slider move).
* GPGPU addition of two 512×512 float32 matrices with exact float read-back, one value a
  texel against four (RGBA packing), and numpy's ``A + B``.
* One ping-pong pass at 512², and one accumulated frame (8 renders) of the effects view.

Run ``python benchmarks/bench_imaging.py [--quick]``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, median_time, paired_medians, print_rows

__all__ = ["rows"]

UPDATE_TARGET = 0.040          # a slider move of a 512² view, as in the other lectures
FIRST_FRAME_TARGET = 1.0


def rows(quick: bool = False) -> list[Row]:
    """The rows of lecture 4's benchmark (``quick``: fewer repeats)."""
    import skimage.data
    import skimage.filters
    import skimage.transform

    from labkit import imaging
    from labkit.render.imaging import AccumulationScene, ImageOperatorScene
    from labkit.render.imaging.gpu import OPERATORS, MatrixAdder, PingPong, TexturePass

    repeat = 3 if quick else 9
    out: list[Row] = []

    big = skimage.transform.resize(skimage.data.camera() / 255.0, (1024, 1024), order=1)
    with TexturePass(1024, 1024, "imaging_operators.frag", {"image": big},
                     constants={"op": OPERATORS["sobel"]},
                     uniforms=dict(gain=0.25, centre=2.0, spacing=1.0)) as gpu:
        def upload_and_run() -> None:
            gpu.set_texture("image", big)
            gpu.run()

        glsl, glsl_upload, ours, theirs = paired_medians(
            [gpu.run, upload_and_run, lambda: imaging.sobel(big),
             lambda: skimage.filters.sobel(big)], repeat, warmup=1)
    out += [
        Row("Sobel 1024², GLSL pass + 8-bit read-back", glsl, baseline=ours,
            baseline_name="numpy"),
        Row("Sobel 1024², GLSL with texture upload", glsl_upload, baseline=theirs,
            baseline_name="skimage"),
        Row("Sobel 1024², labkit numpy", ours),
        Row("Sobel 1024², scikit-image", theirs),
        Row("speed ratio numpy / GLSL (>1: GLSL faster)", ours / glsl, unit="×"),
        Row("speed ratio scikit-image / GLSL", theirs / glsl, unit="×"),
        Row("speed ratio scikit-image / GLSL incl. upload", theirs / glsl_upload, unit="×"),
    ]

    camera = skimage.data.camera() / 255.0
    start = time.perf_counter()
    with ImageOperatorScene(camera) as scene:
        scene.render()
        first = time.perf_counter() - start
        gains = iter(np.tile(np.linspace(1.0, 15.0, 7), 100))
        update = median_time(lambda: scene.render(gain=float(next(gains))), repeat=repeat * 2)
    out += [Row("operator view 512²: first frame", first, target=FIRST_FRAME_TARGET),
            Row("operator view 512²: update (gain slider)", update, target=UPDATE_TARGET)]

    rng = np.random.default_rng(0)
    A = rng.standard_normal((512, 512)).astype(np.float32)
    B = rng.standard_normal((512, 512)).astype(np.float32)
    with MatrixAdder(A.shape) as plain, MatrixAdder(A.shape, packed=True) as packed:
        assert np.array_equal(plain.add(A, B), A + B) and np.array_equal(packed.add(A, B), A + B)
        t_plain, t_packed, t_numpy = paired_medians(
            [lambda: plain.add(A, B), lambda: packed.add(A, B), lambda: A + B], repeat,
            warmup=1)
    out += [
        Row("GPGPU add 512² float32, one value a texel (exact)", t_plain, baseline=t_numpy,
            baseline_name="numpy A+B"),
        Row("GPGPU add 512² float32, RGBA-packed (exact)", t_packed, baseline=t_plain,
            baseline_name="unpacked"),
        Row("RGBA packing speed-up (unpacked / packed)", t_plain / t_packed, unit="×",
            target=2.0, at_most=False),
    ]

    with PingPong(camera) as pingpong:
        pingpong.run(1)
        ten = median_time(lambda: pingpong.run(10), repeat=repeat)
    out.append(Row("ping-pong pass 512² (median of 10-pass runs / 10)", ten / 10))

    with AccumulationScene(samples=8) as scene:
        scene.render()
        accumulated = median_time(scene.render, repeat=max(3, repeat // 3))
    out.append(Row("accumulated frame 400×300, 8 renders (antialias)", accumulated))
    return out


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="Lecture 4: imaging applications")
