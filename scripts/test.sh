#!/usr/bin/env bash
# Installs what the tests need, then builds and runs every test twice: a Release build with
# warnings as errors, and a Debug build under AddressSanitizer and UndefinedBehaviorSanitizer.
# Also checks the formatting against .clang-format, and fuzzes the readers (scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD"  # cache hits across clones in other folders
export CCACHE_NOHASHDIR=1      # ... for the -g (Debug, sanitizer) builds too
./scripts/setup.sh

jobs=$(nproc)
echo "== format (clang-format, .clang-format)"
git ls-files '*.cc' '*.h' | xargs clang-format --dry-run --Werror

echo "== SDCC's pic16 port for the PIC18F458 tests (cached: scripts/build-sdcc-pic16.sh)"
sdcc_pic16=$(./scripts/build-sdcc-pic16.sh)

echo "== release build (-Wall -Wextra -Wpedantic -Werror)"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DHYDROSERVO_WERROR=ON \
  -DHYDROSERVO_SDCC_PIC16="$sdcc_pic16" >/dev/null
cmake --build build/release -j "$jobs"
echo "== release tests"
ctest --test-dir build/release --output-on-failure -j "$jobs"

echo "== sanitizer build (ASan + UBSan)"
cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug -DHYDROSERVO_SANITIZE=ON \
  -DHYDROSERVO_WERROR=ON -DHYDROSERVO_BUILD_BENCH=OFF -DHYDROSERVO_SDCC_PIC16="$sdcc_pic16" >/dev/null
cmake --build build/sanitize -j "$jobs"
echo "== sanitizer tests"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan_simavr.supp"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/sanitize --output-on-failure -j "$jobs"

echo "== fuzzing (libFuzzer, 45 s a harness after replaying the corpus)"
./scripts/fuzz.sh 45
