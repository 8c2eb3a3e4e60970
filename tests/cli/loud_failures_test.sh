#!/usr/bin/env bash
# Issue 32's loud failures, one part of the CLI test (tests/cli/lib.sh has the rest): output that
# cannot be written, hostile input refused with a message instead of a crash, files the tool
# writes read back.
#   loud_failures_test.sh HYDROSERVO EXAMPLES_DIR
# shellcheck source=tests/cli/lib.sh
source "$(dirname "$0")/lib.sh" "$@"

# A run every part below reads.
run simulate --out "$work/good"
check "a good run still exits 0" [ "$code" -eq 0 ]

# Files the tool writes read back: no denormal noise in signals.csv, and a subnormal a rig's logger
# wrote reads as the finite number it is. A BOM (Excel's "CSV UTF-8") is not part of a name.
check "signals.csv holds no subnormal" not grep -qE 'e-3(0[89]|[1-2][0-9])' "$work/good/signals.csv"
python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]
with open(sys.argv[2], "w", encoding="utf-8-sig") as f:
    f.write(",".join(h) + "\n")
    for i, r in enumerate(rows[1:]):
        if i == 5: r[h.index("spool_velocity_m_s")] = "5.58e-309"
        f.write(",".join(r) + "\n")
' "$work/good/signals.csv" "$work/excel.csv"
run identify "$work/excel.csv" --order 3 --integrator --json
check "a CSV with a BOM and a subnormal is read" [ "$code" -eq 0 ]

# Standard output on a full disk: a non-zero exit and the reason, never a silent truncation.
to_full() {  # to_full ARGS...: runs the tool with stdout on /dev/full
  "$bin" "$@" >/dev/full 2>"$work/err"
  code=$?
}
to_full simulate --out "$work/full_text"
check "simulate's table on a full disk fails" fails_with "cannot write to standard output: No space left on device"
to_full simulate --json --out "$work/full_json"
check "simulate --json on a full disk fails" fails_with "cannot write to standard output"
to_full params --json
check "params --json on a full disk fails" fails_with "cannot write to standard output"
to_full analyze --pd 10,0.074 --json
check "analyze --json on a full disk fails" fails_with "cannot write to standard output"
to_full identify "$work/good/signals.csv" --order 3 --integrator --json
check "identify --json on a full disk fails" fails_with "cannot write to standard output"
to_full --help
check "--help on a full disk fails" [ "$code" -ne 0 ]

# Hostile input refused with a message, never a crash or a wrong exit 0.
printf '[solver]\nmethod = "rosenbrock"\natol_position_m = 1e300\n' >"$work/atol.toml"
run simulate "$work/atol.toml" --out "$work/atol"
check "an absolute tolerance of 1e300 is refused" fails_with "atol_position_m = 1e+300 m .* must be <= 0.01 m"
vary=()
for i in $(seq 16); do vary+=(--vary "plant.mass_kg$i=$(seq -s, 16)"); done
run sweep "${vary[@]}" --out "$work/huge"
check "a grid of 2^64 runs is refused" fails_with "the grid holds 16 x 16 x 16 .* = 1.84e+19 runs"
run sweep --monte-carlo 2 --spread plant.mass_kg=0.1 --seed -1 --plot none --out "$work/seed"
check "a negative seed is refused, not wrapped to 2^64 - 1" \
  eval 'fails_with "seed: must be a whole number from 0 to 2^64 - 1, not -1" && not [ -e "$work/seed" ]'
run sweep --monte-carlo 2 --spread plant.mass_kg=0.1:gauss --plot none --out "$work/shape"
check "an unknown spread shape is refused with the allowed ones" \
  fails_with 'spread plant.mass_kg: unknown spread shape "gauss"; allowed: normal, truncated_normal, uniform, lognormal'
run sweep --monte-carlo 2 --spread plant.mas_kg=0.1 --plot none --out "$work/spread_key"
check "a misspelt spread key is blamed on the option, with the near key" \
  fails_with '^hydroservo: error: --spread plant.mas_kg=0.1: default scenario: unknown key "mas_kg" in \[plant\].*(did you mean "mass_kg"?)'
run sweep --corners --monte-carlo 2 --spread plant.mass_kg=0.1 --plot none --out "$work/corners"
check "corners and draws together are refused" fails_with "neither --monte-carlo nor --vary"
run simulat
check "a misspelt command names the nearest one" \
  fails_with 'unknown command "simulat" (did you mean "simulate"?); commands: params, simulate'
run simulate --ou "$work/ou"
check "a misspelt option names the nearest one of its command" \
  eval 'fails_with "simulate: unknown option \"--ou\" (did you mean \"--out\"?)" && not [ -e "$work/ou" ]'
run simulate --zzzzzzzz
check "an option near nothing gets CLI11's own message" fails_with "not expected: --zzzzzzzz"
run sweep --vary plant.mass_kg=10,20 --jobs 40000 --plot none --out "$work/jobs"
check "40000 jobs are refused" fails_with "jobs must be in \[1, 4096\] (threads), not 40000"
# A system that refuses threads (1.5 GB of address space holds about a hundred) leaves the
# sweep to the threads it started: every row is there.
printf '[simulation]\nduration_s = 0.02\noutput_step_s = 0.001\n' >"$work/short.toml"
# AddressSanitizer reserves terabytes of address space for its shadow: no ulimit -v under it.
if ldd "$bin" | grep -q libasan; then
  echo "skipped under AddressSanitizer: a sweep short of threads (ulimit -v)"
else
  (ulimit -v 1500000 && "$bin" sweep "$work/short.toml" --monte-carlo 600 --spread plant.mass_kg=0.1 \
    --jobs 4096 --plot none --out "$work/threads" >"$work/out" 2>"$work/err")
  code=$?
  check "a sweep short of threads still runs every run" [ "$(wc -l <"$work/threads/sweep.csv")" -eq 601 ]
fi
# A TOML key whose parts toml++ would nest (and free) recursively, beyond the stack.
python3 -c 'print("[plant]\n" + ".".join(["a"] * 100000) + " = 1")' >"$work/deep.toml"
run simulate "$work/deep.toml" --out "$work/deep"
check "a dotted key of 100,000 parts is refused" fails_with "deep.toml:2: a dotted key or \[table\] name nests more than 32 deep"

# A folder that cannot be written (read-only even for root) is found before the work.
run reproduce --quiet --out /sys
# reproduce takes the folder's lock first (io/output_folder.h), which finds it as soon.
check "reproduce into a read-only folder fails first" fails_with "/sys: cannot lock the output folder (Permission denied)"
run tune --max-evaluations 3 --out /sys/tuned.toml
check "tune into a read-only folder fails first" fails_with "/sys: cannot lock the output folder (Permission denied)"
check "tune --out /dev/stdout writes the scenario there, probing no folder" \
  eval '"$bin" tune --max-evaluations 10 --quiet --out /dev/stdout 2>/dev/null | grep -q "^\[controller\]$"'

# Figures: drawn aside, checked, then renamed over the earlier ones. A stand-in gnuplot on PATH
# plays a full disk (a PNG with its header and no end, exit 0) and a hang on an interrupt.
run plot "$work/good"
check "plot draws the signals figure" [ -s "$work/good/signals.png" ]
cp "$work/good/signals.png" "$work/signals_before.png"
mkdir -p "$work/fakebin"
cat >"$work/fakebin/gnuplot" <<'SH'
#!/usr/bin/env bash
# MODE: truncate (exit 0 after half-written files), hang (ignore interrupts), wait (end on TERM)
echo $$ >"$FAKE_DIR/pid"
sed -n 's/^set output "\(.*\)"$/\1/p' "$1" | while read -r f; do
  case $f in
    *.svg) printf '<svg>\n</svg>\n' >"$f" ;;
    *) printf '\x89PNG\r\n\x1a\nIHDR' >"$f" ;;
  esac
done
case $FAKE_MODE in
  truncate) exit 0 ;;
  hang) trap '' INT TERM HUP ;;
  wait) trap 'echo term >"$FAKE_DIR/got"; exit 1' TERM ;;
esac
while :; do sleep 0.1; done
SH
chmod +x "$work/fakebin/gnuplot"
fake_plot() {  # fake_plot MODE [SIGNAL AFTER_S]: plot with the stand-in gnuplot
  rm -f "$work/pid" "$work/got"
  FAKE_MODE=$1 FAKE_DIR=$work PATH="$work/fakebin:$PATH" "$bin" plot "$work/good" \
    >"$work/out" 2>"$work/err" &
  local tool=$!
  if [ $# -gt 1 ]; then
    for _ in $(seq 100); do [ -s "$work/pid" ] && break; sleep 0.05; done
    sleep "$3"
    kill "-$2" "$tool"
  fi
  wait "$tool"
  code=$?
}
no_leftovers() {  # the staging folder and the script are gone, the earlier PNG intact
  [ -z "$(find "$work/good" -name '.hydroservo-figures*')" ] &&
    cmp -s "$work/good/signals.png" "$work/signals_before.png"
}
fake_plot truncate
check "a truncated PNG is refused" fails_with "signals.png: gnuplot wrote 12 bytes and no end of the image"
check "a truncated PNG leaves the earlier figures" no_leftovers
fake_plot wait TERM 0.3
check "SIGTERM stops plot as SIGTERM" [ "$code" -eq 143 ]
check "SIGTERM is forwarded to gnuplot" grep -q term "$work/got"
check "an interrupted plot leaves the earlier figures" no_leftovers
# SIGHUP: a background job of a script ignores SIGINT, and so does the tool then.
fake_plot hang HUP 0.3
check "SIGHUP stops plot as SIGHUP" [ "$code" -eq 129 ]
check "a gnuplot that ignores the interrupt is killed and reaped" eval 'not kill -0 "$(cat "$work/pid")" 2>/dev/null'
check "a killed gnuplot leaves the earlier figures" no_leftovers
finish loud_failures
