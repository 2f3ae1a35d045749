#!/usr/bin/env bash
# After install.sh, in .ci/clean-machine's bare root (no container can be built there):
# start as JupyterHub would, as the notebook user jovyan, and run the student copies of
# the lectures named (default: all) top to bottom under nbmake in ~/labkit.
#   bash deploy/jupyterhub/check-image.sh [00_getting_started ...]
set -euo pipefail
python=${LABKIT_HUB_PYTHON:-/opt/labkit/venv/bin/python}
bin=$(dirname "$python")
id jovyan >/dev/null 2>&1 || useradd --create-home --uid 1000 --gid 100 --shell /bin/bash jovyan
"$python" -m pip install --quiet --disable-pip-version-check nbmake  # the check's, not the image's
as_student() {
    setpriv --reuid=1000 --regid=100 --init-groups env -i HOME=/home/jovyan \
        PATH="$bin:/usr/bin:/bin" LANG=C.UTF-8 "$@"
}
"$bin/jupyterhub-singleuser" --version >/dev/null
# the image holds the student copies only: no hidden test, no grader's bundle
if grep -rlE "BEGIN HIDDEN TESTS|BEGIN SOLUTION" /opt/labkit/course || [ -e /opt/labkit/course/manifest.json ]; then
    echo "check-image: /opt/labkit holds what only the grader may see (above)" >&2
    exit 1
fi
as_student /usr/local/bin/before-notebook.d/labkit-course
lectures=("$@")
[ ${#lectures[@]} -gt 0 ] || mapfile -t lectures < <(cd /opt/labkit/course && ls *.ipynb | sed 's/\.ipynb$//')
first=/home/jovyan/labkit/${lectures[0]}.ipynb
# the student's work survives a restart
as_student "$python" -c "import sys, json; p = sys.argv[1]; nb = json.load(open(p))
nb['metadata']['student_was_here'] = True; json.dump(nb, open(p, 'w'))" "$first"
as_student /usr/local/bin/before-notebook.d/labkit-course
grep -q student_was_here "$first" || { echo "check-image: the restart overwrote $first" >&2; exit 1; }
# a notebook's owner is the student
[ "$(stat -c %u "$first")" = 1000 ] || { echo "check-image: $first is not jovyan's" >&2; exit 1; }
copies=()
for lecture in "${lectures[@]}"; do copies+=("/home/jovyan/labkit/$lecture.ipynb"); done
cd /home/jovyan/labkit
as_student "$python" -m pytest -q -p no:cacheprovider --nbmake --nbmake-timeout=300 "${copies[@]}"
