#!/usr/bin/env bash
# README's layout: no folder of src/ includes one above it in the order below (src/mcu sits
# below src/control and includes nothing of the project's but firmware/). Tests beside the code
# may include what they test against.
set -euo pipefail
src=${1:?usage: layering_test.sh SRC_DIR}
rank() {
  case $1 in
    linear) echo 0 ;; model) echo 1 ;; sensors) echo 2 ;; mcu) echo 3 ;; control) echo 4 ;;
    simulation) echo 5 ;; identification) echo 6 ;; io) echo 7 ;; study | report) echo 8 ;;
    cli) echo 9 ;; *) echo -1 ;;
  esac
}
failed=0
for dir in "$src"/*/; do
  folder=$(basename "$dir")
  own=$(rank "$folder")
  if [ "$own" -lt 0 ]; then
    echo "FAILED: src/$folder is not in the layout's order (README, Layout; tests/layering_test.sh)"
    failed=1
    continue
  fi
  for file in "$dir"*.h "$dir"*.cc; do
    [ -e "$file" ] || continue
    while IFS= read -r included; do
      other=$(rank "$included")
      if [ "$other" -gt "$own" ] || { [ "$folder" = mcu ] && [ "$included" != mcu ] && [ "$other" -ge 0 ]; }; then
        echo "FAILED: ${file#"$src"/} includes $included/, a folder above $folder/"
        failed=1
      fi
    done < <(sed -n 's|^#include "\([a-z_]*\)/.*|\1|p' "$file")
  done
done
# Fits need no simulator: identification/ takes records as data (io/ turns a run's signals into one).
for file in "$src"/identification/*.h "$src"/identification/*.cc; do
  if grep -q '^#include "simulation/' "$file"; then
    echo "FAILED: ${file#"$src"/} includes simulation/: identification takes records, not runs"
    failed=1
  fi
done
[ "$failed" -eq 0 ] && echo "layering: every include goes down the layout's order"
exit "$failed"
