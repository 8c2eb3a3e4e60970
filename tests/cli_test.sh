#!/usr/bin/env bash
# The hydroservo command as a user runs it: good runs write their files, bad input fails with a
# message that names the file, line and key, and never damages a previous good result.
#   cli_test.sh HYDROSERVO EXAMPLES_DIR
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
run identify "$work"/exp/*.csv --order 3 --integrator --validate "$work/ms/multisine.csv" \
  --bode-file "$work/id_bode.csv" --json
check "identify --json has its keys" python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("numerator", "denominator", "poles", "fit_percent", "validation_fit_percent"):
    assert k in j, k
assert j["denominator"][0] == 1.0 and j["denominator"][-1] == 0.0
assert j["validation_fit_percent"] > 90, j["validation_fit_percent"]
' "$work/out"
check "identify writes the Bode comparison" grep -q "^frequency_rad_s,measured_magnitude_db" "$work/id_bode.csv"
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

# Issue 10: a floor the search cannot meet is infeasible, not "converged"; margins are true ones.
run tune --controller pd --min-gain-margin-db 60
check "tune refuses a result below its gain margin floor" fails_with "no feasible gains: gain margin .* dB is below the floor 60 dB"
check "tune prints a finite phase margin" grep -q "phase [0-9.]* deg at [0-9.]* rad/s" "$work/out"
check "an infeasible tune does not say it converged" not grep -q "converged" "$work/out"

# A new user's open-loop chirp on a single-rod cylinder drifted into the end stop in silence.
printf '[plant]\nkind = "two_chamber"\n' >"$work/single_rod.toml"
run experiment "$work/single_rod.toml" --signal chirp --freqs-hz 0.5:30:2 --duration-s 10 --amplitude 2 --out "$work/chirp_drift"
check "experiment warns of an open-loop record that drifts" grep -q "warning: experiment chirp: the piston drifted +.* mm in open loop .*--hold-kp" "$work/err"
run experiment --out "$work/sine_quiet"
check "and not of the paper's sine tests" not grep -q "warning" "$work/err"

printf '[controller]\nkind = "pid_microcontroller"\nki_v_per_m_s = 0\n' >"$work/pid_ki0.toml"
run tune "$work/pid_ki0.toml"
check "a PID started at Ki = 0 is refused with the way on" fails_with "a PID started with Ki = 0 is a PD: --controller pd tunes Kp and Kd alone"

printf '[plant]\nkind = "two_chamber"\nsupply_pressure_pa = 210\n[initial]\ncap_pressure_pa = 1e6\n' >"$work/supply_bar.toml"
run simulate "$work/supply_bar.toml" --out "$work/supply_bar"
check "an initial pressure above a supply typed in bar names the likely slip" fails_with "outside \[cavitation_pressure_pa, supply_pressure_pa\] = \[-100000, 210\] Pa; and \[plant\] supply_pressure_pa = 210 Pa is below 100000 Pa.*bar or MPa typed as Pa"

printf '[controller]\nkind = "pd_microcontroller"\ndac_bits = 12\nfirmware = true\n' >"$work/fw_pwm12.toml"
run simulate "$work/fw_pwm12.toml" --out "$work/fw_pwm12"
check "a PWM wider than the firmware's is refused at dac_bits" fails_with "fw_pwm12.toml:3:12: \[controller\] dac_bits = 12 with firmware = true: the firmware's PWM output takes at most 11 bits"

printf '[plant]\nkind = "two_chamber"\nsupply_pressure_pa = 160\n' >"$work/tune_bar.toml"
run tune "$work/tune_bar.toml"
check "tune warns of a supply typed in bar before the search" grep -q "warning: \[plant\] supply_pressure_pa = 160 Pa is below 100000 Pa.*bar or MPa typed as Pa" "$work/err"

# Issue 25.3: tune checks the nonlinear loop by simulation before it says it converged.
printf '[plant]\nhalf_stroke_m = 0.5\n[sensor]\nadc_bits = 8\n' >"$work/coarse_adc.toml"
run tune "$work/coarse_adc.toml" --out "$work/coarse_tuned.toml"
check "tune refuses gains whose loop limit-cycles in simulation" fails_with "no feasible gains: by simulation, with the tuned gains the scenario's step ends in a sustained oscillation of .* mm at .* Hz; within two steps of the position ADC"
check "and writes no tuned file" [ ! -e "$work/coarse_tuned.toml" ]
run tune --max-evaluations 30
check "tune says what it simulated" grep -q "checked by simulation: the tuned gains and every gain x1.41 .*: no sustained oscillation" "$work/out"
check "tune prints the least damped closed-loop pole" grep -q "least damped closed-loop pole: damping ratio 0\.[0-9]* at" "$work/out"

# Issue 10: margins are the open loop's only; a monotone step peaks at its final value.
run analyze --pd 10,0.074 --json
check "analyze --json has no closed-loop margins, a monotone peak at infinity" python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert "margins" not in j["closed_loop"]
s = j["closed_loop"]["step"]
assert abs(s["peak"] - 1.0) < 1e-12 and s["peak_time_s"] is None, s
' "$work/out"
run analyze --pd 10,0.074
check "analyze prints no closed-loop margins" [ "$(grep -c "^  margins" "$work/out")" -eq 1 ]
check "analyze says a monotone peak is the final value" grep -q "peak 1 (the final value, approached as t -> inf)" "$work/out"
run analyze --pd 1,0
check "analyze finds the phase margin below 1 rad/s" grep -q "phase 89.0211 deg at 0.877966 rad/s" "$work/out"
run analyze --num 100 --den "1 100 0"
check "analyze finds the phase margin at 1 rad/s" grep -q "phase 89.4271 deg at 0.99995 rad/s" "$work/out"
run analyze --place 0,10
check "analyze refuses a zero damping ratio" fails_with "\-\-place: damping ratio ZETA = 0 is not allowed; it must be > 0"
run analyze --place 0.7,-5
check "analyze refuses a negative natural frequency" fails_with "\-\-place: natural frequency WN = -5 rad/s is not allowed; it must be > 0"
check "a refused analyze prints nothing" [ ! -s "$work/out" ]

# Issue 10: the force the plant reaches against a blocked piston, beside P_s A (2.48 MPa, 596 N
# for paper-5.2: C_tm P = C_0 x_v,max sqrt(P_s - P) solved as a quadratic gives 2.4822 MPa).
run params
check "params prints the blocked-piston pressure" grep -q "blocked_piston_load_pressure_pa .* 2.48[0-9]*e+06 Pa" "$work/out"
check "params prints the blocked-piston force" grep -q "blocked_piston_force_n .* 595.[0-9]* N" "$work/out"
run params --json
check "params --json has the blocked-piston force" grep -q '"blocked_piston_force_n": 595.5' "$work/out"

# Issue 12: the verdicts `reproduce` writes are the golden table's (numbers are compared with their
# tolerance by src/report/test/reproduction_test.cc).
run reproduce --out "$work/rep"
check "reproduce succeeds" [ "$code" -eq 0 ]
check "reproduction.json has the golden verdicts" cmp -s <(grep '"agreement"' "$work/rep/reproduction.json") \
  <(grep '"agreement"' "$examples/../tests/golden/reproduction.json")
check "reproduction.json carries the unrounded values" grep -q '"rise_time_microcontroller_s": 0.3' \
  "$work/rep/reproduction.json"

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
run experiment --freqs-hz 1,600 --out "$work/nyq"
check "a frequency above the output's Nyquist is refused" fails_with "600 Hz is not below the Nyquist frequency 500 Hz"
run identify "$work/ms/multisine.csv" --order 3 --integrator --skip-s -1
check "a negative --skip-s is refused" fails_with "skip-s -1: must be >= 0 s"

# The two-chamber plant: keys of one kind are refused on the other, with the file, line and rule.
tc() { printf '[plant]\nkind = "two_chamber"\n%b' "$1" >"$work/tc.toml"; run simulate "$work/tc.toml" --out "$work/tc"; }
printf '[plant]\ncap_area_m2 = 1e-3\n' >"$work/tc.toml"
run simulate "$work/tc.toml" --out "$work/tc"
check "a single-rod key on the paper's plant names the kind it belongs to" \
  fails_with 'tc.toml:2:15: \[plant\] cap_area_m2: is a key of the two_chamber plant'
tc 'piston_area_m2 = 1e-3\n'
check "and the paper's key on the two-chamber plant" \
  fails_with 'tc.toml:3:18: \[plant\] piston_area_m2: is a key of the load_pressure plant'
tc 'cap_dead_volume_m3 = 0\n'
check "a dead volume of 0 is refused" fails_with 'cap_dead_volume_m3 = 0 m\^3 violates the rule > 0'
tc 'rod_side_area_m2 = 2e-3\n'
check "a rod side larger than the cap is refused" \
  fails_with 'rod_side_area_m2 = 0.002 m\^2 violates the rule rod_side_area_m2 <= cap_area_m2'
tc 'lap_pa_m = 6e-4\n'
check "a lap beyond the spool stroke is refused" fails_with 'tc.toml:3:12: .*lap_pa_m. < max_spool_position_m = 0.0005 m'
tc '[external_force]\nkind = "workpiece"\nworkpiece_position_m = 0.2\n'
check "a workpiece outside the stroke is refused at its line" \
  fails_with 'tc.toml:5:24: \[external_force\] workpiece_position_m .*inside the stroke'
check "and nothing is written" not [ -e "$work/tc" ]
tc '[controller]\nkind = "feedback_linearization_microcontroller"\n'
check "a controller the plant cannot run is refused at its kind" \
  fails_with 'tc.toml:4:8: \[controller\] kind: .*needs \[plant\] kind = "load_pressure"'
tc '[initial]\ncap_pressure_pa = 2e6\nrod_pressure_pa = 3e6\n'
check "a two-chamber run exits 0" [ "$code" -eq 0 ]
check "its signals carry both chamber pressures, the forces, the edge flows, the friction and the stops" \
  grep -q '^t_s,reference_m,position_m,velocity_m_s,cap_pressure_pa,rod_pressure_pa,spool_position_m,spool_velocity_m_s,command_v,piston_force_n,external_force_n,load_pressure_pa,q_pa_m3_s,q_at_m3_s,q_pb_m3_s,q_bt_m3_s,friction_force_n,end_stop_force_n$' "$work/tc/signals.csv"
run params --kind two_chamber
check "params prints the two-chamber plant's derived quantities" \
  grep -q 'hydraulic_natural_frequency_min_rad_s' "$work/out"

run sweep "$work/tc.toml" --monte-carlo 3 --spread plant.cap_dead_volume_m3=0.1 --out "$work/tc_sweep"
check "a sweep spreads a two-chamber key around its value" \
  eval '[ "$code" -eq 0 ] && [ "$(wc -l <"$work/tc_sweep/sweep.csv")" -eq 4 ]'

# The single-rod press under the press cycle: it runs, writes the chamber signals, and prints no
# tracking error against a reference it follows on the approach alone.
run simulate "$examples/press_single_rod.toml" --out "$work/press"
check "the press example runs" [ "$code" -eq 0 ]
check "its signals hold the chamber pressures and the forces" \
  eval 'head -1 "$work/press/signals.csv" | grep -q "cap_pressure_pa,rod_pressure_pa,.*piston_force_n,external_force_n"'
check "it names the press cycle" grep -q "microcontroller press cycle: 5000 N for 0.5 s" "$work/out"
check "it prints no tracking error" not grep -q "rms tracking error" "$work/out"
check "its reference column is NaN: the cycle leaves the reference at contact" \
  eval '[ "$(cut -d, -f2 "$work/press/signals.csv" | sort -u | tr "\n" " ")" = "NaN reference_m " ]'
printf '[controller]\nkind = "press_cycle"\n' >"$work/press_paper.toml"
run simulate "$work/press_paper.toml" --out "$work/press_paper"
check "press_cycle on the paper plant is refused naming the plant" \
  fails_with "press_paper.toml:2:8: \\[controller\\] kind: controller kind press_cycle estimates the piston force from the chamber pressures cap_pressure_pa and rod_pressure_pa, which the load_pressure plant lacks"

# Rules between keys use the file's values: an 80/40 mm cylinder is a valid press.
tc 'cap_area_m2 = 5.03e-3\nrod_side_area_m2 = 3.77e-3\nmax_spool_position_m = 1e-3\nlap_pa_m = 8e-4\n'
check "keys checked against each other with the file's values" [ "$code" -eq 0 ]
tc '[controller]\nkind = "state_feedback_microcontroller"\n'
check "a state feedback without gains on the two-chamber plant is refused" \
  fails_with 'state_feedback: give kx_v_per_m; its default is designed for the paper'
sed 's/^press_force_n = 5000.0/press_force_n = 15000.0/' "$examples/press_single_rod.toml" >"$work/press_high.toml"
run simulate "$work/press_high.toml" --out "$work/press_high"
check "a press force above the stall force A1 P_s is refused" \
  fails_with 'press_force_n = 15000 N must be below the cylinder.s stall force A1 P_s = 12566.4 N'
printf '[plant]\nkind = "two_chamber"\n[controller]\nkind = "open_loop"\n[command]\nkind = "step"\n' >"$work/two_open.toml"
run tune "$work/two_open.toml"
check "tune of a kind with no PD/PID gains asks for --controller" fails_with 'kind = "open_loop" has no PD or PID gains to tune; give --controller pd or pid'
printf '[controller]\nkind = "open_loop"\n[command]\nkind = "sine"\namplitude_v = 20\nfrequency_hz = 1\n' >"$work/open_20v.toml"
run simulate "$work/open_20v.toml" --out "$work/open_20v"
check "an open-loop command past the valve's full opening is warned, the run kept" \
  eval '[ "$code" -eq 0 ] && grep -q "warning: \[command\] spans \[-20, 20\] V over the run, beyond the valve.s full opening at +-10 V" "$work/err"'
run sweep "$examples/paper_open_loop_sine.toml" --vary command.amplitude_v=2,12 --plot none --out "$work/open_sweep"
check "a sweep warns of the command its valve clips, as simulate does" \
  grep -q "warning: 1 of the 2 run(s) that finished have a warning .* run 1: \[command\] spans \[-12, 12\] V" "$work/err"
run simulate "$examples/paper_open_loop_sine.toml" --out "$work/open_sine"
check "a command within the valve's opening is not warned" not grep -q "warning" "$work/err"
run params --kind two_chamber --set paper-table1
check "params refuses a parameter set for the two-chamber plant" fails_with 'the two_chamber plant has none'

# The two-chamber plant linearized at a steady motion: at rest behind a critical centre the
# single-rod cylinder's model is one-sided, which is said; moving, it is not; the paper plant's
# operating-point options and a motion faster than the valve are refused.
run analyze --linearize "$examples/press_single_rod.toml" --json
check "analyze --linearize runs on the two-chamber plant" [ "$code" -eq 0 ]
check "it solves the rest: A1 P1 = A2 P2 and P1 + P2 = P_s" \
  eval '/usr/bin/python3 -c "import json,sys; p=json.load(open(sys.argv[1]))[\"operating_point\"]; \
a=7.65763209312512e-4/1.2566370614359172e-3; \
sys.exit(abs(p[\"cap_pressure_pa\"]-a*10e6/(1+a))>1 or abs(p[\"rod_pressure_pa\"]-10e6/(1+a))>1)" "$work/out"'
check "at rest it warns that the model is one-sided" grep -q "warning: the operating point sits on a valve edge" "$work/err"
run analyze --linearize "$examples/press_single_rod.toml" --velocity-m-s 0.05 --pd 400,0
check "moving, it has no warning and prints the loop" \
  eval '[ "$code" -eq 0 ] && ! grep -q warning "$work/err" && grep -q "closed loop T" "$work/out"'
run analyze --linearize "$examples/press_single_rod.toml" --spool-position-m 1e-5
check "the paper plant's operating point options are refused on the two-chamber plant" \
  fails_with 'the two_chamber plant of .* is linearized at the steady motion --position-m, --velocity-m-s'
run analyze --linearize "$examples/press_single_rod.toml" --velocity-m-s 1.5
check "a steady motion faster than the valve is refused" fails_with "beyond the valve's 10 V"

# The press's summary and metrics.json carry the chamber pressures, the piston force and the dwell.
run simulate "$examples/press_single_rod.toml" --out "$work/press_metrics"
check "the press summary prints the dwell's workpiece force" grep -q "press dwell .*workpiece force 499[0-9].[0-9] N mean" "$work/out"
check "metrics.json holds the chambers and the dwell" \
  eval '/usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1]))[\"chambers\"]; \
sys.exit(not (abs(c[\"dwell\"][\"mean_external_force_n\"]-5000)<20 and c[\"max_cap_pressure_pa\"]<10e6))" "$work/press_metrics/metrics.json"'
run simulate --json
check "the paper plant's metrics have no chambers" not grep -q chambers "$work/out"

# An initial state beyond the stroke or the spool's stops is refused at its key, before any run.
printf '[initial]\nposition_m = 0.5\n' >"$work/initial_out.toml"
run simulate "$work/initial_out.toml" --out "$work/initial_out"
check "an initial position beyond the stroke names its line and key" \
  fails_with 'initial_out.toml:2:14: \[initial\] position_m: initial position_m = 0.5 lies outside the stroke \[-0.1, 0.1\] m'
printf '[pressure_sensors]\nadc_bits = 12\n' >"$work/unused_sensors.toml"
run simulate "$work/unused_sensors.toml" --out "$work/unused_sensors"
check "pressure transducers no controller reads are refused" \
  fails_with 'unused_sensors.toml:1:1: pressure_sensors: is read by the press_cycle controller only'

# A step record is fitted in the time domain, which the summary says; --method is checked.
printf '[plant]\ncoulomb_friction_n = 0.0\n[controller]\nkind = "pd_continuous"\n[reference]\nkind = "step"\nfinal_m = 0.001\ntime_s = 0.1\n[simulation]\nduration_s = 1.1\n' >"$work/cl_step.toml"
run simulate "$work/cl_step.toml" --out "$work/cl_step"
run identify "$work/cl_step/signals.csv" --order 3 --input reference_m --output position_m --bode-file "$work/cl_bode.csv"
check "identify fits a closed-loop step record in the time domain" \
  eval '[ "$code" -eq 0 ] && grep -q "start      time domain (SRIVC" "$work/out"'
run identify "$work/cl_step/signals.csv" --order 3 --method spectral --bode-file "$work/cl_bode.csv"
check "an unknown --method is refused with the allowed names" fails_with 'allowed: auto, frequency, time'
run identify "$work/cl_step/signals.csv" --order 1:6 --input reference_m --output position_m --bode-file "$work/cl_bode.csv"
check "--order 1:6 recommends the closed loop's own five poles by AIC" \
  grep -q "^ *5 *0 .*<- recommended (lowest AIC)" "$work/out"
run identify "$work/cl_step/signals.csv" --order 4:2 --bode-file "$work/cl_bode.csv"
check "an order range LOW > HIGH is refused" fails_with '\-\-order 4:2: LOW must not exceed HIGH'
run identify "$work/cl_step/signals.csv" --order 3 --delay-s auto --input reference_m --output position_m --bode-file "$work/cl_bode.csv"
check "--delay-s auto says the range it searched" grep -q "estimated in \[0, 0.05\] s" "$work/out"
run identify "$work/cl_step/signals.csv" --order 3 --delay-s -1 --bode-file "$work/cl_bode.csv"
check "a negative --delay-s is refused" fails_with 'delay-s -1: give a dead time >= 0 in seconds, or auto'
# Discrete-time models: ARX and OE with their continuous equivalent; --order is not theirs.
run identify "$work/cl_step/signals.csv" --discrete oe --na 3 --nb 2 --nk 1 --input reference_m --output position_m
check "--discrete oe fits and prints its continuous equivalent" \
  eval '[ "$code" -eq 0 ] && grep -q "^  continuous .*(the zero-order hold.s inverse)" "$work/out"'
run identify "$work/cl_step/signals.csv" --discrete arx --order 3
check "--discrete with --order is refused" fails_with 'discrete fits its own orders and delay'
run identify "$work/cl_step/signals.csv" --discrete armax
check "an unknown --discrete is refused" fails_with 'allowed: arx, oe'
# Issue 11.1: tune prints and writes every gain it used, and --out reproduces the tuned loop.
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
run tune --controller pid --max-evaluations 40 --json --out "$work/tuned_pid.toml"
cp "$work/out" "$work/tune_pid.json"
check "tune --json has the velocity feedforward it used" grep -q '"velocity_feedforward_v_s_per_m": [1-9]' "$work/tune_pid.json"
run simulate "$work/tuned_pid.toml" --json --out "$work/tuned_pid"
check "the tuned scenario runs" [ "$code" -eq 0 ]
check "simulate on tune --out gives the tuned metrics" same_numbers "$work/tune_pid.json" "$work/out" \
  rise_time_s settling_time_s overshoot_percent final_position_m rms_tracking_error_m rhs_evaluations
check "the tuned file holds the tuned gains" eval "grep -q \"^kp_v_per_m = \$(json_number $work/tune_pid.json kp_v_per_m)\$\" $work/tuned_pid.toml"
run tune --controller pd --max-evaluations 40 --out "$work/tuned_pd.toml"
check "tune pd prints the pd kind" grep -q 'kind = "pd_microcontroller"' "$work/out"
check "tune pd prints no feedforward gain (the pd kinds have none)" not grep -q velocity_feedforward "$work/out"
run simulate "$work/tuned_pd.toml" --out "$work/tuned_pd"
check "the tuned pd scenario runs as pd_microcontroller" grep -q "microcontroller PD: Kp" "$work/out"
run tune --controller pd --min-gain-margin-db 60 --out "$work/infeasible.toml"
check "an infeasible tune writes no scenario" eval '[ "$code" -ne 0 ] && [ ! -e "$work/infeasible.toml" ]'

# Issue 11.2: gains the reader designs are shown; put into the file, they give the same run.
for kind in pid_microcontroller state_feedback_microcontroller sliding_mode_continuous; do
  printf '[controller]\nkind = "%s"\n' "$kind" >"$work/designed.toml"
  run simulate "$work/designed.toml" --out "$work/designed"
  sed -n 's/^    \([a-z0-9_]* = [-0-9.e+]*\)$/\1/p' "$work/out" >"$work/gains.txt"
  { cat "$work/designed.toml" "$work/gains.txt"; } >"$work/explicit.toml"
  run simulate "$work/explicit.toml" --out "$work/explicit"
  check "$kind: the printed designed gains, set in the file, give byte-identical signals" \
    eval '[ "$code" -eq 0 ] && [ "$(wc -l <"$work/gains.txt")" -ge 3 ] && cmp -s "$work/designed/signals.csv" "$work/explicit/signals.csv"'
  check "$kind: metrics.json names the kind and its gains" \
    eval "grep -q '\"kind\": \"$kind\"' $work/designed/metrics.json && grep -q \"\$(head -1 $work/gains.txt | cut -d' ' -f1)\" $work/designed/metrics.json"
done

# Issue 11.3: the firmware's quantization is reported, lossy gains warned, range errors in V/m.
printf '[controller]\nkind = "pd_microcontroller"\nfirmware = true\nkd_v_s_per_m = 0.001\n' >"$work/fw_kd.toml"
run simulate "$work/fw_kd.toml" --out "$work/fw_kd"
check "simulate says the firmware ran" grep -q "firmware: firmware/hs_pid.c ran in the loop" "$work/out"
# 1000 V/m x (0.2/1023 m per count) / (10/1023 V per count) = 20 counts per count = 5120 in Q8.
check "the firmware report gives Kp as requested, stored and exact" \
  grep -q "kp_v_per_m (V/m) *1000 *kp_q8 = 5120 *1000 *+0 %" "$work/out"
# 0.001 V s/m x 0.02 / 1e-3 s = 0.02 counts per (count per sample) = 0.32 in Q4: rounds to 0.
check "Kd = 0.001 is reported as lost" grep -q "kd_v_s_per_m (V s/m) *0.001 *kd_q4 = 0 *0 *-100 %" "$work/out"
check "Kd = 0.001 quantizing to zero is warned on stderr" \
  grep -q "warning: firmware: kd_v_s_per_m = 0.001 V s/m quantizes to 0 in kd_q4" "$work/err"
check "metrics.json has the firmware report" grep -q '"field": "kd_q4"' "$work/fw_kd/metrics.json"
run sweep "$work/fw_kd.toml" --vary plant.mass_kg=9,10 --plot none --out "$work/fw_kd_sweep"
check "a sweep warns of the gain its firmware runs without, as simulate does" \
  grep -q "warning: 2 of the 2 run(s) that finished have a warning .* run 0: firmware: kd_v_s_per_m = 0.001 V s/m quantizes to 0" "$work/err"
run simulate "$examples/paper_mcu.toml" --out "$work/no_fw"
check "no firmware report without the firmware" not grep -q "firmware" "$work/out"
printf '[controller]\nkind = "pd_microcontroller"\nfirmware = true\n\nkp_v_per_m = 1e7\n' >"$work/fw_kp.toml"
run simulate "$work/fw_kp.toml" --out "$work/fw_kp"
# int16 Q8 holds 32767/256 counts per count = 6399.8 V/m at 0.02 counts per count per V/m.
check "a Kp the firmware cannot hold is refused at its line, in V/m" \
  fails_with "fw_kp.toml:5:14: \\[controller\\] kp_v_per_m = 1e+07 V/m does not fit the firmware's kp_q8 (int16): at most 6399.8 V/m"
check "the refused run writes nothing" [ ! -e "$work/fw_kp" ]

# Issue 11.4: `hydroservo firmware` writes the header to flash, or refuses what the firmware cannot run.
run firmware "$examples/paper_mcu.toml" --out "$work/fw_header"
check "firmware writes hs_pid_config.h" eval '[ "$code" -eq 0 ] && [ -s "$work/fw_header/hs_pid_config.h" ]'
# The paper's 10-bit ADC over 0.2 m: 1023 / 0.2 = 5115 counts/m; PWM 1023 / 10 V = 102.3 counts/V.
check "the header has the initializer and the scaling" eval "grep -q '^#define HS_PID_CONFIG {5120, 0, 2368, 3354, 1023, 0}$' $work/fw_header/hs_pid_config.h && grep -q '^#define HS_PID_ADC_COUNTS_PER_M 5115.0$' $work/fw_header/hs_pid_config.h && grep -q '^#define HS_PID_PWM_COUNTS_PER_V 102.3$' $work/fw_header/hs_pid_config.h"
check "the header compiles as C99" cc -std=c99 -pedantic -Wall -Wextra -Werror -fsyntax-only \
  -I"$examples/../firmware" -include "$work/fw_header/hs_pid_config.h" -x c /dev/null
printf '[controller]\nkind = "pid_microcontroller"\n' >"$work/fw_ff.toml"
run firmware "$work/fw_ff.toml" --out "$work/fw_ff"
check "firmware refuses a PID with the designed feedforward, naming it and what to set" \
  fails_with "fw_ff.toml:1:1: \\[controller\\] velocity_feedforward_v_s_per_m = 91.24[0-9]* V s/m (designed for the plant: the file does not set it) cannot run on the firmware (firmware/hs_pid.c): it has no feedforward; set velocity_feedforward_v_s_per_m = 0.0"
check "the refused header is not written" [ ! -e "$work/fw_ff" ]
printf '[controller]\nkind = "state_feedback_microcontroller"\n' >"$work/fw_sf.toml"
run firmware "$work/fw_sf.toml"
check "firmware refuses a state feedback at its kind" fails_with 'fw_sf.toml:2:8: \[controller\] kind = "state_feedback_microcontroller" cannot run on the firmware (firmware/hs_pid.c): it is a PID; set kind = "pid_microcontroller" or "pd_microcontroller"'
run firmware "$examples/paper_continuous.toml"
check "firmware refuses a continuous controller by kind" fails_with 'kind = "pd_continuous": the firmware runs pd_microcontroller or pid_microcontroller'
printf '[controller]\nkind = "pd_microcontroller"\nkp_v_per_m = 1e7\n' >"$work/fw_big.toml"
run firmware "$work/fw_big.toml" --out "$work/fw_big"
check "firmware refuses a gain beyond its format in V/m, at its line" fails_with "fw_big.toml:3:14: \\[controller\\] kp_v_per_m = 1e+07 V/m does not fit the firmware's kp_q8 (int16): at most 6399.8 V/m"

# Issue 11.10: time stamps print as the grid's decimals (0.938, not 0.9380000000000001).
check "signals.csv times are the grid's decimals" \
  eval '[ "$(cut -d, -f1 "$work/default/signals.csv" | sed 1d | awk "{ if (\$1 != sprintf(\"%.3f\", (NR - 1) / 1000) + 0 || length(\$1) > 5) n++ } END { print n + 0 }")" = 0 ]'

# Operating-point options of the other plant, a NaN velocity, a motion beyond the valve, an
# ignored --skip-s and a delay longer than the record: each said, none silent.
run analyze --linearize "$examples/paper_mcu.toml" --position-m 0.5
check "--position-m on the paper plant is refused" fails_with 'position-m sets the two-chamber plant.s operating point'
run analyze --linearize "$examples/paper_mcu.toml" --velocity-m-s 1
check "a velocity beyond the paper valve's no-load speed is refused" fails_with "beyond the valve's no-load speed"
run analyze --linearize "$examples/press_single_rod.toml" --velocity-m-s nan
check "a NaN velocity is refused as such" fails_with 'must be finite numbers'
run identify "$work/cl_step/signals.csv" --order 3 --skip-s 0.5 --input reference_m --output position_m --bode-file "$work/cl_bode.csv"
check "--skip-s on the time-domain path is warned of" grep -q "warning: --skip-s applies to the frequency estimates only" "$work/err"
run identify "$work/cl_step/signals.csv" --order 3 --delay-s 2 --input reference_m --output position_m --bode-file "$work/cl_bode.csv"
check "a delay longer than half the record is refused" fails_with 'leaves less than half of the record'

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
check "tune starts from the file's gains" \
  eval 'grep -q "\"initial_objective\"" "$work/out" && "$bin" tune "$work/fw_tune.toml" --max-evaluations 10 2>/dev/null | grep -q "kp_v_per_m (V/m) *800 "'
check "tune is silent on stderr when stderr is no terminal" [ ! -s "$work/err" ]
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
run sweep --vary plant.mass_kg=5:20:3000 --jobs 1 --plot none --out "$work/pipe_sweep"
check "no progress when stderr is not a terminal (CI, a pipe)" eval '[ "$code" -eq 0 ] && [ ! -s "$work/err" ]'

# Messages a new user found: each one names its line and key and says what to set.
run firmware "$examples/paper_mcu.toml" --out "$work/fw_pd"
check "a pd_microcontroller's firmware report has no Ki row (the kind has no such key)" \
  eval '[ "$code" -eq 0 ] && not grep -q ki_v_per_m_s "$work/out" && not grep -q ki_v_per_m_s "$work/fw_pd/hs_pid_config.h"'
check "nor has its metrics.json" not grep -q '"key": "ki_v_per_m_s"' "$work/fw_kd/metrics.json"
printf '[controller]\nkind = "pid_microcontroller"\nfirmware = true\n' >"$work/fw_pid.toml"
run simulate "$work/fw_pid.toml" --out "$work/fw_pid"
check "firmware = true on a PID names the designed feedforward at the firmware line" \
  fails_with 'fw_pid.toml:3:12: \[controller\] firmware = true, but velocity_feedforward_v_s_per_m = 91.24[0-9]* V s/m (designed for the plant: the file does not set it) cannot run on the firmware (firmware/hs_pid.c): it has no feedforward; set velocity_feedforward_v_s_per_m = 0.0'
printf 'velocity_feedforward_v_s_per_m = 0.0\n' >>"$work/fw_pid.toml"
run simulate "$work/fw_pid.toml" --out "$work/fw_pid"
check "with the feedforward set to 0 it runs, and reports Ki" \
  eval '[ "$code" -eq 0 ] && grep -q "ki_v_per_m_s (V/(m s))" "$work/out"'
printf '[controller]\nkind = "pid_microcontroller"\nfirmware = true\nvelocity_feedforward_v_s_per_m = 50\n' >"$work/fw_vff.toml"
run simulate "$work/fw_vff.toml" --out "$work/fw_vff"
check "a feedforward the file sets is refused at its own line" \
  fails_with 'fw_vff.toml:4:34: \[controller\] velocity_feedforward_v_s_per_m = 50 V s/m cannot run on the firmware'
printf '[plant]\nmass_kg = nan\n' >"$work/nan.toml"
run simulate "$work/nan.toml" --out "$work/nan"
check "a NaN parameter reads as one sentence, without ': ='" \
  eval 'fails_with "nan.toml:2:11: \[plant\] mass_kg = nan must be a finite number" && not grep -q ": =" "$work/err"'
run identify "$work" --order 3
check "a folder given as a record is named as such" fails_with "is a folder\|a folder, not a data file"

# A new user's findings on the merged round: each refused or said, not passed off.
run experiment --freqs-hz 2:2:3 --periods 1 --settle-s 0.2 --out "$work/dup_freqs"
check "a repeated frequency is refused, and nothing is written" \
  eval 'fails_with "2 Hz is given more than once" && [ ! -e "$work/dup_freqs" ]'
run tune --max-evaluations 10 --json
check "tune --max-evaluations 10 runs 10 evaluations, the start included" \
  eval '[ "$code" -eq 0 ] && grep -q "\"evaluations\": 10," "$work/out"'
printf '[controller]\nfirmware = true\n' >"$work/fw_compare.toml"
run compare "$work/fw_compare.toml" --controllers pd
check "compare warns that a file's firmware is not what it runs" \
  eval '[ "$code" -eq 0 ] && grep -q "firmware = true is not applied here" "$work/err"'

# Issue 25.1: a 12-bit ADC's counts passed the firmware's 11-bit inputs; it stalled at full scale
# (0.0000 mm, "steady-state error 39 mm", exit 0). The firmware takes ADCs of up to 16 bits: a
# 12-bit and a 16-bit one reach the step as the float law does; a 17-bit one is refused.
sed -e 's/^adc_bits = 10/adc_bits = 12/' -e 's/^kind = "pd_microcontroller"/&\nfirmware = true/' \
  "$examples/paper_mcu.toml" >"$work/fw_adc.toml"
for bits in 12 16; do
  sed "s/^adc_bits = 12/adc_bits = $bits/" "$work/fw_adc.toml" >"$work/fw_adc$bits.toml"
  run simulate "$work/fw_adc$bits.toml" --out "$work/fw_adc$bits"
  check "firmware = true with a $bits-bit ADC reaches the 39 mm step" \
    eval '[ "$code" -eq 0 ] && python3 -c "import json,sys; x = json.load(open(sys.argv[1]))[\"final_position_m\"]; sys.exit(abs(x - 0.039) > 2e-4)" "$work/fw_adc$bits/metrics.json"'
done
run firmware "$work/fw_adc12.toml" --out "$work/fw_adc12_header"
check "the header of a 12-bit ADC's firmware says its inputs' fraction bit" \
  eval '[ "$code" -eq 0 ] && grep -q "^#define HS_PID_CONFIG {.*, 1}$" "$work/fw_adc12_header/hs_pid_config.h"'
sed 's/^adc_bits = 12/adc_bits = 17/' "$work/fw_adc.toml" >"$work/fw_adc17.toml"
run simulate "$work/fw_adc17.toml" --out "$work/fw_adc17"
check "firmware = true with a 17-bit ADC is refused, naming adc_bits" \
  eval 'fails_with "\[sensor\] adc_bits = 17 gives counts up to 131071, but the firmware" && [ ! -e "$work/fw_adc17" ]'
run firmware "$work/fw_adc17.toml" --out "$work/fw_adc17_header"
check "the firmware header for a 17-bit ADC is refused" \
  eval 'fails_with "set adc_bits <= 16 or firmware = false" && [ ! -e "$work/fw_adc17_header" ]'

# Issue 25.4: a closed loop whose coefficients span 14 decades (poles -0.1, -0.45 +- 1e7j) was
# "not stable, 0 right-half-plane root(s) (epsilon case)" beside its stable poles.
run analyze --num "1e13" --den "1 1 1e14 0"
check "Routh agrees with the poles on coefficients spanning 14 decades" \
  eval '[ "$code" -eq 0 ] && grep -q "^Routh table of .*: stable, 0 right-half-plane root(s)$" "$work/out"'

# Issue 25.2: every press cycle has a verdict, in the summary, metrics.json and a warning.
run simulate "$examples/press_single_rod.toml" --out "$work/press_verdict"
check "the example press holds its force, and says so" \
  eval '[ "$code" -eq 0 ] && grep -q "press verdict  *held: the workpiece force stayed within 50 N of 5000 N" "$work/out" && python3 -c "import json,sys; sys.exit(json.load(open(sys.argv[1]))[\"press\"][\"verdict\"] != \"held\")" "$work/press_verdict/metrics.json"'
check "a held press gives no press warning" not grep -q "press cycle" "$work/err"
sed 's/^kind = "two_chamber".*/kind = "two_chamber"\nbulk_modulus_pa = 14000/' "$examples/press_single_rod.toml" >"$work/bar.toml"
run simulate "$work/bar.toml" --out "$work/bar"
check "a bulk modulus typed in bar is warned as a unit slip before the run" \
  grep -q "warning: \[plant\] bulk_modulus_pa = 14000 Pa is below 1e+07 Pa, beyond any real servo press: bar or MPa typed as Pa?" "$work/err"
check "its press cycle is not held, and the warning says so" \
  eval 'grep -q "warning: press cycle not_" "$work/err" && grep -q "press verdict  *not_" "$work/out"'
# Issue 25.2: end-stop contacts, reported with when and how hard.
printf '[controller]\nkind = "open_loop"\n[command]\nkind = "step"\nfinal_v = 5.0\n[simulation]\nduration_s = 2.0\n' >"$work/to_stop.toml"
run simulate "$work/to_stop.toml" --out "$work/to_stop"
check "a run into the end stop reports the contact and warns" \
  eval 'grep -q "end stops  *[0-9]* end-stop contact(s): at .* on the outer stop, coming in at" "$work/out" && grep -q "warning: the piston hit its end stops" "$work/err" && grep -q "\"side\": \"outer\"" "$work/to_stop/metrics.json"'
run simulate --out "$work/no_stop"
check "the default run touches no end stop" eval 'grep -q "end stops  *not touched" "$work/out" && grep -q "\"end_stop_contacts\": \[\]" "$work/no_stop/metrics.json"'
# Issue 25.10 and 25.11: a sweep's verdicts and its one design.
run sweep --vary controller.kp_v_per_m=500,1000 --plot none --out "$work/verdicts"
check "sweep.csv has a verdict per run, and the summary counts them (Kp 500 is slower than 1 s)" \
  eval '[ "$(cut -d, -f15 "$work/verdicts/sweep.csv" | tr "\n" " ")" = "verdict unsettled settled " ] && grep -q "step responses: 1 settled, 1 unsettled" "$work/out"'
check "the sweep says its controller is designed once" grep -q "controller: designed once, on the nominal scenario" "$work/out"
run sweep --vary controller.kp_v_per_m=500 --redesign --plot none --out "$work/redesign"
check "--redesign says it designs per run, and sweep.json records it" \
  eval 'grep -q "designed for each run.s own plant (--redesign)" "$work/out" && grep -q "\"redesign\": true" "$work/redesign/sweep.json"'

# A press force above the stall force is refused at its own line, not at [controller] kind.
sed 's/^press_force_n = .*/press_force_n = 60000.0/' "$examples/press_single_rod.toml" >"$work/overstall.toml"
line=$(grep -n "^press_force_n" "$work/overstall.toml" | cut -d: -f1)
run simulate "$work/overstall.toml" --out "$work/overstall"
check "a press force above stall is refused at its key's line" \
  fails_with "overstall.toml:$line:[0-9]*: \[controller\] press_force_n: controller press_force_n = 60000 N must be below the cylinder's stall force"

# Issue 25.13: --spread 20 meant as 20 % drew 2000 % and failed its runs without a hint.
run sweep --monte-carlo 4 --spread plant.mass_kg=20 --plot none --out "$work/spread20"
check "a spread above 1 is refused as a likely percentage" \
  eval 'fails_with "spread plant.mass_kg=20: a relative standard deviation of 2000 % of the nominal value; give a fraction of at most 1 (0.2 for 20 %)" && [ ! -e "$work/spread20" ]'

# Issue 25.13: a position outside the stroke said "Newton iteration stalled".
run analyze --linearize "$examples/press_single_rod.toml" --position-m 0.2
check "analyze at a position outside the stroke names the stroke" \
  fails_with "position 0.2 m lies outside the stroke (-0.1, 0.1) m (plant half_stroke_m = 0.1)"

# Issue 25.13: A2 > A1 was reported at the cap_area_m2 line.
printf '[plant]\nkind = "two_chamber"\ncap_area_m2 = 1e-3\nrod_side_area_m2 = 2e-3\n' >"$work/a2.toml"
run simulate "$work/a2.toml" --out "$work/a2"
check "a rod side larger than the cap is refused at rod_side_area_m2's line" \
  fails_with "a2.toml:4:[0-9]*: \[plant\] rod_side_area_m2: parameter rod_side_area_m2 = 0.002 m^2 violates the rule"

# Issue 25.13: a reference faster than the valve ran silently saturated.
printf '[reference]\nkind = "ramp"\nrate_m_per_s = 0.3\nfinal_m = 0.05\n' >"$work/fast.toml"
run simulate "$work/fast.toml" --out "$work/fast"
check "a ramp faster than the valve can move the piston is warned before the run" \
  eval '[ "$code" -eq 0 ] && grep -q "warning: \[reference\] moves at 0.3 m/s at t = 0 s, 274 % of the 0.1096 m/s the fully open valve gives the unloaded piston extending" "$work/err"'

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
