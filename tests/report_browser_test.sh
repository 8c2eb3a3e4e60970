#!/usr/bin/env bash
# hydroservo reproduce's report as a person sees it: rendered by headless Chromium, every figure
# present, laid out with a size and drawn with paths; in each plot every legend entry drawn in the
# style of its curve, fully on the page, no two entries alike; stacked plots equally wide.
#   report_browser_test.sh HYDROSERVO
set -u
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The folder of ctest's reproduce fixture (copied: the check writes beside the report), or a run.
if [ -n "${HYDROSERVO_REPRODUCTION_DIR:-}" ]; then
  cp -r "$HYDROSERVO_REPRODUCTION_DIR" "$work/rep"
else
  "$bin" reproduce --out "$work/rep" >"$work/out" 2>&1 || { cat "$work/out"; echo "report: 0 passed, 1 failed"; exit 1; }
fi
figures=$(ls "$work"/rep/*.svg | wc -l)

# The checks run in the page, after the report's own script: a copy of the report with this one
# added, whose findings Chromium leaves in the DOM it dumps.
cat >"$work/check.js" <<'JS'
<script>
(() => {
  const lines = [];
  const style = (g) => {
    const path = g.querySelector('path[stroke]');
    if (path) return 'line ' + path.getAttribute('stroke') + ' ' + (path.getAttribute('stroke-dasharray') || 'solid');
    const use = g.querySelector('use');
    if (use) return 'points ' + use.getAttribute('xlink:href') + ' ' + use.getAttribute('color');
    return 'none';
  };
  document.querySelectorAll('figure.plot').forEach((figure, n) => {
    const svg = figure.querySelector('svg');
    const page = svg.getBoundingClientRect();
    const problems = [];
    // Each id once for its curve and, when the plot has a legend, once more for its entry.
    const groups = new Map();
    svg.querySelectorAll('g[id^="gnuplot_plot_"]').forEach((g) => {
      if (!groups.has(g.id)) groups.set(g.id, []);
      groups.get(g.id).push(g);
    });
    const panels = new Map();  // the letter after the number names the stacked plot
    let entries = 0, curves = 0;
    for (const [id, gs] of groups) {
      const panel = id.replace(/^gnuplot_plot_\d+/, '');
      if (!panels.has(panel)) panels.set(panel, { curves: 0, entries: [] });
      const p = panels.get(panel);
      p.curves++;
      curves++;
      if (gs.length < 2) continue;
      const title = gs[0].querySelector('title').textContent;
      const entry = gs[1];
      const text = entry.querySelector('text');
      entries++;
      p.entries.push(style(entry));
      if (!text || text.textContent !== title)
        problems.push(`entry "${text ? text.textContent : ''}" is not its curve's "${title}"`);
      if (style(entry) !== style(gs[0]))
        problems.push(`entry "${title}" drawn as ${style(entry)}, its curve as ${style(gs[0])}`);
      const box = text ? text.getBoundingClientRect() : null;
      if (!box || box.width === 0 || box.left < page.left - 0.5 || box.right > page.right + 0.5 ||
          box.top < page.top - 0.5 || box.bottom > page.bottom + 0.5)
        problems.push(`entry "${title}" is cut off by the figure's edge`);
    }
    for (const [panel, p] of panels) {
      if (p.entries.length > 0 && p.entries.length !== p.curves)
        problems.push(`plot ${panel}: ${p.entries.length} legend entries for ${p.curves} curves`);
      if (new Set(p.entries).size !== p.entries.length)
        problems.push(`plot ${panel}: two legend entries drawn alike: ${p.entries.join('; ')}`);
    }
    // Plot frames: closed rectangles from the left margin (legend boxes sit at the right); stacked
    // ones must line up.
    const width = svg.viewBox.baseVal.width;
    const frames = new Set();
    svg.querySelectorAll('path').forEach((path) => {
      const m = (path.getAttribute('d') || '').trim().match(
          /^M([\d.]+),([\d.]+) L([\d.]+),([\d.]+) L([\d.]+),([\d.]+) L([\d.]+),([\d.]+) L([\d.]+),([\d.]+) Z$/);
      if (!m) return;
      const xs = [m[1], m[3], m[5], m[7]].map(Number);
      const left = Math.min(...xs), right = Math.max(...xs);
      if (left < 0.25 * width && right - left > 0.25 * width) frames.add(left.toFixed(0) + '-' + right.toFixed(0));
    });
    if (frames.size !== 1) problems.push(`stacked plots differ in width: ${[...frames].join(', ')}`);
    lines.push(`figure ${n}: ${panels.size} plot(s), ${curves} curve(s), ${entries} entries: ` +
               (problems.length ? 'PROBLEM ' + problems.join(' | ') : 'ok'));
  });
  const pre = document.createElement('pre');
  pre.id = 'legend-check';
  pre.textContent = lines.join('\n');
  document.body.appendChild(pre);
})();
</script>
JS
awk -v js="$work/check.js" '/<\/body>/ { while ((getline line < js) > 0) print line } { print }' \
  "$work/rep/report.html" >"$work/rep/checked.html"
timeout 120 chromium --headless --no-sandbox --disable-gpu --dump-dom "file://$work/rep/checked.html" \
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
checked=$(sed -n '/<pre id="legend-check">/,/<\/pre>/p' "$work/dom.html" | grep -c '^.*figure [0-9]')
if [ "$checked" -eq "$figures" ]; then passed=$((passed + 1)); else
  failed=$((failed + 1)); echo "FAILED: the legend check saw $checked of $figures figures"; fi
while IFS= read -r line; do
  case "$line" in
    *PROBLEM*) failed=$((failed + 1)); echo "FAILED: $line" ;;
    *figure*) passed=$((passed + 1)) ;;
  esac
done < <(sed -n '/<pre id="legend-check">/,/<\/pre>/p' "$work/dom.html")
for png in "$work"/rep/*.png; do
  if [ "$(stat -c %s "$png")" -gt 5000 ]; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAILED: $png is nearly empty"; fi
done
echo "report: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
