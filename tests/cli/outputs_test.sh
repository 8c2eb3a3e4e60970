#!/usr/bin/env bash
# The command line's outputs under faults (issue 32), a part of the CLI test (tests/cli/lib.sh
# has the rest): writes through links, devices and FIFOs, keeping the file's mode; one writer per
# output folder; a run's folder committed as a whole; no leftovers; a merge that trusts no row or
# count; sweep --resume.
#   outputs_test.sh HYDROSERVO EXAMPLES_DIR
# shellcheck source=tests/cli/lib.sh
source "$(dirname "$0")/lib.sh" "$@"

# A short run: these checks are of the files, not the physics.
cat >"$work/short.toml" <<'TOML'
[simulation]
duration_s = 0.05
TOML

# Item 1: a symlinked output keeps its link, its target gets the new content.
run simulate "$work/short.toml" --out "$work/linked"
mkdir -p "$work/elsewhere"
mv "$work/linked/signals.csv" "$work/elsewhere/signals.csv"
ln -s ../elsewhere/signals.csv "$work/linked/signals.csv"
echo stale >"$work/elsewhere/signals.csv"
run simulate "$work/short.toml" --out "$work/linked"
check "a linked signals.csv stays a link" [ -L "$work/linked/signals.csv" ]
check "its target holds the new signals" grep -q "^t_s," "$work/elsewhere/signals.csv"

# Item 1: a private file stays private.
chmod 600 "$work/linked/metrics.json"
run simulate "$work/short.toml" --out "$work/linked"
check "a mode-600 metrics.json stays 600" [ "$(stat -c %a "$work/linked/metrics.json")" = 600 ]

# Item 1: a FIFO is written into, not replaced.
mkfifo "$work/bode.fifo"
timeout 20 cat "$work/bode.fifo" >"$work/bode.read" &  # bounded: a build that replaces the FIFO leaves it waiting
reader=$!
run analyze --pd 10,0.074 --bode 1:100:5 --bode-file "$work/bode.fifo"
wait "$reader"
check "analyze --bode-file writes into a FIFO" eval '[ "$code" -eq 0 ] && [ -p "$work/bode.fifo" ] && [ "$(wc -l <"$work/bode.read")" -eq 6 ]'

# Item 1: device nodes, made on a private tmpfs in a private mount namespace (needs root: a real
# /dev/null would be at stake on a build that renames over it). Skipped with a message otherwise.
devices() {
  local dev=$1
  mount -t tmpfs hydroservo-test "$dev" && mknod "$dev/null" c 1 3 && mknod "$dev/full" c 1 7 || return 2
  "$bin" analyze --pd 10,0.074 --bode 1:100:5 --bode-file "$dev/null" >/dev/null || return 3
  [ -c "$dev/null" ] || return 4
  "$bin" analyze --pd 10,0.074 --bode 1:100:5 --bode-file "$dev/full" >/dev/null 2>"$dev/../full.err" && return 5
  [ -c "$dev/full" ] || return 6
  grep -q "No space left on device" "$dev/../full.err" || return 7
}
mkdir -p "$work/devns/dev"
if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
  export -f devices
  export bin
  unshare -m bash -c 'devices "$1"' _ "$work/devns/dev"
  rc=$?
  if [ $rc -eq 2 ]; then
    echo "outputs: skipped the device nodes: no tmpfs or mknod in a private mount namespace"
  else
    check "/dev/null stays a device and /dev/full fails naming no space (step $rc)" [ $rc -eq 0 ]
  fi
else
  echo "outputs: skipped the device nodes: needs root for unshare -m and mknod (README, Reliability)"
fi

# Item 2: two sweeps racing into one --out: one runs, the other is refused at once, naming it
# (or "another hydroservo" when it comes between the other's lock and the name written into it).
sweep=(sweep --monte-carlo 3000 --spread plant.mass_kg=0.1 --jobs 1 --plot none --quiet)
"$bin" "${sweep[@]}" --out "$work/race" >"$work/race1.out" 2>"$work/race1.err" &
first=$!
"$bin" "${sweep[@]}" --out "$work/race" >"$work/race2.out" 2>"$work/race2.err" &
second=$!
wait $first
code1=$?
wait $second
code2=$?
check "of two sweeps into one folder one succeeds, one is refused" \
  eval '[ $((code1 + code2)) -ne 0 ] && [ $code1 -eq 0 -o $code2 -eq 0 ] && grep -Eq "the output folder is in use by (hydroservo sweep \(process [0-9]+\)|another hydroservo)" "$work"/race?.err'
check "the table is one sweep's, whole" [ "$(wc -l <"$work/race/sweep.csv")" -eq 3001 ]

# Item 2: a sweep running holds its folder; a simulate into it is refused naming the sweep.
hold_folder "$work/held"
run simulate "$work/short.toml" --out "$work/held"
check "simulate into a sweep's folder is refused, naming the sweep's process" \
  fails_with "in use by hydroservo sweep (process $holder)"
check "and writes nothing there" [ ! -e "$work/held/signals.csv" ]

# Item 14: a killed run's temporaries are removed by the next run into the folder; a killed
# sweep's table stays for --resume.
sleep 0.5
kill -9 $holder
wait $holder 2>/dev/null
check "a killed sweep leaves its temporary table" [ -s "$work/held/sweep.csv.partial" ]
touch "$work/held/signals.csv.999999999-0badf00d.partial"  # no process has that id
run simulate "$work/short.toml" --out "$work/held"
check "the next run into the folder succeeds" [ "$code" -eq 0 ]
check "and removes the killed run's temporaries" [ ! -e "$work/held/signals.csv.999999999-0badf00d.partial" ]
check "but keeps the sweep's table for --resume" [ -s "$work/held/sweep.csv.partial" ]

# A failed run into a new folder leaves no folder.
printf '[controller]\nkind = "pd_continuous"\n[solver]\nmethod = "rk4"\nfixed_step_s = 5e-3\n[simulation]\noutput_step_s = 0.01\n' >"$work/diverges.toml"
run simulate "$work/diverges.toml" --out "$work/never"
check "a diverging run leaves no folder behind" eval '[ "$code" -ne 0 ] && [ ! -e "$work/never" ]'

# Item 6: --merge checks every row and bounds every count by what the files hold.
for k in 1 2; do
  run sweep "$work/short.toml" --vary plant.mass_kg=5:20:4 --shard $k/2 --jobs 1 --out "$work/mshard$k"
done
cp -r "$work/mshard1" "$work/cut1"
awk -F, 'NR == 3 { print $1 "," $2; next } { print }' "$work/mshard1/sweep.csv" >"$work/cut1/sweep.csv"
run sweep --merge "$work/cut1" "$work/mshard2" --out "$work/merged_cut"
check "a shard row cut to 2 fields is refused, naming the file and line" \
  fails_with "cut1/sweep.csv line 3: 2 of the header's 26 fields"
check "and nothing is merged" [ ! -e "$work/merged_cut/sweep.csv" ]
cp "$work/mshard1/sweep.csv" "$work/mshard1_before.csv"
run sweep --merge "$work/mshard1" "$work/mshard2" --out "$work/mshard1/"
check "--merge into a shard's own folder is refused" fails_with "is the shard folder"
check "and leaves that shard's table as it was" cmp -s "$work/mshard1/sweep.csv" "$work/mshard1_before.csv"
for count in 150000000 4e12; do
  for k in 1 2; do
    cp -r "$work/mshard$k" "$work/count_${count}_$k"
    sed -i "s/\"count\": 2/\"count\": $count/" "$work/count_${count}_$k/sweep.json"
  done
  run sweep --merge "$work/count_${count}_1" "$work/count_${count}_2" --out "$work/merged_count"
  check "an edited shard count $count is refused at once" \
    eval 'fails_with "shard(s) 149999998 of 150000000 are missing\|\"count\" = 4000000000000.0 is not a whole number" && not grep -q bad_alloc "$work/err"'
done
sed -i 's/"runs_total": 4/"runs_total": 6/' "$work/mshard1/sweep.json" "$work/mshard2/sweep.json"
run sweep --merge "$work/mshard1" "$work/mshard2" --out "$work/merged_total"
check "shards whose runs do not add up to the total are refused" \
  fails_with "count 4 run(s) but the study's runs_total is 6"

# Item 3: a run's files are committed as a whole; identify, plot and --merge check the manifest.
run simulate "$work/short.toml" --out "$work/whole"
check "simulate writes a manifest naming its files' sizes and SHA-256" \
  eval 'grep -q "\"complete\": true" "$work/whole/.hydroservo-manifest.json" && [ "$(grep -c "\"sha256\": \"[0-9a-f]\{64\}\"" "$work/whole/.hydroservo-manifest.json")" -eq 2 ]'
run identify "$work/whole/signals.csv" --order 3
check "identify reads a committed run's record" [ "$code" -eq 0 ]
cp "$work/whole/metrics.json" "$work/whole.metrics"
cp "$work/whole/signals.csv" "$work/whole.signals"
ln -sf /dev/full "$work/whole/metrics.json"
run simulate --out "$work/whole"
check "a full disk while writing fails, saying why" fails_with "No space left on device"
check "and replaces nothing: the previous signals stay" cmp -s "$work/whole/signals.csv" "$work/whole.signals"
rm "$work/whole/metrics.json" && cp "$work/whole.metrics" "$work/whole/metrics.json"
if command -v strace >/dev/null && strace -o /dev/null true 2>/dev/null; then
  # Killed between its renames: the new signals beside the old metrics.
  bash -c 'strace -f -o /dev/null -e trace=rename,renameat,renameat2 \
    -e inject=rename,renameat,renameat2:signal=SIGKILL:when=3 "$1" simulate --out "$2"; true' \
    _ "$bin" "$work/whole" >/dev/null 2>&1
  check "a run killed between its renames leaves the old metrics.json" cmp -s "$work/whole/metrics.json" "$work/whole.metrics"
  run identify "$work/whole/signals.csv" --order 3
  check "identify refuses the mismatched pair" fails_with "its run stopped while committing its files"
  run plot "$work/whole"
  check "plot refuses it too" fails_with "its run stopped while committing its files"
  run simulate "$work/short.toml" --out "$work/whole"
  check "the next run commits a whole folder again" \
    eval '[ "$code" -eq 0 ] && grep -q "\"complete\": true" "$work/whole/.hydroservo-manifest.json"'
else
  echo "outputs: skipped the kill between renames: strace is not installed or may not trace"
fi
echo 1 >>"$work/whole/signals.csv"
run identify "$work/whole/signals.csv" --order 3
check "identify refuses an edited record, naming its run's size" fails_with "signals.csv: .* bytes and SHA-256 .*, not the .* bytes"
for k in 1 2; do
  run sweep "$work/short.toml" --vary plant.mass_kg=5:20:4 --shard $k/2 --jobs 1 --out "$work/edited$k"
done
sed -i 's/"failed": 0/"failed": 1/' "$work/edited1/sweep.json"
run sweep --merge "$work/edited1" "$work/edited2" --out "$work/merged_edited"
check "--merge refuses a shard's sweep.json edited since its run" fails_with "edited1/sweep.json: .* not the"

# Item 14: sweep --resume continues an interrupted sweep and gives the same bytes.
study=(sweep --monte-carlo 4000 --spread plant.mass_kg=0.1 --jobs 2 --plot none --quiet)
run "${study[@]}" --out "$work/whole_sweep"
"$bin" "${study[@]}" --out "$work/resumed" >/dev/null 2>&1 &
victim=$!
for _ in $(seq 100); do
  [ "$({ wc -l <"$work/resumed/sweep.csv.partial"; } 2>/dev/null || echo 0)" -gt 500 ] && break
  sleep 0.05
done
kill -9 $victim
wait $victim 2>/dev/null
rows=$(wc -l <"$work/resumed/sweep.csv.partial")
check "the interrupted sweep left part of its table ($rows lines)" eval '[ "$rows" -gt 1 ] && [ "$rows" -lt 4001 ]'
run "${study[@]}" --out "$work/resumed" --resume
check "sweep --resume finishes it" [ "$code" -eq 0 ]
check "with the same sweep.csv as an uninterrupted run, byte for byte" cmp -s "$work/resumed/sweep.csv" "$work/whole_sweep/sweep.csv"
check "and the same sweep.json" cmp -s "$work/resumed/sweep.json" "$work/whole_sweep/sweep.json"
check "and no temporaries left" not eval 'ls "$work/resumed/"*.partial >/dev/null 2>&1'
run "${study[@]}" --out "$work/resumed" --resume
check "--resume with nothing interrupted is refused" fails_with "holds no interrupted sweep"
"$bin" "${study[@]}" --out "$work/other" >/dev/null 2>&1 &
victim=$!
# Killed once it has flushed rows: a fixed wait was too short under AddressSanitizer.
for _ in $(seq 200); do
  [ "$({ wc -l <"$work/other/sweep.csv.partial"; } 2>/dev/null || echo 0)" -gt 1 ] && break
  sleep 0.05
done
kill -9 $victim
wait $victim 2>/dev/null
run sweep --monte-carlo 4000 --spread plant.mass_kg=0.2 --jobs 2 --plot none --out "$work/other" --resume
check "--resume of another study is refused" fails_with "is another study"
run sweep --monte-carlo 4000 --spread plant.mass_kg=0.2 --jobs 2 --plot none --out "$work/other"
check "a sweep without --resume into an interrupted one's folder is refused" \
  fails_with "holds an interrupted sweep (sweep.csv.partial): continue it with --resume"
check "and the interrupted rows are kept" [ -s "$work/other/sweep.csv.partial" ]

# Only hydroservo's own temporaries are swept: another program's *.partial is not its to remove.
mkdir -p "$work/shared_out"
echo "a download" >"$work/shared_out/video.mp4.partial"
run simulate --out "$work/shared_out"
check "a run keeps another program's .partial file in its folder" \
  eval '[ "$code" -eq 0 ] && grep -q "a download" "$work/shared_out/video.mp4.partial"'

# /dev/fd/N names an open file: written into, as /dev/stdout is, never renamed over.
echo "before" >"$work/fd_target.csv"
(exec 5>>"$work/fd_target.csv"; "$bin" analyze --pd 1000,7.4 --bode 1:10:3 --bode-file /dev/fd/5 >/dev/null)
check "--bode-file /dev/fd/5 appends to the file descriptor 5 holds" \
  eval 'head -1 "$work/fd_target.csv" | grep -q "^before$" && grep -q "^frequency_rad_s," "$work/fd_target.csv"'
check "--bode-file /dev/fd/1 writes into a pipe" \
  eval '[ "$("$bin" analyze --pd 1000,7.4 --bode 1:10:3 --bode-file /dev/fd/1 | grep -c "^[0-9]")" -eq 3 ]'

finish outputs
