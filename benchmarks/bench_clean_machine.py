"""What proving the project on a clean machine costs: ``.ci/clean-machine``, phase by phase.

The check runs in CI beside ``.ci/test`` (see ``.ci/run``), so its whole time must stay
under the test suite's (about 14 minutes) to add nothing to CI's 20-minute budget; the
target here is 10 minutes, the margin being for a busier CI machine. Each phase is a row
as the script prints it (the first minbase tarball, each root's installs, its tests);
the baseline measured in the same run is the fixed cost of one clean machine: unpacking
the minbase tarball into a fresh root, before anything is installed. Needs root; the
load average is the last row (the phases download from the registries and compete for
the CPU with whatever else runs). Skipped in ``--quick``.

Run ``sudo python benchmarks/bench_clean_machine.py [course] [gradescope] [hub]``.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, print_rows

__all__ = ["parse_times", "rows"]

REPO = Path(__file__).resolve().parents[1]
TARGET_S = 600.0
_TIME = re.compile(r"^  (?P<phase>.+): (?P<seconds>\d+) s$")


def parse_times(output: str) -> list[tuple[str, float]]:
    """``(phase, seconds)`` from the times block ``.ci/clean-machine`` prints last.

    Examples
    --------
    >>> parse_times("x\\nclean-machine: times (load 1)\\n  course: 61 s\\n  all: 70 s\\n")
    [('course', 61.0), ('all', 70.0)]
    """
    block = output.rpartition("clean-machine: times")[2]
    return [(m["phase"], float(m["seconds"])) for line in block.splitlines()
            if (m := _TIME.match(line))]


def _unpack_seconds(tarball: Path) -> float:
    """Seconds to unpack the minbase root as ``.ci/clean-machine`` does (``tar -x``)."""
    with tempfile.TemporaryDirectory(dir=tarball.parent) as root:
        start = time.perf_counter()
        subprocess.run(["tar", "-C", root, "-xf", str(tarball)], check=True)
        return time.perf_counter() - start


def rows(quick: bool = False, checks: tuple[str, ...] = ()) -> list[Row]:
    if quick:
        return []
    if os.geteuid() != 0:
        raise RuntimeError("the clean-machine check needs root (mmdebstrap, chroot, mounts)")
    done = subprocess.run(["bash", str(REPO / ".ci" / "clean-machine"), *checks],
                          capture_output=True, text=True, cwd=REPO)
    if done.returncode != 0:
        tail = (done.stderr or done.stdout).strip().splitlines()[-5:]
        raise RuntimeError(f".ci/clean-machine failed: {' | '.join(tail)}")
    tarball = REPO / "build" / "clean-machine" / "bookworm-minbase.tar"
    baseline = _unpack_seconds(tarball)
    out = []
    for phase, seconds in parse_times(done.stdout):
        total = phase == "all"
        out.append(Row(f"clean machine: {phase}", seconds,
                       target=TARGET_S if total else None, baseline=baseline,
                       baseline_name="unpack the minbase root"))
    out.append(Row("load average (1 min) at the end", os.getloadavg()[0], unit=""))
    return out


if __name__ == "__main__":
    names = tuple(a for a in sys.argv[1:] if not a.startswith("--"))
    print_rows(rows(quick="--quick" in sys.argv, checks=names),
               title="the project installed from nothing (.ci/clean-machine)")
