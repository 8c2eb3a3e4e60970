#!/bin/bash
# identify on broadband, non-periodic records of growing length (issue 32 item 10): CPU time,
# wall time and peak memory of the whole command (the CSV read, the fit, the Bode file), from
# /usr/bin/time -v. Linear means the time per row stays about the same from row to row count.
#
#   bench/identify_scaling.sh BUILD/hydroservo [ROWS ...]     (default 1e5 1e6 1e7)
#
# On a machine shared with five builds (CPU s, peak RSS; wall time meaningless there):
#   rows   before this round                   now
#   1e5    0.76 s, 33 MB                        0.88 s, 33 MB
#   1e6    9.1 s, 258 MB                        11.5 s, 252 MB   (the same fit: at most 1e6 samples)
#   1e7    stopped after 66 s (FFT alone 256 s)   15.3 s, 849 MB   (fitted on every 10th sample)
set -euo pipefail
hydroservo=$(realpath "$1")
shift
rows=("$@")
[ ${#rows[@]} -eq 0 ] && rows=(1e5 1e6 1e7)
here=$(dirname "$(realpath "$0")")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '| rows | CSV MB | CPU s | wall s | peak RSS MB | CPU us/row |\n|---|---|---|---|---|---|\n'
for n in "${rows[@]}"; do
  /usr/bin/python3 "$here/broadband_record.py" "$n" "$work/r.csv"
  (cd "$work" && /usr/bin/time -v "$hydroservo" identify r.csv --order 2 >out.txt 2>time.txt) ||
    { cat "$work/time.txt" >&2; exit 1; }
  cpu=$(awk -F': ' '/User time/{u=$2} /System time/{s=$2} END{print u+s}' "$work/time.txt")
  wall=$(awk '/Elapsed/{print $NF}' "$work/time.txt")
  rss=$(awk -F': ' '/Maximum resident/{printf "%.0f", $2/1024}' "$work/time.txt")
  mb=$(du -m "$work/r.csv" | cut -f1)
  printf '| %s | %s | %s | %s | %s | %.2f |\n' "$n" "$mb" "$cpu" "$wall" "$rss" \
    "$(awk -v c="$cpu" -v n="$n" 'BEGIN{print c * 1e6 / n}')"
done
