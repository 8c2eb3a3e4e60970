#!/usr/bin/env bash
# Builds hydroservo_<version>_amd64.deb in build/package: the CLI, the Python module (for Debian's
# /usr/bin/python3), the examples, the firmware sources, the man pages and the manual (built
# first by scripts/docs.sh where it exists). Prints the .deb's path.
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
./scripts/setup.sh >&2
[ -x scripts/docs.sh ] && ./scripts/docs.sh >&2
# Prefix /usr and Debian's own package folder for Python: an apt package's places, not /usr/local.
cmake -S . -B build/package -G Ninja -DCMAKE_BUILD_TYPE=Release -DHYDROSERVO_WERROR=ON \
  -DHYDROSERVO_BUILD_TESTS=OFF -DHYDROSERVO_BUILD_BENCH=OFF -DHYDROSERVO_MAN=ON \
  -DCMAKE_INSTALL_PREFIX=/usr -DHYDROSERVO_PYTHON_INSTALL_DIR=lib/python3/dist-packages >&2
cmake --build build/package >&2
(cd build/package && cpack -G DEB >&2)
ls "$PWD"/build/package/hydroservo_*_amd64.deb
