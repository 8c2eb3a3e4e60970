#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ with clang (ASan + UBSan), replays the committed corpus,
# then fuzzes each harness for SECONDS (default 60) on a scratch copy of it. A crash stops the
# script with the input that caused it; add that input to fuzz/corpus/HARNESS/ so that every
# later run replays it. Longer runs: scripts/fuzz.sh 3600; new inputs that widen coverage can be
# folded into the corpus with `build/fuzz/fuzz_NAME -merge=1 fuzz/corpus/NAME DIR`.
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD"
export CCACHE_NOHASHDIR=1  # RelWithDebInfo: -g would hash the folder
seconds=${1:-60}
CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHYDROSERVO_FUZZ=ON -DHYDROSERVO_BUILD_TESTS=OFF -DHYDROSERVO_BUILD_BENCH=OFF >/dev/null
cmake --build build/fuzz -j "$(nproc)" --target fuzz_scenario fuzz_ranges fuzz_csv
passed=0
for name in scenario ranges csv; do
  harness="$PWD/build/fuzz/fuzz_$name"
  corpus="$PWD/fuzz/corpus/$name"
  scratch=$(mktemp -d)
  cp "$corpus"/* "$scratch"/
  echo "== fuzz_$name: replaying $(ls "$corpus" | wc -l) corpus inputs, then ${seconds} s of fuzzing"
  (cd "$scratch" && "$harness" -runs=0 "$corpus" >replay.log 2>&1) ||
    { tail -n 30 "$scratch/replay.log"; echo "FAILED: fuzz_$name on its corpus"; exit 1; }
  (cd "$scratch" && "$harness" -max_total_time="$seconds" -print_final_stats=1 . >fuzz.log 2>&1) ||
    { tail -n 40 "$scratch/fuzz.log"; echo "FAILED: fuzz_$name; the input is $scratch/crash-*"; exit 1; }
  grep -E "^stat::number_of_executed_units" "$scratch/fuzz.log" || true
  rm -rf "$scratch"
  passed=$((passed + 1))
done
echo "fuzz: $passed passed, 0 failed"
