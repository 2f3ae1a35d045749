#!/usr/bin/env bash
# Every install step of labkit's JupyterHub single-user image, as root: the Containerfile
# runs it on a docker-stacks image, and .ci/clean-machine runs it in a bare Debian root.
#
# 1. Debian/Ubuntu packages: Mesa's OSMesa and EGL (and Python with venv, where no Python
#    is given: a bare server).
# 2. labkit from LABKIT_SOURCE (default: this checkout), with JupyterLab and
#    jupyterhub-singleuser, into LABKIT_HUB_PYTHON's environment (docker-stacks: its
#    conda Python); without one, into a venv at /opt/labkit/venv.
# 3. The student copies of notebooks/ (labkit assign) into /opt/labkit/course; the
#    grader's bundle, which holds the hidden tests, never enters the image.
# 4. The start hook labkit-course into /usr/local/bin/before-notebook.d, where
#    docker-stacks' start script runs it: it copies the course into ~/labkit.
# 5. labkit doctor: the image renders.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source=$(cd "${LABKIT_SOURCE:-$here/../..}" && pwd)
prefix=/opt/labkit
if [ "$(id -u)" -ne 0 ]; then
    echo "install.sh: run it as root (it installs system packages into the image)" >&2
    exit 1
fi
source "$source/.ci/setup.sh"  # labkit_apt

python=${LABKIT_HUB_PYTHON:-}
system=(libosmesa6 libegl1 libgl1-mesa-dri)
[ -n "$python" ] || system+=(python3 python3-venv)
labkit_apt "${system[@]}"
if [ -z "$python" ]; then
    [ -x "$prefix/venv/bin/python" ] || python3 -m venv "$prefix/venv"
    python=$prefix/venv/bin/python
fi
echo "install.sh: labkit, JupyterLab and jupyterhub-singleuser into $("$python" -c \
    'import sys; print(sys.prefix)') ($("$python" --version))"
"$python" -m pip install --quiet --disable-pip-version-check "$source" "jupyterlab>=4" \
    "jupyterhub>=4"
"$python" -m pip uninstall --quiet --yes rfc3987-syntax 2>/dev/null || true  # see setup.sh

scratch=$(mktemp -d)
"$python" -m labkit.cli assign --quiet "$source/notebooks" "$scratch"
rm -rf "$prefix/course"
mkdir -p "$prefix/course"
cp "$scratch"/*/student/*.ipynb "$prefix/course/"  # one bundle per lab: OUT/<lab>/student
rm -rf "$scratch"
chmod -R a+rX "$prefix/course"

mkdir -p /usr/local/bin/before-notebook.d
install -m 0755 "$here/labkit-course" /usr/local/bin/before-notebook.d/labkit-course
install -m 0755 "$here/labkit-course" /usr/local/bin/labkit-course

(cd / && "$python" -m labkit.cli doctor)
echo "install.sh: the course ($(ls "$prefix/course" | wc -l) notebooks) is in $prefix/course"
