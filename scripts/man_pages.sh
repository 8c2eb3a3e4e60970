#!/usr/bin/env bash
# man_pages.sh HYDROSERVO OUT_DIR VERSION: hydroservo.1 and one hydroservo-SUB.1 per subcommand
# that `hydroservo --help` lists, from their --help. help2man reads a program's --help and names the page after the
# program's file: a wrapper named hydroservo-SUB per subcommand, as git's pages are named.
set -euo pipefail
bin=$(realpath "$1") out=$2 version=$3
mkdir -p "$out"
wrappers=$(mktemp -d)
trap 'rm -rf "$wrappers"' EXIT
help2man --no-info --no-discard-stderr --version-string="$version" \
  --name="electro-hydraulic servo systems, from the valve to the microcontroller" \
  --output="$out/hydroservo.1" "$bin"
subcommands=$("$bin" --help | sed -n '/^Subcommands:/,$p' | sed -n 's/^  \([a-z0-9]*\) .*/\1/p')
[ -n "$subcommands" ] || { echo "man_pages.sh: $bin --help lists no subcommand" >&2; exit 1; }
for sub in $subcommands; do
  printf '#!/bin/sh\nexec "%s" %s "$@"\n' "$bin" "$sub" >"$wrappers/hydroservo-$sub"
  chmod +x "$wrappers/hydroservo-$sub"
  help2man --no-info --no-discard-stderr --version-string="$version" \
    --name="$("$bin" "$sub" --help | head -1)" --output="$out/hydroservo-$sub.1" \
    "$wrappers/hydroservo-$sub"
done
