#!/usr/bin/env bash
# Installs what the tests need, then builds and runs every test twice: a Release build with
# warnings as errors, and a Debug build under AddressSanitizer and UndefinedBehaviorSanitizer.
# Also checks the formatting against .clang-format, builds and tries the Debian package, and
# fuzzes the readers (scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD"  # cache hits across clones in other folders
export CCACHE_NOHASHDIR=1      # ... for the -g (Debug, sanitizer) builds too
./scripts/setup.sh

jobs=$(nproc)
# ctest starts the longest tests first when it knows their times (CTestCostData.txt): on a fresh
# clone it does not, and the sanitizer tree's CLI test, started last, ran alone for minutes.
# The times of the last run on this machine are kept beside ccache's.
costs="${XDG_CACHE_HOME:-$HOME/.cache}/hydroservo/ctest-costs"
restore_costs() {  # restore_costs TREE
  mkdir -p "$1/Testing/Temporary"
  [ -f "$costs/$(basename "$1").txt" ] && cp "$costs/$(basename "$1").txt" "$1/Testing/Temporary/CTestCostData.txt"
  return 0
}
save_costs() {  # save_costs TREE
  mkdir -p "$costs"
  cp "$1/Testing/Temporary/CTestCostData.txt" "$costs/$(basename "$1").txt" 2>/dev/null || true
}
echo "== format (clang-format, .clang-format)"
git ls-files '*.cc' '*.h' | xargs clang-format --dry-run --Werror

echo "== SDCC's pic16 port for the PIC18F458 tests (cached: scripts/build-sdcc-pic16.sh)"
sdcc_pic16=$(./scripts/build-sdcc-pic16.sh)

echo "== release build (-Wall -Wextra -Wpedantic -Werror)"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DHYDROSERVO_WERROR=ON \
  -DHYDROSERVO_SDCC_PIC16="$sdcc_pic16" >/dev/null
cmake --build build/release -j "$jobs"
echo "== release tests"
restore_costs build/release
ctest --test-dir build/release --output-on-failure -j "$jobs"
save_costs build/release
echo "== manual (mkdocs build --strict, MathJax local, links checked)"
./scripts/docs.sh build/release/site

echo "== package (scripts/package.sh: the .deb, unpacked and run by tests/package_test.sh)"
bash tests/package_test.sh "$(./scripts/package.sh)"

echo "== sanitizer build (ASan + UBSan)"
cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug -DHYDROSERVO_SANITIZE=ON \
  -DHYDROSERVO_WERROR=ON -DHYDROSERVO_BUILD_BENCH=OFF -DHYDROSERVO_SDCC_PIC16="$sdcc_pic16" >/dev/null
cmake --build build/sanitize -j "$jobs"
echo "== sanitizer tests"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan_simavr.supp"
restore_costs build/sanitize
# The tests labelled external (simavr, gpsim, Chromium, Slurm) ran in the Release tree.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/sanitize --output-on-failure -j "$jobs" --label-exclude external
save_costs build/sanitize

echo "== fuzzing (libFuzzer, 45 s a harness after replaying the corpus)"
./scripts/fuzz.sh 45
