#!/usr/bin/env bash
# The default test suite (CI runs exactly this): installs what is missing, builds, runs ctest without the opt-in
# labels (long, paraview, fuzz, sanitize, tsan, root, slurm, liggghts). Extra arguments go to ctest, e.g.
# ./run-tests.sh -L long for the long checks.
set -eu
cd "$(dirname "$0")"
scripts/install-deps.sh
scripts/build.sh
cd build
if [ $# -eq 0 ]; then
  ctest --output-on-failure -j2 -LE "long|paraview|fuzz|sanitize|tsan|root|slurm|liggghts"
else
  ctest --output-on-failure "$@"
fi
