#!/usr/bin/env bash
# The manual's generated pages (docs/reference/keys.md, cli.md, python.md) equal what their
# generators print from this build: a kind's new key, a changed --help or docstring fails here.
# Usage: docs_reference_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
fresh=$(mktemp -d)
trap 'rm -rf "$fresh"' EXIT
"$source/scripts/update-reference.sh" "$build" "$fresh" >/dev/null
status=0
for page in keys.md cli.md python.md; do
  if ! diff -u "$source/docs/reference/$page" "$fresh/$page"; then
    echo "FAILED: docs/reference/$page differs from what its generator prints now"
    status=1
  fi
done
if [ "$status" != 0 ]; then
  echo "refresh the pages with: ./scripts/update-reference.sh $build (then review and commit docs/reference)"
else
  echo "docs_reference: keys.md, cli.md and python.md are current"
fi
exit "$status"
