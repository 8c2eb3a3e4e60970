#!/usr/bin/env bash
# The hydroservo command as a user runs it, one part of four (tests/cli/lib.sh has the rest):
# analyze, c2d, experiment, identify and plot on a rig's records,
# progress on a terminal.
#   identify_test.sh HYDROSERVO EXAMPLES_DIR
# shellcheck source=tests/cli/lib.sh
source "$(dirname "$0")/lib.sh" "$@"

# plot draws into a run's folder.
run simulate --out "$work/default"
check "default run succeeds" [ "$code" -eq 0 ]

# analyze and c2d
run analyze --pd 10,0.074 --json
check "analyze --json has the documented keys" python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
for side in ("open_loop", "closed_loop"):
    for k in ("poles", "zeros", "stable", "dc_gain", "step"):
        assert k in j[side], (side, k)
    for k in ("rise_time_s", "settling_time_s", "overshoot_percent", "peak", "peak_time_s"):
        assert k in j[side]["step"], k
for k in ("gain_margin_db", "phase_crossover_rad_s", "phase_margin_deg", "gain_crossover_rad_s"):
    assert k in j["open_loop"]["margins"], k
assert "margins" not in j["closed_loop"]
assert j["routh"]["stable"] is True and j["routh"]["rhp_roots"] == 0
assert abs(j["open_loop"]["margins"]["phase_margin_deg"] - 83.9819386) < 1e-5
' "$work/out"
run analyze --pd 300,0.074
check "an unstable gain is reported with its right-half-plane roots" grep -q "not stable, 2 right-half-plane root(s)" "$work/out"
run analyze --num "1 2" --den "1 x 3"
check "a bad coefficient is refused" fails_with '\-\-den: "x" is not a finite number'
run analyze --linearize "$examples/paper_mcu.toml" --bode 1:1000:50 --bode-file "$work/bode.csv"
check "analyze --linearize compares with eq. 11" grep -q "paper's eq. 11" "$work/out"
check "--bode writes the documented columns" grep -q "^frequency_rad_s,magnitude_db,phase_deg" "$work/bode.csv"
check "--bode writes N rows" [ "$(wc -l <"$work/bode.csv")" -eq 51 ]
run c2d --num 9272 --den "1 205.5 10560 0" --ts 0.001 --method zoh --json
check "c2d prints the discrete coefficients" grep -q '"denominator"' "$work/out"
run c2d --num 1 --den "1 1" --ts 0.1 --method simpson
check "an unknown c2d method is refused" fails_with "allowed: zoh, foh, tustin, backward_euler, matched"

# experiment and identify
run experiment --freqs-hz 1:6:6 --periods 4 --settle-s 0.5 --out "$work/exp"
check "experiment writes one CSV per frequency" [ "$(ls "$work/exp" | wc -l)" -eq 6 ]
check "experiment prints the measured response" grep -q "distortion" "$work/out"
run experiment --signal multisine --freqs-hz 1:6:6 --periods 3 --settle-s 0.5 --out "$work/ms"
check "a multisine record" [ -s "$work/ms/multisine.csv" ]
# Two identify runs in one working folder, each writing its identify_bode.csv there: both
# succeed (a file's commit waits its turn for the folder's lock, held for milliseconds).
mkdir -p "$work/shared_cwd"
(cd "$work/shared_cwd" && "$bin" identify "$work/ms/multisine.csv" --order 3 --integrator \
  >/dev/null 2>"$work/cwd_err1") &
(cd "$work/shared_cwd" && "$bin" identify "$work/ms/multisine.csv" --order 3 --integrator \
  >/dev/null 2>"$work/cwd_err2") &
cwd_ok=0
for job in $(jobs -p); do wait "$job" && cwd_ok=$((cwd_ok + 1)); done
check "two identify runs in one working folder both succeed" \
  eval '[ "$cwd_ok" -eq 2 ] && [ -s "$work/shared_cwd/identify_bode.csv" ] && ! grep -q "in use" "$work/cwd_err1" "$work/cwd_err2"'
run identify "$work"/exp/*.csv --order 3 --integrator --validate "$work/ms/multisine.csv" \
  --bode-file "$work/id_bode.csv" --json
check "identify --json has its keys" python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("numerator", "denominator", "poles", "fit_percent", "validation_fit_percent"):
    assert k in j, k
assert j["denominator"][0] == 1.0 and j["denominator"][-1] == 0.0
assert j["validation_fit_percent"] > 90, j["validation_fit_percent"]
start = j["start"]  # the output-error start, whichever domain gave it
assert start["method"] in ("time", "frequency") and start["denominator"][0] == 1.0, start
assert len(start["denominator"]) == len(j["denominator"]), start
' "$work/out"
check "identify writes the Bode comparison" grep -q "^frequency_rad_s,measured_magnitude_db" "$work/id_bode.csv"
one_sine=$(ls "$work"/exp/*.csv | head -1)
run identify "$one_sine" --order 3 --integrator
check "one sine cannot fix a third-order model, in either domain: refused" \
  fails_with "cannot fix 3 coefficients: give at least 2 frequencies; the records are periodic"
printf 't_s,command_v,position_m\n0,1,0\n0.001,nan,0\n' >"$work/bad.csv"
run identify "$work/bad.csv" --order 1
check "a NaN in the data is refused with its line and column" fails_with "bad.csv:3: column command_v"
run identify "$work"/exp/sine_1hz.csv --order 3 --integrator --input u
check "a missing column is refused" fails_with 'no column "u"'

# plot
cp "$work/id_bode.csv" "$work/default/"
run plot "$work/default"
check "plot draws the signals and the Bode data" [ -s "$work/default/signals.svg" ] && [ -s "$work/default/id_bode.png" ]
check "plot writes a report" grep -q '<figure class="plot"' "$work/default/report.html"
run plot "$work/nowhere"
check "plot refuses a missing folder" fails_with "not a folder"
# A time-domain fit's Bode file has no measured lines, only its header: no figure, not a failure.
mkdir -p "$work/td" && cp "$work/id_bode.csv" "$work/td/"
run identify "$work/default/signals.csv" --order 2 --method time --bode-file "$work/td/td_bode.csv"
run plot "$work/td"
check "plot skips a Bode file without rows and draws the rest" \
  [ "$code" -eq 0 ] && [ -s "$work/td/id_bode.svg" ] && [ ! -e "$work/td/td_bode.svg" ]

# identify on a rig's records (issue 10)
# An offset on the position and on the command: the same model as without (the fit estimates each
# record's start and the command's rest value).
python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]; y = h.index("position_m"); u = h.index("command_v")
with open(sys.argv[2], "w") as f:
    f.write(",".join(h) + "\n")
    for r in rows[1:]:
        r[y] = repr(float(r[y]) + 0.01); r[u] = repr(float(r[u]) + 0.1)
        f.write(",".join(r) + "\n")
' "$work/ms/multisine.csv" "$work/ms_offset.csv"
run identify "$work/ms/multisine.csv" --order 3 --integrator --json --bode-file "$work/b1.csv"
cp "$work/out" "$work/id_plain.json"
run identify "$work/ms_offset.csv" --order 3 --integrator --json --bode-file "$work/b2.csv"
check "offsets of 10 mm and 0.1 V leave the model as it was" python3 -c '
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for k in ("numerator", "denominator"):
    for x, y in zip(a[k], b[k]):
        assert abs(x - y) <= 1e-3 * abs(x), (k, x, y)
assert b["fit_percent"] > 95, b["fit_percent"]
r = b["records"][0]
assert abs(r["removed"]["output_offset"] - 0.01) < 1e-12, r
assert abs(r["estimated_input_offset"] + 0.1) < 1e-3, r
' "$work/id_plain.json" "$work/out"
# The same record as a rig might log it: semicolons, decimal commas, time in ms, position in mm.
python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]; t = h.index("t_s"); y = h.index("position_m"); u = h.index("command_v")
with open(sys.argv[2], "w") as f:
    f.write("time [ms];valve (V);position (mm)\n")
    for r in rows[1:]:
        vals = (1e3 * float(r[t]), float(r[u]), 1e3 * float(r[y]))
        f.write(";".join(repr(v).replace(".", ",") for v in vals) + "\n")
' "$work/ms/multisine.csv" "$work/rig.csv"
run identify "$work/rig.csv" --time "time [ms]" --input valve --output position --order 3 \
  --integrator --json --bode-file "$work/b3.csv"
check "a rig CSV (;, decimal comma, ms, units in the header) gives the same model in mm" python3 -c '
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for x, y in zip(a["denominator"], b["denominator"]):
    assert abs(x - y) <= 1e-6 * abs(x) + 1e-9, (x, y)
assert abs(b["numerator"][0] / a["numerator"][0] / 1e3 - 1) < 1e-6
' "$work/id_plain.json" "$work/out"
run identify "$work/rig.csv" --time "time [ms]" --time-unit s --input valve --output position --order 3
check "a --time-unit that contradicts the header is refused" fails_with 'time-unit s contradicts the header "time \[ms\]"'
# Distortion: a linear-enough plant's multisine is close to linear; a chirp has none to report.
check "the multisine's distortion is small" python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))["records"][0]
assert r["distortion_percent"] < 1, r
' "$work/id_plain.json"
run experiment --signal chirp --freqs-hz 1,6 --duration-s 8 --out "$work/chirp"
run identify "$work/chirp/chirp.csv" --order 3 --integrator --bode-file "$work/b4.csv"
check "a chirp's distortion is not reported" grep -q "distortion not defined: the input is not periodic" "$work/out"
check "a chirp is not called nonlinear" not grep -q "visibly nonlinear" "$work/out"
# Warnings and --strict.
run identify "$work/ms/multisine.csv" --order 3 --integrator --strict --bode-file "$work/b5.csv"
check "a sound model passes --strict" [ "$code" -eq 0 ]
run identify "$work/ms/multisine.csv" --order 6 --zeros 5 --strict --bode-file "$work/b6.csv"
check "an over-parameterized model is warned about and fails --strict" \
  eval '[ "$code" -eq 2 ] && grep -q "warning: .*nearly cancel" "$work/err"'
check "its poles are in the left half-plane" python3 -c '
import re, sys
line = [l for l in open(sys.argv[1]) if l.strip().startswith("poles")][0]
reals = [float(x) for x in re.findall(r"(?:^|, )(-?[0-9.e+-]+)", line.split("poles", 1)[1].strip())]
assert all(x <= 0 for x in reals), line
' "$work/out"
# Inputs checked before the fit; the model printed before the files.
run identify "$work/ms/multisine.csv" --order 3 --integrator --validate "$work/none.csv"
check "a missing --validate file is refused before the fit" \
  eval 'fails_with "none.csv: cannot open the data file" && not grep -q "model" "$work/out"'
run identify "$work/ms/multisine.csv" --order 3 --integrator --bode-file "$work/no/such/b.csv"
check "an unwritable --bode-file is refused before the fit" \
  eval 'fails_with "the folder .*no/such does not exist" && not grep -q "model" "$work/out"'
mkdir -p "$work/a_folder"
run identify "$work/ms/multisine.csv" --order 3 --integrator --bode-file "$work/a_folder"
check "a write that fails still shows the model" eval '[ "$code" -ne 0 ] && grep -q "model" "$work/out"'
# Requests the model cannot meet.
run experiment --amplitude 12 --out "$work/amp"
check "an amplitude above the valve's 10 V is refused" fails_with "allowed: (0, 10\] V"
check "and nothing is written" not [ -e "$work/amp" ]
run experiment --freqs-hz 0.1,3 --amplitude 10 --periods 1 --settle-s 0.5 --out "$work/stop"
check "a sine run that hits an end stop gets no gain, and the command exits 2" \
  eval '[ "$code" -eq 2 ] && grep -q "0.1 *end stop" "$work/out" && grep -q "no response given for 1 run(s) that hit an end stop (sine_0.1hz)" "$work/err"'
check "the run that stayed in the stroke keeps its gain" grep -q "^ *3 *-6[0-9.]* " "$work/out"
check "both records are written" eval '[ -s "$work/stop/sine_0.1hz.csv" ] && [ -s "$work/stop/sine_3hz.csv" ]'
run experiment --freqs-hz 1,600 --out "$work/nyq"
check "a frequency above the output's Nyquist is refused" fails_with "600 Hz is not below the Nyquist frequency 500 Hz"
run identify "$work/ms/multisine.csv" --order 3 --integrator --skip-s -1
check "a negative --skip-s is refused" fails_with "skip-s -1: must be >= 0 s"

# Issue 9.4 and 11: compare and tune on the two-chamber press; tune keeps the file's family,
# gains and firmware.
run tune --max-evaluations 10 --out "$work/tuned_default.toml"
check "tune without --controller keeps the default scenario's pd" \
  eval '[ "$code" -eq 0 ] && grep -q "kind = \"pd_microcontroller\"" "$work/tuned_default.toml"'
check "tune --help documents the --controller default" \
  eval '"$bin" tune --help | grep -q "default: the scenario controller.s own family"'
printf '[controller]\nkind = "pd_microcontroller"\nfirmware = true\nkp_v_per_m = 800\n' >"$work/fw_tune.toml"
run tune "$work/fw_tune.toml" --max-evaluations 40 --json --out "$work/fw_tuned.toml"
check "tune keeps firmware = true and says so" \
  eval '[ "$code" -eq 0 ] && grep -q "^firmware = true$" "$work/fw_tuned.toml" && grep -q "firmware = true: each gain" "$work/out"'
check "tune --json says how the search ended" \
  eval 'grep -Eq "\"search_status\": \"(converged_step|evaluation_limit|roundoff_limited)\"" "$work/out"'
check "tune starts from the file's gains" \
  eval 'grep -q "\"initial_objective\"" "$work/out" && "$bin" tune "$work/fw_tune.toml" --max-evaluations 10 2>/dev/null | grep -q "kp_v_per_m (V/m) *800 "'
check "tune is silent on stderr when stderr is no terminal" [ ! -s "$work/err" ]
printf '[controller]\nkind = "sliding_mode_continuous"\noutput_limit_v = 7\n' >"$work/smc_tune.toml"
for family in pd pid; do
  run tune "$work/smc_tune.toml" --controller "$family" --max-evaluations 10 --out "$work/smc_$family.toml"
  check "tune --controller $family on a continuous sliding mode stays continuous, with its limit" \
    eval '[ "$code" -eq 0 ] && grep -q "kind = \"${family}_continuous\"" "$work/smc_$family.toml" && grep -q "^output_limit_v = 7.0$" "$work/smc_$family.toml"'
done
run tune "$examples/press_single_rod.toml" --max-evaluations 40 --json --out "$work/press_pos.toml"
cp "$work/out" "$work/press_pos.json"
check "tune runs the press cycle's position loop" \
  eval '[ "$code" -eq 0 ] && grep -q "\"kind\": \"press_cycle\"" "$work/press_pos.json" && grep -q "retracting at" "$work/press_pos.json"'
run simulate "$work/press_pos.toml" --json --out "$work/press_pos"
check "simulate on the tuned press cycle gives the metrics tune printed" same_numbers \
  "$work/press_pos.json" "$work/out" final_position_m peak_speed_m_s start_s mean_external_force_n \
  max_external_force_error_n mean_piston_force_n rhs_evaluations
run tune "$examples/press_single_rod.toml" --loop force --max-evaluations 10 --min-phase-margin-deg 40 --json --out "$work/press_force.toml"
cp "$work/out" "$work/press_force.json"
check "tune --loop force tunes the force PI" \
  eval '[ "$code" -eq 0 ] && grep -q "\"force_kp_v_per_n\"" "$work/press_force.json" && grep -q "pressing on at" "$work/press_force.json"'
run simulate "$work/press_force.toml" --json --out "$work/press_force"
check "simulate on the force-tuned press cycle gives the metrics tune printed" same_numbers \
  "$work/press_force.json" "$work/out" start_s mean_external_force_n max_external_force_error_n \
  mean_piston_force_n rhs_evaluations
check "the force-tuned file holds the tuned force gain" \
  eval "grep -q \"^force_kp_v_per_n = \$(json_number $work/press_force.json force_kp_v_per_n)\$\" $work/press_force.toml"
run tune --loop force --max-evaluations 10
check "tune --loop force on the paper's loop is refused by kind" fails_with 'loop force tunes a press cycle.s force PI'
run tune "$examples/press_single_rod.toml" --loop force --controller pid
check "tune --loop force with --controller is refused" fails_with 'controller chooses the position loop.s family'
run compare "$examples/press_single_rod.toml" --json
check "compare runs on the two-chamber press (pd, pid, smc)" \
  eval '[ "$code" -eq 0 ] && grep -q "\"controller\": \"smc\"" "$work/out" && not grep -q "\"controller\": \"fl\"" "$work/out"'
run compare "$examples/press_single_rod.toml" --controllers pd,statefb
check "compare refuses statefb on the two-chamber plant, saying why" fails_with 'statefb: the state feedback.s design'
# Issue 11.10: one range syntax, LO:HI:N, with the unit in the option (or its help).
run analyze --bode 0:10:5 --bode-file "$work/b0.csv"
check "a Bode range from 0 is refused with the form and the rule" \
  fails_with "bode 0:10:5: write LO:HI:N, N values from LO to HI in equal ratios, 0 < LO < HI,"
run analyze --bode 1:1000:4 --bode-file "$work/b4.csv"
check "--bode LO:HI:N is logspace in rad/s" \
  eval '[ "$(cut -d, -f1 "$work/b4.csv" | sed 1d | tr "\n" " ")" = "1 10 100 1000 " ]'
run experiment --freqs 1:1:3 --periods 1 --settle-s 0.2 --out "$work/old_freqs"
check "the old --freqs START:STEP:STOP still runs, warned of with its LO:HI:N" \
  eval '[ "$code" -eq 0 ] && grep -q "write --freqs-hz 1:3:3 (LO:HI:N, in Hz" "$work/err" && [ "$(ls "$work/old_freqs" | wc -l)" -eq 3 ]'
run experiment --freqs-hz 1:3:5 --periods 1 --settle-s 0.2 --out "$work/new_freqs"
check "--freqs-hz 1:3:5 runs 1, 1.5, 2, 2.5 and 3 Hz" \
  eval '[ "$code" -eq 0 ] && [ "$(grep -cE "^ +(1|1.5|2|2.5|3) " "$work/out")" -eq 5 ]'
run experiment --freqs 1:0.5:3 --freqs-hz 1:3:5 --out "$work/both_freqs"
check "--freqs and --freqs-hz together are refused" eval '[ "$code" -ne 0 ] && [ ! -e "$work/both_freqs" ]'

# Issue 11.11: progress on a terminal only, and never with --quiet.
tty_sweep() {  # the sweep under a pseudo-terminal; its stdout and stderr both in $work/tty.txt
  script -qec "'$bin' sweep --vary plant.mass_kg=5:20:3000 --jobs 1 --plot none --out '$work/tty_sweep' $*" \
    /dev/null >"$work/tty.txt" 2>&1
}
if command -v script >/dev/null; then
  tty_sweep
  check "a sweep on a terminal shows its progress, rewritten in place" \
    eval 'grep -aq "sweep: [0-9]*/3000 runs ([0-9]* %)" "$work/tty.txt" && [ "$(grep -ao "/3000 runs (" "$work/tty.txt" | wc -l)" -ge 2 ]'
  check "the progress line is erased before the summary" \
    eval 'grep -aq "$(printf "\r\033\\[K")hydroservo sweep: 3000 run(s)" "$work/tty.txt"'
  tty_sweep --quiet
  check "--quiet shows no progress on a terminal" \
    eval 'grep -aq "hydroservo sweep: 3000 run(s)" "$work/tty.txt" && not grep -aq "runs (" "$work/tty.txt"'
fi
if command -v script >/dev/null; then
  script -qec "'$bin' identify '$work'/exp/sine_1hz.csv '$work'/exp/sine_2hz.csv '$work'/exp/sine_3hz.csv --order 1:4 --bode-file '$work/tty_bode.csv'" \
    /dev/null >"$work/tty.txt" 2>&1
  check "identify on a terminal shows which order it is fitting, then erases the line" \
    eval 'grep -aq "identify: fitting order [1-4] ([1-4] of 4)" "$work/tty.txt" && grep -aq "$(printf "\r\033\\[K")" "$work/tty.txt"'
fi
run identify "$work"/exp/sine_1hz.csv --progress --quiet --bode-file "$work/refused_bode.csv"
check "identify --progress and --quiet are refused together" fails_with "excludes"
run identify "$work"/exp/sine_1hz.csv "$work"/exp/sine_2hz.csv --order 1:2 --progress=1 \
  --bode-file "$work/progress_bode.csv"
check "identify --progress=1 runs, its lines (if the fit outlasts a second) whole ones" \
  eval '[ "$code" -eq 0 ] && not grep -q "$(printf "\r")" "$work/err"'
run sweep --vary plant.mass_kg=5:20:3000 --jobs 1 --plot none --out "$work/pipe_sweep"
check "no progress when stderr is not a terminal (CI, a pipe)" eval '[ "$code" -eq 0 ] && [ ! -s "$work/err" ]'

finish "cli identify"
