#!/usr/bin/env bash
# Regenerates README.md's speed tables: runs each command below (each prints Markdown) and puts
# their output, in this order, between the markers <!-- speed:begin --> and <!-- speed:end -->.
# A bench program with a table of its own adds its command to the list. Run it on a quiet machine
# after a change meant to move the speed, and review the diff.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=./build/release
commands=(
  "$bin/hydroservo_bench_baseline --repeat 101 --markdown"
  "$bin/hydroservo bench examples/press_single_rod.toml --repeat 51 --markdown"
)
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for c in "${commands[@]}"; do
  echo "running: $c" >&2
  $c >>"$out"
  echo >>"$out"
done
grep -q '^<!-- speed:begin -->$' README.md && grep -q '^<!-- speed:end -->$' README.md || {
  echo "README.md lacks the <!-- speed:begin --> and <!-- speed:end --> lines" >&2
  exit 1
}
# Keep the README up to the begin marker, the new tables, then from the end marker on.
/usr/bin/python3 - "$out" <<'PY'
import sys
tables = open(sys.argv[1]).read().rstrip("\n") + "\n"
text = open("README.md").read()
head, rest = text.split("<!-- speed:begin -->\n", 1)
_, tail = rest.split("<!-- speed:end -->\n", 1)
open("README.md", "w").write(head + "<!-- speed:begin -->\n" + tables + "<!-- speed:end -->\n" + tail)
PY
echo "updated README.md's speed section"
git --no-pager diff --stat -- README.md
