#!/usr/bin/env bash
# The hydroservo command as a user runs it, one part of four (tests/cli/lib.sh has the rest):
# the default run, bad input, params, bench, sweep, compare and every
# subcommand's --help.
#   simulate_test.sh HYDROSERVO EXAMPLES_DIR
# shellcheck source=tests/cli/lib.sh
source "$(dirname "$0")/lib.sh" "$@"

run simulate --out "$work/default"
check "default run succeeds" [ "$code" -eq 0 ]
check "default run prints the rise time" grep -q "rise time (10-90 %)" "$work/out"
check "signals.csv has the documented header" grep -q \
  "^t_s,reference_m,position_m,velocity_m_s,load_pressure_pa,spool_position_m,spool_velocity_m_s,command_v,load_flow_m3_s$" \
  "$work/default/signals.csv"
check "signals.csv has 1001 rows" [ "$(wc -l <"$work/default/signals.csv")" -eq 1002 ]
for key in rise_time_s settling_time_s overshoot_percent steady_state_error_m peak_speed_m_s \
  max_abs_load_pressure_pa rhs_evaluations; do
  check "metrics.json has $key" grep -q "\"$key\"" "$work/default/metrics.json"
done
check "the summary has the energy balance's two lines" eval 'grep -q "^  energy  *pump [0-9.]* J: relief 0, valve" "$work/out" && grep -q "efficiency [0-9.]* % (load / energy put in), balance residual" "$work/out"'
check "metrics.json's energy closes to 1e-6 of the pump's work" python3 -c "import json,sys; e = json.load(open(sys.argv[1]))['energy']; sys.exit(not (e['pump_work_j'] > 0 and abs(e['balance_residual_j']) <= 1e-6 * e['pump_work_j']))" "$work/default/metrics.json"

run simulate "$examples/paper_mcu.toml" --out "$work/mcu" --json
check "--json prints metrics.json" cmp -s "$work/out" "$work/mcu/metrics.json"
check "the paper_mcu example is the default run" cmp -s "$work/mcu/signals.csv" "$work/default/signals.csv"

# A user's own scenario with one parameter changed.
cat >"$work/heavy.toml" <<'TOML'
[plant]
mass_kg = 50
TOML
run simulate "$work/heavy.toml" --out "$work/heavy" --json
check "own scenario runs" [ "$code" -eq 0 ]
check "own scenario changes the result" not cmp -s "$work/heavy/signals.csv" "$work/default/signals.csv"

# Bad input: clear message, non-zero exit, the previous good output untouched.
cp "$work/default/signals.csv" "$work/good.csv"
printf '[plant]\nmass_kg = -1\n' >"$work/negative.toml"
run simulate "$work/negative.toml" --out "$work/default"
check "negative mass is refused" fails_with "negative.toml:2:11: \[plant\] mass_kg: parameter mass_kg = -1 kg violates the rule > 0"
check "a failed run leaves the previous output" cmp -s "$work/good.csv" "$work/default/signals.csv"
printf '[plant]\nmass = 9\n' >"$work/unknown.toml"
run simulate "$work/unknown.toml"
check "unknown key is refused" fails_with 'unknown.toml:2:1: unknown key "mass" in \[plant\]'
printf '[plant\n' >"$work/malformed.toml"
run simulate "$work/malformed.toml"
check "malformed TOML is refused" fails_with "malformed.toml:1:.*malformed TOML"
run simulate "$work/does-not-exist.toml"
check "missing file is refused" fails_with "does-not-exist.toml: cannot open the scenario file"
printf '[controller]\nkind = "pd_continuous"\n[solver]\nmethod = "rk4"\nfixed_step_s = 5e-3\n[simulation]\noutput_step_s = 0.01\n' >"$work/diverges.toml"
run simulate "$work/diverges.toml" --out "$work/diverged"
check "a diverging run stops with the time and the state" fails_with "simulation stopped at t = .* s: .*(state: position_m"
check "a diverging run writes nothing" [ ! -e "$work/diverged/signals.csv" ]
check "an rk4 divergence names rk4's step" fails_with 'fixed_step_s too long for the dynamics (shorten it, or use method = "auto")'
printf '[plant]\nmass_kg = 1e-6\n[solver]\nmethod = "dopri5"\nmax_steps = 2000\n' >"$work/stiff_dopri5.toml"
run simulate "$work/stiff_dopri5.toml" --out "$work/stiff_dopri5"
check "dopri5 held to its stability limit is told to use rosenbrock" fails_with 'max_steps = 2000 .*method = "rosenbrock" takes far fewer steps there'
check "a run at max_steps is told it may be just long" fails_with 'raise \[solver\] max_steps'
printf '[plant]\nmass_kg = 1e-6\n[simulation]\nduration_s = 0.2\n' >"$work/stiff_auto.toml"
run simulate "$work/stiff_auto.toml" --out "$work/stiff_auto"
check "auto runs rosenbrock on a stiff plant under a sampled controller" \
  grep -q "auto chose rosenbrock: stiffness index .* > 8" "$work/out"
check "a rosenbrock run's metrics.json counts its Jacobians" grep -q '"jacobian_evaluations"' "$work/stiff_auto/metrics.json"
printf '[plant]\nmass_kg = 1e-6\n[controller]\nkind = "pd_continuous"\n[simulation]\nduration_s = 0.2\n' >"$work/stiff_continuous.toml"
run simulate "$work/stiff_continuous.toml" --out "$work/stiff_continuous"
check "auto runs rosenbrock on a stiff plant under a continuous controller" \
  grep -q "auto chose rosenbrock: stiffness index .* > 8" "$work/out"
printf '[plant]\nvalve_natural_frequency_rad_s = 102760\n[simulation]\nduration_s = 0.2\n' >"$work/fast_valve.toml"
run simulate "$work/fast_valve.toml" --out "$work/fast_valve"
check "a valve far faster than the hydraulics runs" [ "$code" -eq 0 ]
check "a valve far faster than the hydraulics runs dopri5 with the spool in closed form" \
  grep -q "auto chose dopri5 with the spool in closed form: stiffness index 103 .*, 0.621 without the spool" "$work/out"
check "metrics.json says the spool ran in closed form" grep -q '"spool_in_closed_form": true' "$work/fast_valve/metrics.json"
check "the default run's metrics.json has no closed-form key" not grep -q spool_in_closed_form "$work/default/metrics.json"
printf '[plant]\nvalve_natural_frequency_rad_s = 1e5\nvalve_damping_ratio = 100\n[solver]\nmethod = "rk4"\nfixed_step_s = 5e-7\n' >"$work/rk4_spool.toml"
run simulate "$work/rk4_spool.toml" --out "$work/rk4_spool"
check "rk4 beyond the spool's stability limit is refused" fails_with 'rk4_spool.toml: \[solver\] fixed_step_s: rk4 steps of 5e-07 s exceed its stability limit on the spool'
check "an rk4 refusal writes nothing" [ ! -e "$work/rk4_spool/signals.csv" ]
run sweep --vary plant.valve_natural_frequency_rad_s=102.76,102760 --plot none --out "$work/sweep_valve"
check "a sweep's solver column names the closed-form spool" grep -q ',dopri5+spool,' "$work/sweep_valve/sweep.csv"
check "a sweep's solver column names plain dopri5" grep -q ',dopri5,' "$work/sweep_valve/sweep.csv"
run sweep --vary plant.valve_natural_frequency_rad_s=102760 --plot none --json --out "$work/sweep_valve_json"
check "sweep --json rows name the solver and its steps" grep -q '"solver": "dopri5+spool"' "$work/out"
check "sweep --json rows give the steps" grep -q '"steps": [0-9]' "$work/out"
check "sweep --json rows hold every metric sweep.csv has, with the same values" python3 -c '
import csv, json, math, sys
rows = json.load(open(sys.argv[1]))
table = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == len(table) == 1
for key, cell in table[0].items():
    if key in ("run", "error"):
        continue
    value = rows[0][key]
    assert (cell == "") == (value is None), (key, cell, value)
    if cell and key not in ("solver", "verdict", "press_verdict"):
        assert math.isclose(float(cell), float(value), rel_tol=1e-15), (key, cell, value)
' "$work/out" "$work/sweep_valve_json/sweep.csv"
printf '[plant]\nvalve_damping_ratio = -1\n' >"$work/ratio.toml"
run simulate "$work/ratio.toml"
check "a ratio's violation prints no unit 1" fails_with 'valve_damping_ratio = -1 violates the rule in (0, 1e+06\]'
printf '[plant]\nvalve_natural_frequency_rad_s = 1e20\n' >"$work/valve_1e20.toml"
run simulate "$work/valve_1e20.toml"
check "a valve frequency past the rule is refused at its line" fails_with 'valve_1e20.toml:2:.*valve_natural_frequency_rad_s = 1e+20 rad/s violates the rule in (0, 1e+08\]'
run sweep --monte-carlo 3 --spread plant.viscous_friction_n_s_per_m=0.1 --out "$work/zero_spread"
check "a relative spread around a nominal of 0 is refused" fails_with "is 0 in default scenario, and a relative spread around 0 draws only 0"
run simulate --out "$work/held_ref"
run identify "$work/held_ref/signals.csv" --input reference_m --output position_m --order 3 --bode-file "$work/held_ref/bode.csv"
check "identify refuses an input that never changes (a reference held from t = 0)" fails_with "the input is constant over the record, so the records do not excite the model"
run params --set nope
check "unknown parameter set is refused" fails_with "allowed: paper-5.2, paper-table1"
run simulate --bogus-flag
check "unknown option is refused" [ "$code" -ne 0 ]

# params
run params --json
check "params --json has the derived constants" grep -q '"hydraulic_natural_frequency_rad_s": 608.19' "$work/out"
run params --set paper-table1
check "params prints the Table 1 bulk modulus" grep -q "bulk_modulus_pa .* 7.6e+08" "$work/out"
run params --file "$examples/paper_continuous.toml" --json
check "params --file reads a scenario's plant" grep -q '"mass_kg": 9.19' "$work/out"

# bench
run bench --repeat 3 --json
check "bench --json has its keys" grep -q '"rhs_evals_per_simulated_s"' "$work/out"

# sweep
run sweep --vary plant.mass_kg=5,20 --vary controller.kp_v_per_m=500:1500:3 --out "$work/sweep"
check "sweep writes one row per run" [ "$(wc -l <"$work/sweep/sweep.csv")" -eq 7 ]
check "sweep plots a summary by default" [ -s "$work/sweep/sweep_summary.png" ]
check "sweep draws no responses by default" [ ! -e "$work/sweep/sweep_responses.png" ]
run sweep --vary plant.mass_kg=5,20 --plot all --out "$work/sweep_all"
check "sweep --plot all draws the responses" [ -s "$work/sweep_all/sweep_responses.png" ]
for k in 1 2 3; do
  run sweep --vary plant.mass_kg=5,20 --vary controller.kp_v_per_m=500:1500:3 --shard $k/3 --jobs 1 --out "$work/shard$k"
done
run sweep --merge "$work/shard1" "$work/shard2" "$work/shard3" --out "$work/merged"
check "merged shards equal the single run byte for byte" cmp -s "$work/merged/sweep.csv" "$work/sweep/sweep.csv"
run sweep --merge "$work/shard1" "$work/shard3" --out "$work/merged_part"
check "a merge with a shard missing is refused" fails_with "shard(s) 2/3 are missing"
check "a refused merge leaves no folder" [ ! -e "$work/merged_part" ]
run sweep --vary plant.mass_kg=5,30 --shard 2/3 --jobs 1 --out "$work/other2"
run sweep --merge "$work/shard1" "$work/other2" "$work/shard3" --out "$work/merged_mixed"
check "a merge of different sweeps is refused" fails_with "shards of different sweeps"
check "a refused mixed merge leaves no folder" [ ! -e "$work/merged_mixed" ]
run sweep --vary plant.mass_kg=abc
check "a bad sweep value is refused" fails_with '"abc" is not a finite number'
run sweep --vary plant.mas_kg=5,10 --out "$work/typo"
check "a misspelt sweep key is refused before any run" fails_with 'unknown key "mas_kg" in \[plant\]'
check "a refused sweep writes no table" [ ! -e "$work/typo/sweep.csv" ]
run sweep --vary plant.mass_kg=5,-1 --plot none --out "$work/neg_mass"
check "a swept value outside its rule is refused naming the key, with no line of a file it is not in" \
  fails_with "default scenario: \[plant\] mass_kg: parameter mass_kg = -1 kg violates the rule > 0"
run sweep --vary plant.mass_kg=5,9 --plot none --out "$work/solver_col"
check "sweep.csv names the solver that ran" \
  eval '[ "$(cut -d, -f14 "$work/solver_col/sweep.csv" | sort -u | tr "\n" " ")" = "dopri5 solver " ]'
printf '[simulation]\nduration_s = 0.05\n' >"$work/short.toml"
run sweep "$work/short.toml" --monte-carlo 40 --spread plant.mass_kg=1.0 --out "$work/mc_fail"
check "a sweep with failed runs exits non-zero and says where the reasons are" \
  fails_with "run(s) failed; the reasons are in the error column of $work/mc_fail/sweep.csv"
check "a sweep with failed runs still writes its whole table" [ "$(wc -l <"$work/mc_fail/sweep.csv")" -eq 41 ]
for bad in a/b 99999999999/99999999999 1/2/3 1.5/2 3/2 0/2; do
  run sweep --vary plant.mass_kg=5,10 --shard "$bad" --out "$work/bad_shard"
  check "--shard $bad is refused with the rule" fails_with "--shard $bad: write K/N with whole numbers"
done
run sweep --vary controller.delay_samples=0,1 --plot none --out "$work/int_key"
check "sweep sets an integer key the scenario does not set" [ "$code" -eq 0 ]
run sweep --vary plant.mass_kg=1,2 --vary plant.mass_kg=3,4 --out "$work/twice"
check "a key varied twice is refused" fails_with "plant.mass_kg is varied twice"
head -n -1 "$work/shard2/sweep.csv" >"$work/shard2/cut" && mv "$work/shard2/cut" "$work/shard2/sweep.csv"
run sweep --merge "$work/shard1" "$work/shard2" "$work/shard3" --out "$work/merged_cut"
check "a merge of a shard with a row missing is refused" fails_with "shard2/sweep.csv holds 1 run(s) but its sweep.json says 2"
run sweep --merge "$work/mc_fail" --out "$work/merged_fail"
check "a merge of failed runs exits non-zero" fails_with "run(s) failed; the reasons are in the error column"
run sweep --vary plant.mass_kg=5,10 --plot all --out "$work/stale"
run sweep --vary plant.mass_kg=5,10 --plot none --out "$work/stale"
check "a sweep leaves no figure of an earlier study" [ ! -e "$work/stale/sweep_responses.png" ]
run simulate /tmp
check "a folder as the scenario is refused" fails_with "/tmp: is a folder, not a scenario file"
: >"$work/empty.toml"
run simulate "$work/empty.toml"
check "an empty scenario file is refused" fails_with "the file holds no table or key"
printf '[initial]\nspool_position_m = 0.001\n' >"$work/spool.toml"
run simulate "$work/spool.toml"
check "an initial spool beyond its stop is refused" fails_with "spool_position_m = 0.001 lies outside the spool's stops"
run analyze --num 1 --den "1 1 1 1" --json
check "a pole pair on the imaginary axis is not stable" python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert j["open_loop"]["stable"] is False and j["open_loop"]["step"]["bounded"] is False, j["open_loop"]
' "$work/out"
run params --spool-position-m 1 --load-pressure-pa 0
check "params refuses a spool beyond its stops" fails_with "spool position 1 m must lie within the stops"
run experiment --freqs-hz 2 --periods 1 --out "$work/one_period"
check "a sine test of one period runs" [ "$code" -eq 0 ]
: >"$work/a_file"
run reproduce --out "$work/a_file"
check "reproduce into a file says so" fails_with "a_file: cannot create the output folder"
run --version
check "--version answers with the version" grep -q "^hydroservo [0-9]*\.[0-9]*\.[0-9]*$" "$work/out"
run sweep --vary plant.mass_kg=5,abc
check "a bad sweep value gets no polynomial hint" not grep -q "highest power first" "$work/err"
run sweep --vary plant.mass_kg=5:10:1000001
check "an over-long LO:HI:N says the limits" fails_with "LO:HI:N, N values from LO to HI with a whole N from 2 to 1000000"

# compare and the controller kinds
run compare --controllers pd,pid,smc --json
check "compare --json has its keys" python3 -c '
import json, sys
rows = json.load(open(sys.argv[1]))
assert [r["controller"] for r in rows] == ["pd", "pid", "smc"]
for r in rows:
    for k in ("rise_time_s", "settling_time_s", "overshoot_percent", "steady_state_error_m",
              "rms_tracking_error_m", "max_tracking_error_m", "max_abs_load_pressure_pa"):
        assert k in r, k
assert rows[2]["rms_tracking_error_m"] < rows[0]["rms_tracking_error_m"] / 5
' "$work/out"
run compare --controllers pd,lqr
check "an unknown controller is refused" fails_with 'allowed: pd, pid, statefb, smc, fl'
printf '[controller]\nkind = "pid_microcontroller"\nanti_windup = "sometimes"\n' >"$work/aw.toml"
run simulate "$work/aw.toml"
check "a bad anti-windup is refused" fails_with 'aw.toml:3:15: \[controller\] anti_windup'
printf '[controller]\nfirmware = true\n' >"$work/fw.toml"
run simulate "$work/fw.toml" --out "$work/fw"
check "the firmware runs in the loop" [ "$code" -eq 0 ]
# Issue 13: the firmware's fixed-point law, not the float law, ran. The same loop with the float PD
# is the default run; the firmware's quantized gains and integer arithmetic must move the position
# (a zero difference means the float law ran), by less than one ADC count (0.2 m / 1023), the
# closed-loop bound README.md states (it moves by about 0.02 mm).
max_abs_diff() { # max_abs_diff A.csv B.csv COLUMN: the largest |a - b| of that column
  paste -d, "$1" "$2" | awk -F, -v name="$3" '
    NR == 1 { for (i = 1; i <= NF / 2; ++i) if ($i == name) col = i; half = NF / 2; next }
    { d = $col - $(col + half); if (d < 0) d = -d; if (d > m) m = d }
    END { if (!col) exit 1; printf "%.9g\n", m }'
}
fw_diff=$(max_abs_diff "$work/fw/signals.csv" "$work/good.csv" position_m)
check "the firmware's position differs from the float PD's" awk -v d="$fw_diff" 'BEGIN { exit !(d > 0) }'
check "by less than one ADC count" awk -v d="$fw_diff" 'BEGIN { exit !(d < 0.2 / 1023) }'

run tune --controller pd --max-evaluations 30 --json
check "tune --json has the gains and margins" grep -q '"phase_margin_deg"' "$work/out"

# Issue 11.10: time stamps print as the grid's decimals (0.938, not 0.9380000000000001).
check "signals.csv times are the grid's decimals" \
  eval '[ "$(cut -d, -f1 "$work/default/signals.csv" | sed 1d | awk "{ if (\$1 != sprintf(\"%.3f\", (NR - 1) / 1000) + 0 || length(\$1) > 5) n++ } END { print n + 0 }")" = 0 ]'

# Issue 32.9: signals.csv streams to disk as the run makes its rows, only the metrics' columns held:
# 1e6 rows of the paper's plant (92 MB of CSV) peaked at 260 MB when the log and its text were held
# whole, 51 MB streamed. ASan's shadow and quarantine would measure themselves. --progress=1 prints
# a line a second on stderr, a file here, and a last one at the end; none without it.
printf '[simulation]\nduration_s = 100.0\noutput_step_s = 1e-4\n' >"$work/million_rows.toml"
/usr/bin/time -f '%M' -o "$work/peak_kib" "$bin" simulate "$work/million_rows.toml" --progress=1 \
  --out "$work/million_rows" >/dev/null 2>"$work/progress_err"
check "a run of 1e6 rows writes them all" [ "$(wc -l <"$work/million_rows/signals.csv")" -eq 1000002 ]
if ! ldd "$bin" | grep -q libasan; then
  check "and peaks below 120 MiB of resident memory" [ "$(cat "$work/peak_kib")" -lt $((120 * 1024)) ]
fi
# The lines a second come only from a run longer than a second (this one takes 0.8 s to 5 s): the
# last line comes always.
check "--progress=1 prints lines of time, rows and rate to a redirected stderr, and the last" \
  eval 'grep -Eq "^simulate: t = 100 of 100 s, 1000001 rows \(100 %\), [0-9.]+ rows/s, [0-9]+ s\$" "$work/progress_err" &&
    ! grep -Ev "^simulate: t = [0-9.e+]+ of 100 s, [0-9]+ rows \([0-9]+ %\), [0-9.]+ rows/s, [0-9]+ s(, about .* left)?\$" "$work/progress_err"' 
check "as whole lines, not a terminal's line rewritten in place" not grep -q $'\r' "$work/progress_err"
rm -rf "$work/million_rows"
printf '[simulation]\nduration_s = 30.0\noutput_step_s = 1e-4\n' >"$work/long_run.toml"
run simulate "$work/long_run.toml" --out "$work/long_run"
check "without --progress a redirected stderr gets no progress" not grep -q "simulate:" "$work/err"
run simulate --progress --quiet --out "$work/long_run"
check "--progress and --quiet are refused together" fails_with "excludes"
rm -rf "$work/long_run"

# Every subcommand's --help ends with an example, and the short examples run as written.
"$bin" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF { print $1 }' >"$work/commands.txt"
check "the subcommands are listed" [ "$(wc -l <"$work/commands.txt")" -ge 13 ]
while read -r command; do
  run "$command" --help
  check "$command --help ends with an example of $command" \
    eval 'grep -q "^Examples\?:$" "$work/out" && grep -q "^  hydroservo $command " "$work/out"'
done <"$work/commands.txt"
run analyze --help
check "analyze --help gives --pd's units for both plants" \
  eval 'tr -s " \n" " " <"$work/out" | grep -q "V/cm and V s/cm on paper-eq11 .* V/m and V s/m with --linearize"'
mkdir -p "$work/ex" && ln -s "$examples" "$work/ex/examples"
for command in params simulate bench analyze c2d experiment identify plot sweep firmware; do
  "$bin" "$command" --help | sed -n 's/^  hydroservo //p' >"$work/ex/lines.txt"
  while read -r line; do
    # shellcheck disable=SC2086  # the example's words, split as a shell would
    (cd "$work/ex" && eval "\"\$bin\" $line" >/dev/null 2>"$work/ex/err")
    check "the example runs: hydroservo $line" [ $? -eq 0 ]
  done <"$work/ex/lines.txt"
done

finish "cli simulate"
