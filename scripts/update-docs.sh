#!/usr/bin/env bash
# Regenerates the figure README.md shows, from `hydroservo reproduce`.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
./build/release/hydroservo reproduce --out "$out" >/dev/null
cp "$out/step_response.png" docs/step_response.png
cp "$out/bode_identification.png" docs/bode_identification.png
echo "updated docs/step_response.png and docs/bode_identification.png"
