"""What the course website costs CI: building it, and opening every page in Chromium.

One build of the site by ``docs/build.py`` into a temporary folder, as ``bash .ci/site``
and ``tests/docs/test_site.py`` do it; its rows come from the build's own log: executing the
six student copies, rendering the gallery, ``sphinx-build``, and the whole. Then
``tests/docs/test_site.py`` on that site (``LABKIT_SITE``): the browser's share. The whole
build is measured against executing the lectures in the same build. A row times CI's
other run of the same copies, under nbmake (``labkit assign``, then ``pytest --nbmake``
over the six copies, as ``.ci/test`` does after pytest), against the site's executing:
what each costs CI. The targets come from CI's budget: the whole run must stay under 20 minutes
and took about 14 before the site, so the build may take 4 minutes and build and
browser checks together 6. The site's size has a target too: 50 MB, small enough for
any static host. One run each (a build is minutes); skipped in ``--quick``. On a
machine shared with other work the wall times follow the load, so a row also gives the
CPU time of every process the build and the checks ran (kernels and Chromium included),
which the load does not change.

Run ``python benchmarks/bench_site.py``.
"""

from __future__ import annotations

import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, print_rows

__all__ = ["rows"]

REPO = Path(__file__).resolve().parents[1]
BUILD_TARGET_S, CI_TARGET_S, SIZE_TARGET_MB = 240.0, 360.0, 50.0
_EXECUTED = re.compile(r"^site: executed (\S+) in (\d+(?:\.\d+)?) s$", re.MULTILINE)
_GALLERY = re.compile(r"^site: rendered the gallery's (\d+) figures in (\d+(?:\.\d+)?) s$",
                      re.MULTILINE)
_SPHINX = re.compile(r"^site: sphinx-build took (\d+(?:\.\d+)?) s$", re.MULTILINE)
_WROTE = re.compile(r"^site: wrote .*: (\d+) files, (\d+(?:\.\d+)?) MB, in "
                    r"(\d+(?:\.\d+)?) s;", re.MULTILINE)
_PASSED = re.compile(r"^(\d+) passed", re.MULTILINE)


def _found(pattern: re.Pattern[str], text: str, what: str) -> re.Match[str]:
    match = pattern.search(text)
    if match is None:
        tail = "\n".join(text.strip().splitlines()[-8:])
        raise RuntimeError(f"docs/build.py printed no {what} line; its last lines:\n{tail}")
    return match


def rows(quick: bool = False) -> list[Row]:
    """The build's rows, the browser checks' row, the two together and the size."""
    if quick:
        return []
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory(prefix="labkit-bench-site-") as folder:
        site = Path(folder) / "site"
        start = time.perf_counter()
        done = subprocess.run([sys.executable, str(REPO / "docs" / "build.py"), str(site)],
                              cwd=REPO, capture_output=True, text=True, timeout=1800)
        build_wall = time.perf_counter() - start
        log = done.stdout + done.stderr
        if done.returncode != 0:
            tail = "\n".join(log.strip().splitlines()[-8:])
            raise RuntimeError(f"docs/build.py failed ({done.returncode}):\n{tail}")
        executed = [float(seconds) for _, seconds in _EXECUTED.findall(log)]
        figures, gallery = _found(_GALLERY, log, "gallery").groups()
        sphinx = float(_found(_SPHINX, log, "sphinx-build").group(1))
        files, megabytes, whole = _found(_WROTE, log, "'wrote'").groups()

        start = time.perf_counter()
        checked = subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
             str(REPO / "tests" / "docs" / "test_site.py")], cwd=REPO, capture_output=True,
            text=True, timeout=1800, env=dict(os.environ, LABKIT_SITE=str(site)))
        browser_wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)  # the build's and checks'

        start = time.perf_counter()
        course = Path(folder) / "course"
        subprocess.run([sys.executable, "-m", "labkit", "assign", "--quiet",
                        str(REPO / "notebooks"), str(course)], cwd=REPO, check=True,
                       capture_output=True, timeout=600)
        nbmake = subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbmake",
             "--nbmake-timeout=300", *map(str, sorted(course.glob("*/student")))],
            cwd=REPO, capture_output=True, text=True, timeout=1800)
        nbmake_wall = time.perf_counter() - start
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    passed = _PASSED.search(checked.stdout)
    verdict = (f"{passed.group(1)} passed" if checked.returncode == 0 and passed
               else f"FAILED (exit {checked.returncode})")
    lectures = sum(executed)
    nbmade = _PASSED.search(nbmake.stdout)
    nbmake_verdict = (f"{nbmade.group(1)} passed" if nbmake.returncode == 0 and nbmade
                      else f"FAILED (exit {nbmake.returncode})")
    return [
        Row(f"site: executing the {len(executed)} student copies (nbclient)", lectures),
        Row(f"site: rendering the gallery's {figures} figures", float(gallery)),
        Row("site: sphinx-build (pages, API, search index)", sphinx),
        Row("site: docs/build.py, whole, 1 run", float(whole), target=BUILD_TARGET_S,
            baseline=lectures, baseline_name="executing"),
        Row(f"site: tests/docs/test_site.py on the built site ({verdict}), 1 run", browser_wall),
        Row("site: CI's cost, build + browser checks", build_wall + browser_wall,
            target=CI_TARGET_S),
        Row("site: their CPU time, every process (user + sys)", cpu),
        Row(f"student copies: assign + nbmake ({nbmake_verdict}), CI's run of them",
            nbmake_wall, baseline=lectures, baseline_name="site's executing"),
        Row(f"site: size ({files} files)", float(megabytes), unit=" MB",
            target=SIZE_TARGET_MB),
    ]


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="the course website")
