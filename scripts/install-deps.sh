#!/usr/bin/env bash
# Installs the Debian packages the build needs, if any is missing (Debian 12). Needs root or sudo.
set -eu
pkgs="cmake g++ make libeigen3-dev libboost-program-options-dev libfmt-dev doctest-dev gnuplot-nox python3"
# the Python readers (analysis/python) and their tests
pkgs="$pkgs python3-numpy python3-pandas python3-matplotlib python3-pytest"
missing=""
for p in $pkgs; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
[ -z "$missing" ] && exit 0
echo "installing:$missing"
sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing >/dev/null
