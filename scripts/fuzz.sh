#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ with clang (ASan + UBSan), replays the committed corpus,
# then fuzzes each harness for SECONDS (default 60) on a scratch copy of it, the harnesses side by
# side on the cores. A crash fails the script (after the others finish) and names the input that
# caused it; add that input to fuzz/corpus/HARNESS/ so that every later run replays it. Longer runs: scripts/fuzz.sh 3600; new inputs that widen coverage can be
# folded into the corpus with `build/fuzz/fuzz_NAME -merge=1 fuzz/corpus/NAME DIR`.
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD"
export CCACHE_NOHASHDIR=1  # RelWithDebInfo: -g would hash the folder
seconds=${1:-60}
CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHYDROSERVO_FUZZ=ON -DHYDROSERVO_BUILD_TESTS=OFF -DHYDROSERVO_BUILD_BENCH=OFF >/dev/null
cmake --build build/fuzz -j "$(nproc)" --target fuzz_scenario fuzz_ranges fuzz_csv
# Each harness on a core of its own, as many at once as there are cores: the same fuzzing time
# each, in a third less wall time on two cores.
fuzz_one() {  # fuzz_one NAME: replays, then fuzzes; its report in build/fuzz/NAME.report
  local name=$1 harness="$PWD/build/fuzz/fuzz_$1" corpus="$PWD/fuzz/corpus/$1" scratch
  scratch=$(mktemp -d) || return 1
  cp "$corpus"/* "$scratch"/ || { echo "FAILED: fuzz_$name: no corpus in $corpus"; return 1; }
  {
    echo "== fuzz_$name: replaying $(ls "$corpus" | wc -l) corpus inputs, then ${seconds} s of fuzzing"
    if ! (cd "$scratch" && "$harness" -runs=0 "$corpus" >replay.log 2>&1); then
      tail -n 30 "$scratch/replay.log"
      echo "FAILED: fuzz_$name on its corpus"
      return 1
    fi
    if ! (cd "$scratch" && "$harness" -max_total_time="$seconds" -print_final_stats=1 . >fuzz.log 2>&1); then
      tail -n 40 "$scratch/fuzz.log"
      echo "FAILED: fuzz_$name; the input is $scratch/crash-*"
      return 1
    fi
    grep -E "^stat::number_of_executed_units" "$scratch/fuzz.log" || true
  } >"build/fuzz/$name.report" || return 1
  rm -rf "$scratch"
}
names=(scenario ranges csv)
rm -f build/fuzz/*.report build/fuzz/*.status  # an earlier run's must not stand for this one's
for name in "${names[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n || true; done
  (if fuzz_one "$name"; then echo 0; else echo 1; fi >"build/fuzz/$name.status") &
done
wait
passed=0
failed=0
for name in "${names[@]}"; do
  cat "build/fuzz/$name.report" 2>/dev/null || echo "FAILED: fuzz_$name wrote no report"
  if [ "$(cat "build/fuzz/$name.status" 2>/dev/null)" = 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
  fi
done
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
