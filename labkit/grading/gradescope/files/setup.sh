#!/usr/bin/env bash
# Gradescope runs this once, as root, in /autograder/source, when it builds the image.
# 1. Debian/Ubuntu packages: Mesa's OSMesa (VTK renders headless with it) and Python.
# 2. setup_python.py: a virtual environment at $AUTOGRADER_ROOT/venv holding the labkit
#    wheel that came in this zip, with its dependencies from PyPI.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ "${LABKIT_SKIP_APT:-}" != 1 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        libosmesa6 libegl1 libgl1-mesa-dri python3 python3-venv python3-pip
fi
exec "${LABKIT_SETUP_PYTHON:-python3}" "$here/setup_python.py"
