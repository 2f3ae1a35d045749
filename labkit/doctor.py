"""``labkit doctor``: which OpenGL VTK will use here, and proof that it renders.

Exit status 0 when a test image rendered; 1 with the fix when rendering is impossible.
The test render runs in a child process, so even a driver that crashes VTK outright is
reported as a diagnosis rather than a segfault.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from collections.abc import Sequence

__all__ = ["main", "probe"]

_PROBE = r"""
import json, sys
import numpy as np
from labkit.render import make_plotter, grab
from labkit.render._backend import choose_backend
import pyvista as pv
plotter = make_plotter((64, 64), background="white")
plotter.add_mesh(pv.Plane(i_size=10, j_size=10, direction=(0, 0, 1)), color=(1.0, 0.0, 0.0),
                 lighting=False)
plotter.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]
image = grab(plotter)
window = plotter.ren_win
info = {"window_class": window.GetClassName(), "centre_pixel": image[32, 32].tolist(),
        "capabilities": window.ReportCapabilities()}
plotter.close()
if out := sys.argv[1:]:
    from PIL import Image
    Image.fromarray(image).save(out[0])
print("LABKIT-PROBE " + json.dumps(info))
"""


def _field(report: str, name: str) -> str:
    for line in report.splitlines():
        if line.strip().lower().startswith(name.lower()):
            return line.split(":", 1)[1].strip()
    return "unknown"


def probe(image_path: str | None = None, *, timeout: float = 120.0) -> dict:
    """Render a 64² red square in a child process; return what it reported.

    The dict has ``ok``, ``window_class``, ``vendor``, ``renderer``, ``version`` and
    on failure ``error``.
    """
    command = [sys.executable, "-c", _PROBE, *([image_path] if image_path else [])]
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout,
                              env=os.environ.copy())
    except subprocess.TimeoutExpired:
        return {"ok": False, "error": f"the test render did not finish in {timeout:.0f} s"}
    for line in done.stdout.splitlines():
        if line.startswith("LABKIT-PROBE "):
            info = json.loads(line.removeprefix("LABKIT-PROBE "))
            report = info.pop("capabilities")
            info.update(vendor=_field(report, "OpenGL vendor string"),
                        renderer=_field(report, "OpenGL renderer string"),
                        version=_field(report, "OpenGL version string"))
            info["ok"] = info["centre_pixel"][0] > 200 and info["centre_pixel"][1] < 60
            if not info["ok"]:
                info["error"] = (f"the test image is wrong: its centre is "
                                 f"{info['centre_pixel']}, expected red")
            return info
    last = (done.stderr.strip().splitlines() or ["(no output)"])[-1]
    if done.returncode < 0:
        last = f"the renderer crashed (signal {-done.returncode}); last words: {last}"
    return {"ok": False, "error": last}


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``labkit doctor``: list the GL libraries found, then render a test image.

    Returns 0 when the test image rendered as expected, 1 (after printing the fix) when
    no backend is usable or the test render failed.
    """
    parser = argparse.ArgumentParser(prog="labkit doctor", description=__doc__.splitlines()[0])
    parser.add_argument("--image", metavar="PNG", help="also save the test image here")
    args = parser.parse_args(argv)

    from labkit._errors import RenderError
    from labkit.render._backend import BACKENDS, available_backends, choose_backend

    found = available_backends()
    print("labkit doctor")
    print(f"  DISPLAY            {os.environ.get('DISPLAY') or '(not set)'}")
    print(f"  LABKIT_GL          {os.environ.get('LABKIT_GL') or '(not set: automatic)'}")
    for name, ok in found.items():
        libs = ", ".join(f"lib{lib}" for lib in BACKENDS[name].libraries)
        why = " — DISPLAY is not set" if name == "x" and not os.environ.get("DISPLAY") else ""
        print(f"  {name:18s} {'found' if ok else 'not found'} ({libs}{why})")
    try:
        backend = choose_backend()
    except RenderError as exc:
        print(f"\nCannot render: {exc}")
        return 1
    print(f"  window class       {backend.window_class}")
    info = probe(args.image)
    if not info["ok"]:
        print(f"\nThe test render failed: {info['error']}\nFix: {backend.fix}.")
        return 1
    print(f"  GL vendor          {info['vendor']}")
    print(f"  GL renderer        {info['renderer']}")
    print(f"  GL version         {info['version']}")
    print(f"  test image         64×64, centre pixel {info['centre_pixel']} (red): rendering "
          "works" + (f"; saved to {args.image}" if args.image else ""))
    return 0
