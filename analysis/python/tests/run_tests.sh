#!/usr/bin/env bash
# Runs the dpmimpact tests (pytest, quiet, no cache written into the tree) in a temporary folder of their own
# (tests/work_folder.sh: removed when they pass, kept and printed otherwise), with the first Python 3 that has numpy,
# pandas, matplotlib and pytest: $DPM_PYTHON when set, else python3 on PATH, else /usr/bin/python3 (where Debian's
# python3-numpy, python3-pandas, python3-matplotlib and python3-pytest install, when PATH's python3 is another).
# Usage: run_tests.sh [PYTEST_ARGS...]   (DPM_BUILD: the folder of the impact program; the ctest sets it)
set -u
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../../../tests/work_folder.sh"
for py in ${DPM_PYTHON:-} python3 /usr/bin/python3; do
    if "$py" -c "import numpy, pandas, matplotlib, pytest" 2>/dev/null; then
        export PYTHONPATH="$here/..${PYTHONPATH:+:$PYTHONPATH}" PYTHONDONTWRITEBYTECODE=1
        make_work_folder python-readers
        "$py" -m pytest -q -p no:cacheprovider --basetemp "$work/pytest" "$here" "$@"
        exit $?
    fi
done
echo "FAIL: no python3 with numpy, pandas, matplotlib and pytest (scripts/install-deps.sh installs them)"
exit 1
