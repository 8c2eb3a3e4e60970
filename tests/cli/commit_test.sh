#!/usr/bin/env bash
# Every command that writes into a folder commits as simulate does (issue 32, items 1-3, 5, 6):
# figures inside the commit and the manifest, keeping links and modes; a lock for compare,
# firmware, plot, tune --out and the --bode-files; a manifest that keeps every run's files
# listed; each file synced before its rename, the folder after, the manifest last; a folder made
# for a run that could not lock it is removed again.
#   commit_test.sh HYDROSERVO EXAMPLES_DIR
# shellcheck source=tests/cli/lib.sh
source "$(dirname "$0")/lib.sh" "$@"

cat >"$work/short.toml" <<'TOML'
[simulation]
duration_s = 0.05
TOML
manifest_lists() {  # manifest_lists DIR NAME...: the manifest of DIR has an entry for each NAME
  local dir=$1
  shift
  local file
  for file in "$@"; do
    grep -q "\"name\": \"$file\"" "$dir/.hydroservo-manifest.json" || return 1
  done
}

# Item 1: plot's figures are committed with the manifest, through links, keeping their mode.
run simulate "$work/short.toml" --out "$work/run"
run plot "$work/run"
check "plot lists its figures and report in the folder's manifest" \
  manifest_lists "$work/run" signals.svg signals.png report.html
check "and keeps simulate's files listed beside them" manifest_lists "$work/run" signals.csv metrics.json
mkdir -p "$work/kept"
mv "$work/run/signals.png" "$work/kept/signals.png"
ln -s ../kept/signals.png "$work/run/signals.png"
chmod 600 "$work/run/signals.svg"
run plot "$work/run"
check "a linked figure stays a link" [ -L "$work/run/signals.png" ]
check "its target holds the new image" eval 'head -c 8 "$work/kept/signals.png" | grep -q PNG'
check "a mode-600 figure stays 600" [ "$(stat -c %a "$work/run/signals.svg")" = 600 ]
# A killed run's staging folder goes with the next run into the folder.
mkdir -p "$work/run/.hydroservo-figures.999999999-0badf00d.partial"
echo "plot x" >"$work/run/.hydroservo-figures.999999999-0badf00d.partial/figures.gp"
run plot "$work/run"
check "a dead run's figure staging folder is removed by the next run" \
  eval '[ "$code" -eq 0 ] && [ -z "$(find "$work/run" -name ".hydroservo-figures*")" ]'
cp "$work/run/signals.svg" "$work/signals.svg.before"
echo '<!-- edited -->' >>"$work/run/signals.svg"
check "an edited figure no longer matches its entry" \
  not eval 'grep -A2 "\"name\": \"signals.svg\"" "$work/run/.hydroservo-manifest.json" | grep -q "\"bytes\": $(stat -c %s "$work/run/signals.svg"),"'

# Item 2: every command that writes into a folder takes its lock.
hold_folder "$work/held"
refused() {  # refused NAME ARGS...: the command is refused, naming the sweep that holds the folder
  local name=$1
  shift
  run "$@"
  check "$name into a sweep's folder is refused" fails_with "in use by hydroservo sweep (process $holder)"
}
refused "compare --out" compare "$work/short.toml" --out "$work/held"
refused "firmware --out" firmware "$examples/paper_mcu.toml" --out "$work/held"
refused "plot" plot "$work/held"
refused "tune --out" tune --max-evaluations 3 --out "$work/held/tuned.toml"
refused "analyze --bode-file" analyze --pd 1000,7.4 --bode 1:10:3 --bode-file "$work/held/bode.csv"
refused "identify --bode-file" identify "$work/run/signals.csv" --order 3 --bode-file "$work/held/id.csv"
check "and none of them wrote there" \
  eval '[ -z "$(find "$work/held" -name "*.csv" -o -name "*.h" -o -name "*.toml" -o -name "*.svg")" ]'
kill -9 $holder
wait $holder 2>/dev/null

# Item 2: and commits its files with the manifest.
run firmware "$examples/paper_mcu.toml" --out "$work/fw"
check "firmware lists its header" manifest_lists "$work/fw" hs_pid_config.h
run analyze --pd 1000,7.4 --bode 1:10:3 --bode-file "$work/run/bode.csv"
check "analyze --bode-file lists its table beside the run's files" \
  manifest_lists "$work/run" bode.csv signals.csv report.html
run identify "$work/run/signals.csv" --order 3 --bode-file "$work/run/identify_bode.csv"
check "identify --bode-file lists its table" manifest_lists "$work/run" identify_bode.csv
run tune --max-evaluations 10 --out "$work/run/tuned.toml"
check "tune --out lists its scenario" manifest_lists "$work/run" tuned.toml
run compare "$work/short.toml" --out "$work/cmp"
check "compare lists its figures" manifest_lists "$work/cmp" compare_step.svg compare_press.png

# Item 3: a simulate into a sweep's folder keeps the sweep's files protected.
run sweep --vary plant.mass_kg=5:20:4 --jobs 2 --out "$work/mixed"
run simulate "$work/short.toml" --out "$work/mixed"
check "the manifest lists both runs' files" \
  manifest_lists "$work/mixed" sweep.csv sweep.json sweep_summary.svg signals.csv metrics.json
sed -i 's/"failed": 0/"failed": 1/' "$work/mixed/sweep.json"
run sweep --merge "$work/mixed" --out "$work/mixed_merged"
check "so an edited sweep.json there is still refused" fails_with "mixed/sweep.json: .* not the"

# Item 5: each file synced before its rename, the folder after the renames, the manifest last.
if strace -o /dev/null true 2>/dev/null; then
  strace -f -o "$work/sync.trace" -e trace=fsync,rename,renameat,renameat2,openat \
    "$bin" simulate "$work/short.toml" --out "$work/synced" >/dev/null 2>&1
  # The calls in order, one word each: fsync (a file), syncdir (a folder), rename:NAME.
  awk '
    /openat\(/ { if ($0 ~ /O_DIRECTORY/) dir[$NF] = 1; else delete dir[$NF]; next }
    /fsync\(/ { s = $0; sub(/.*fsync\(/, "", s); sub(/\).*/, "", s); print (s in dir) ? "syncdir" : "fsync"; next }
    /rename/ { s = $0; sub(/.*, "/, "", s); sub(/".*/, "", s); n = split(s, p, "/"); print "rename:" p[n] }
  ' "$work/sync.trace" | tr '\n' ' ' >"$work/sync.order"
  # signals.csv, metrics.json and the manifest saying "committing" synced; it renamed, the folder
  # synced; the two files renamed, the folder synced; the complete manifest synced, renamed, the
  # folder synced.
  check "each file is synced before its rename, the folder after the renames, the manifest last" \
    [ "$(cat "$work/sync.order")" = "fsync fsync fsync rename:.hydroservo-manifest.json syncdir rename:signals.csv rename:metrics.json syncdir fsync rename:.hydroservo-manifest.json syncdir " ]
  # Item 6: a folder made for a run that cannot take its lock is removed again.
  strace -f -o /dev/null -e inject=flock:error=ENOLCK \
    "$bin" simulate "$work/short.toml" --out "$work/unlocked/deep" >"$work/out" 2>"$work/err"
  code=$?
  check "a run that cannot lock its new folder fails, saying why" fails_with "cannot lock the output folder (No locks available)"
  check "and leaves no folder behind" [ ! -e "$work/unlocked" ]
else
  echo "commit: skipped the order of fsync and rename: strace is not installed or may not trace"
fi

# Item 7: sweep --resume trusts the interrupted table only as the sweep wrote it.
printf '[controller]\nkind = "pd_microcontroller"\nfirmware = true\nkd_v_s_per_m = 0.001\n[simulation]\nduration_s = 0.05\n' >"$work/warns.toml"
study=(sweep "$work/warns.toml" --monte-carlo 20000 --spread plant.mass_kg=0.1 --jobs 2 --plot none)
interrupt() {  # interrupt DIR: starts the study into DIR and kills it once 500 rows are flushed
  "$bin" "${study[@]}" --quiet --out "$1" >/dev/null 2>&1 &
  local victim=$!
  for _ in $(seq 200); do
    [ "$({ wc -l <"$1/sweep.csv.partial"; } 2>/dev/null || echo 0)" -gt 500 ] && break
    sleep 0.05
  done
  sleep 0.3  # past a flush of the table and of its checkpoint
  kill -9 $victim
  wait $victim 2>/dev/null
}
interrupt "$work/edited_resume"
sed -i '3s/^\([0-9]*\),\([0-9]\)/\1,\2\2/' "$work/edited_resume/sweep.csv.partial"  # a mass 10x
run "${study[@]}" --out "$work/edited_resume" --resume
check "--resume refuses a well-formed row edited in the interrupted table" \
  fails_with "sweep.csv.partial: its first [0-9]* bytes are not the ones the sweep wrote"
interrupt "$work/warned_resume"
kept=$(($(wc -l <"$work/warned_resume/sweep.csv.partial") - 1))
run "${study[@]}" --out "$work/warned_resume" --resume
ran=$(sed -n 's/.*warning: [0-9]* of the \([0-9]*\) run(s) that this resume ran and finished.*/\1/p' "$work/err")
check "a resumed sweep's warnings count the runs it ran, not the table's ($ran of 20000, $kept kept)" \
  eval '[ "$code" -eq 0 ] && [ -n "$ran" ] && [ "$ran" -lt 20000 ] && [ "$ran" -ge $((20000 - kept)) ]'
run "${study[@]}" --out "$work/warned_resume" --resume --json
check "--resume --json is refused by the sweep, saying why, not by CLI11's exit 108" \
  eval '[ "$code" -eq 1 ] && grep -q "resume without --json and read sweep.csv" "$work/err"'

finish commit
