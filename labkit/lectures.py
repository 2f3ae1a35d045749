"""The course's lectures, listed once: the package, the tests and the benchmarks read this.

Each lecture has a math package ``labkit.<name>``, a render package
``labkit.render.<name>``, exercises in ``labkit/grading/exercises/<name>.py`` and a master
notebook ``notebooks/<notebook>.ipynb``. ``basics`` (the getting-started notebook) has
a math module and a render package but is not a lecture of the slides.

Examples
--------
>>> LECTURES[0]
'envmap'
>>> NOTEBOOKS["fractals"]
'05_fractals'
"""

from __future__ import annotations

__all__ = ["LECTURES", "NOTEBOOKS", "TOPICS"]

#: The lectures' package names, in the course's order.
LECTURES = ("envmap", "bumpmap", "blending", "imaging", "fractals")

#: Each lecture's master notebook (and ``basics``'), without ``.ipynb``.
NOTEBOOKS = {"basics": "00_getting_started", "envmap": "01_environment_maps",
             "bumpmap": "02_bump_maps", "blending": "03_compositing_blending",
             "imaging": "04_imaging", "fractals": "05_fractals"}

#: Every topic with its own math and render package: the getting-started one and the
#: lectures.
TOPICS = ("basics", *LECTURES)
