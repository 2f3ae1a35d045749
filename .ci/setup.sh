# Sourced by .ci/course and .ci/test: sets up everything labkit needs on a Debian-like
# machine. System libraries (Mesa's OSMesa and EGL; Chromium for the browser tests) come
# from apt-get when they are missing and we are root (or have sudo); Python packages go
# into ./.venv. Safe to run again: it only installs what is missing.

labkit_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$labkit_root"

labkit_apt() {  # labkit_apt PACKAGE... : install Debian packages if missing
    local missing=()
    for package in "$@"; do
        dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" \
            || missing+=("$package")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    local sudo=""
    if [ "$(id -u)" -ne 0 ]; then
        if command -v sudo >/dev/null && sudo -n true 2>/dev/null; then sudo="sudo"; else
            echo "labkit: please install these Debian packages first: ${missing[*]}" >&2
            echo "        sudo apt-get install ${missing[*]}" >&2
            return 1
        fi
    fi
    if ! command -v apt-get >/dev/null; then
        echo "labkit: no apt-get here; install the equivalents of: ${missing[*]}" >&2
        echo "        (or use conda: conda env create -f environment.yml)" >&2
        return 1
    fi
    echo "labkit: installing ${missing[*]} with apt-get"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
        "${missing[@]}" >/dev/null
}

labkit_setup() {  # labkit_setup [--with-browser]
    local system=(libosmesa6 libegl1 libgl1-mesa-dri)
    # playwright's own node needs libatomic (Chromium itself comes from Debian)
    [ "${1:-}" = "--with-browser" ] && system+=(chromium libatomic1)
    local python=${PYTHON:-python3}
    # Debian and Ubuntu ship python3 without venv (and a minimal server without python3):
    # Debian's python3-venv brings ensurepip. A Python of one's own (PYTHON=...) must
    # have venv already.
    if [ -z "${PYTHON:-}" ] && [ ! -x .venv/bin/python ] \
            && ! python3 -c "import ensurepip, venv" 2>/dev/null; then
        system+=(python3 python3-venv)
    fi
    labkit_apt "${system[@]}" || return 1
    if ! "$python" -c "import sys; sys.exit(sys.version_info < (3, 10))" 2>/dev/null; then
        echo "labkit: needs Python >= 3.10; $python is $("$python" --version 2>&1)" >&2
        echo "        (set PYTHON=/path/to/python3.10-or-later)" >&2
        return 1
    fi
    if [ ! -x .venv/bin/python ]; then
        echo "labkit: creating .venv with $($python --version)"
        "$python" -m venv .venv || return 1
    fi
    echo "labkit: installing labkit and its dependencies into .venv"
    .venv/bin/python -m pip install -q --upgrade pip || return 1
    .venv/bin/python -m pip install -q -e ".[dev]" || return 1
    # rfc3987-syntax comes with jupyter-events only for one optional jsonschema format
    # check, and builds a parser grammar when imported: 2-8 s in every process that
    # imports nbformat (each Jupyter server, nbmake, labkit assign and grade). Nothing
    # here checks that format, and jsonschema does without it.
    .venv/bin/python -m pip uninstall -q -y rfc3987-syntax 2>/dev/null || true
}
