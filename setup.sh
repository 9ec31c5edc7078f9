#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install what is missing, build (Release), run the reference impact
# (M_w = 3.4914 kg, v0 = 10 m/s, from the shipped bed) and print its summary. Output in ./reference-impact.
set -eu
cd "$(dirname "$0")"
scripts/install-deps.sh
scripts/build.sh
./build/impact --out reference-impact "$@"
