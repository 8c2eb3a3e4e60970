#!/usr/bin/env bash
# hydroservo reproduce's report as a person sees it: rendered by headless Chromium, every figure
# present, laid out with a size and drawn with paths.
#   report_browser_test.sh HYDROSERVO
set -u
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" reproduce --out "$work/rep" >"$work/out" 2>&1 || { cat "$work/out"; echo "report: 0 passed, 1 failed"; exit 1; }
figures=$(ls "$work"/rep/*.svg | wc -l)
timeout 120 chromium --headless --no-sandbox --disable-gpu --dump-dom "file://$work/rep/report.html" \
  >"$work/dom.html" 2>/dev/null
passed=0
failed=0
rendered=$(grep -o '<figure class="plot"[^>]*>' "$work/dom.html")
count=$(printf '%s\n' "$rendered" | grep -c 'data-rendered-width')
if [ "$count" -eq "$figures" ] && [ "$figures" -ge 9 ]; then passed=$((passed + 1)); else
  failed=$((failed + 1)); echo "FAILED: $count of $figures figures rendered"; fi
empty=$(printf '%s\n' "$rendered" | grep -c -E 'data-rendered-width="0"|data-rendered-height="0"|data-paths="0"')
if [ "$empty" -eq 0 ]; then passed=$((passed + 1)); else
  failed=$((failed + 1)); echo "FAILED: $empty figures rendered empty"; fi
for png in "$work"/rep/*.png; do
  if [ "$(stat -c %s "$png")" -gt 5000 ]; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAILED: $png is nearly empty"; fi
done
echo "report: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
