#!/usr/bin/env bash
# Installs what hydroservo needs, builds it (Release: the CLI and the Python module) and runs the
# paper's closed loop on the built-in default scenario. Extra arguments go to `hydroservo simulate`.
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD"  # cache hits across clones in other folders
export CCACHE_NOHASHDIR=1      # ... for the -g (Debug, sanitizer) builds too
./scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
# The Python module too: `import hydroservo` with build/release/python on PYTHONPATH then works.
cmake --build build/release --target hydroservo _core
./build/release/hydroservo simulate "$@"
