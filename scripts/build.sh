#!/usr/bin/env bash
# Configures and builds in Release into ./build (extra arguments go to cmake).
set -eu
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)"
