#!/usr/bin/env bash
# Builds the manual (mkdocs.yml, docs/) into SITE (default build/site) with `mkdocs build --strict`,
# copies in the part of Debian's MathJax 2.7 the pages use (the TeX input, the CommonHTML output and
# its TeX web fonts), so the site loads nothing from outside, and checks every link of the site.
set -euo pipefail
cd "$(dirname "$0")/.."
site=$(realpath -m "${1:-build/site}")
mathjax=/usr/share/javascript/mathjax
command -v mkdocs >/dev/null || { echo "docs.sh: mkdocs is not installed (scripts/setup.sh installs it)" >&2; exit 1; }
[ -f "$mathjax/MathJax.js" ] || { echo "docs.sh: $mathjax/MathJax.js missing (Debian's libjs-mathjax)" >&2; exit 1; }

mkdocs build --strict --quiet -d "$site"
rm -rf "$site/mathjax"
mkdir -p "$site/mathjax/config" "$site/mathjax/jax/output" "$site/mathjax/fonts/HTML-CSS/TeX"
cp "$mathjax/MathJax.js" "$site/mathjax/"
cp "$mathjax/config/TeX-AMS_CHTML.js" "$site/mathjax/config/"
cp -r "$mathjax/extensions" "$site/mathjax/"
cp -r "$mathjax/jax/input" "$mathjax/jax/element" "$site/mathjax/jax/"
cp -r "$mathjax/jax/output/CommonHTML" "$site/mathjax/jax/output/"
cp -r "$mathjax/fonts/HTML-CSS/TeX/woff" "$site/mathjax/fonts/HTML-CSS/TeX/"
/usr/bin/python3 scripts/check_site_links.py "$site"
echo "docs.sh: the manual is in $site/index.html"
