# What the parts of the CLI test share (sourced): the tool, a scratch folder removed at exit,
# counters of passed and failed checks. Good runs write their files; bad input fails with a
# message that names the file, line and key, and never damages a previous good result.
#   source lib.sh HYDROSERVO EXAMPLES_DIR
set -u
bin=$1
examples=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

check() {  # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}

not() { ! "$@"; }

# Runs the tool; keeps its exit code, stdout and stderr.
run() {
  "$bin" "$@" >"$work/out" 2>"$work/err"
  code=$?
}
fails_with() {  # fails_with PATTERN: the last run exited non-zero and said PATTERN on stderr
  [ "$code" -ne 0 ] && grep -q -- "$1" "$work/err"
}

json_number() {  # json_number FILE KEY: the first number of "KEY" in FILE
  sed -n "s/.*\"$2\": \([-0-9.eE+]*\).*/\1/p" "$1" | head -1
}
same_numbers() {  # same_numbers FILE_A FILE_B KEY...: each KEY's number equal in both
  local a=$1 b=$2
  shift 2
  for key in "$@"; do
    awk -v x="$(json_number "$a" "$key")" -v y="$(json_number "$b" "$key")" \
      'BEGIN { exit !(x != "" && x + 0 == y + 0) }' || return 1
  done
}

finish() {  # finish NAME: prints the counts; fails when a check failed
  echo "$1: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}

# hold_folder DIR: a long sweep into DIR in the background, once it holds the folder's lock; its
# process is $holder (kill -9 it when done).
hold_folder() {
  "$bin" sweep --monte-carlo 1000000 --spread plant.mass_kg=0.1 --jobs 1 --plot none --quiet \
    --out "$1" >/dev/null 2>&1 &
  holder=$!
  for _ in $(seq 100); do
    grep -q "process $holder" "$1/.hydroservo-lock" 2>/dev/null && break
    sleep 0.1
  done
}
