#!/usr/bin/env bash
# The manual builds with `mkdocs build --strict`, and its pages hold no broken relative link or
# #anchor and load nothing from outside (scripts/docs.sh runs scripts/check_site_links.py).
# Without mkdocs the test is skipped (exit 77), except under CI=true, where it fails.
# Usage: docs_site_test.sh SOURCE_DIR SITE_DIR
set -euo pipefail
source=$1
site=$2
if ! command -v mkdocs >/dev/null; then
  if [ "${CI:-}" = true ]; then
    echo "FAILED: mkdocs is not installed under CI (scripts/setup.sh installs it)"
    exit 1
  fi
  echo "docs_site: SKIPPED: mkdocs is not installed (scripts/setup.sh installs it)"
  exit 77
fi
"$source/scripts/docs.sh" "$site"
# The checker itself must find a broken anchor and an outside script: a page with both fails it.
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
printf '<a href="#nowhere">x</a><script src="https://cdn.example/x.js"></script>' >"$probe/index.html"
if /usr/bin/python3 "$source/scripts/check_site_links.py" "$probe" >"$probe/out.txt"; then
  echo "FAILED: check_site_links.py passed a page with a broken anchor and an outside script"
  exit 1
fi
grep -q 'no anchor #nowhere' "$probe/out.txt" && grep -q 'leaves the site' "$probe/out.txt" || {
  echo "FAILED: check_site_links.py did not name both faults:"; cat "$probe/out.txt"; exit 1; }
echo "docs_site: the manual builds strict and its links hold"
