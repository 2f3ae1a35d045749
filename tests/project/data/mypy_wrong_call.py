"""Two calls of labkit for the type checker to judge: one right, one deliberately wrong.

tests/project/test_mypy.py runs mypy on this file: the right call must pass and the wrong
one must be reported, which shows that the check CI runs over labkit/ can fail. Nothing
here runs (pytest's doctest collection imports the module; the calls are in a function).
"""

from labkit.render.plotter import make_plotter


def _never_run() -> None:
    make_plotter((320, 240), lighting="three lights")
    make_plotter((320, 240), lighting="sunset")  # not one of the course's lightings
