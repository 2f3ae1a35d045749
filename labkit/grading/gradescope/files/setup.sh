#!/usr/bin/env bash
# Gradescope runs this once, as root, in /autograder/source, when it builds the image
# (written for Gradescope's Ubuntu 22.04 base image; the same package names serve Debian 12).
# 1. Debian/Ubuntu packages: Mesa's OSMesa (VTK renders headless with it) and Python with
#    venv; the Python of the lock's "# python: X.Y" line when the system has a package for
#    it (Ubuntu 22.04's python3 is 3.10, and the pinned numpy may need 3.11, which its
#    universe has), else the system's python3.
# 2. setup_python.py: a virtual environment at $AUTOGRADER_ROOT/venv holding the labkit
#    wheel that came in this zip, with its dependencies at the lock's versions.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
python=${LABKIT_SETUP_PYTHON:-}
if [ "${LABKIT_SKIP_APT:-}" != 1 ]; then
    packages=(libosmesa6 libegl1 libgl1-mesa-dri python3 python3-venv)
    apt-get update -qq
    locked=$(sed -n 's/^# python: \([0-9][0-9.]*\)$/\1/p' "$here/requirements.lock" 2>/dev/null \
             | head -n 1)
    if [ -z "$python" ] && [ -n "$locked" ] \
            && apt-cache show "python$locked-venv" >/dev/null 2>&1; then
        packages+=("python$locked" "python$locked-venv")
        python=python$locked
    fi
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        "${packages[@]}" >/dev/null
fi
exec "${python:-python3}" "$here/setup_python.py"
