#!/usr/bin/env bash
# The hydroservo command as a user runs it, one part of four (tests/cli/lib.sh has the rest):
# tune's floors and checks, margins, reproduce's verdicts and the
# two-chamber press.
#   studies_test.sh HYDROSERVO EXAMPLES_DIR
# shellcheck source=tests/cli/lib.sh
source "$(dirname "$0")/lib.sh" "$@"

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
# tolerance by src/report/test/reproduction_test.cc). The folder of ctest's reproduce fixture, or
# a run of its own.
if [ -n "${HYDROSERVO_REPRODUCTION_DIR:-}" ]; then
  rep=$HYDROSERVO_REPRODUCTION_DIR
else
  rep=$work/rep
  run reproduce --out "$rep"
  check "reproduce succeeds" [ "$code" -eq 0 ]
fi
check "reproduction.json has the golden verdicts" cmp -s <(grep '"agreement"' "$rep/reproduction.json") \
  <(grep '"agreement"' "$examples/../tests/golden/reproduction.json")
check "reproduction.json carries the unrounded values" grep -q '"rise_time_microcontroller_s": 0.3' \
  "$rep/reproduction.json"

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
run params --kind two_chamber --spool-position-m 1e-4
check "params refuses a valve operating point the two-chamber plant does not use" \
  fails_with "the two_chamber plant prints none"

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
# Issue 32.9: --progress=1 prints a line of runs done, rate and time left each second to a
# redirected stderr; none without it.
printf '[simulation]\nduration_s = 2\n' >"$work/two_s.toml"
run sweep "$work/two_s.toml" --vary controller.kp_v_per_m=100:1000:1500 --plot none --progress=1 \
  --out "$work/progress_sweep"
check "sweep --progress=1 prints runs done, rate and time left to a redirected stderr, and the last" \
  eval 'grep -Eq "^sweep: 1500/1500 runs \(100 %\), [0-9.]+ runs/s, [0-9]+ s\$" "$work/err" &&
    ! grep "^sweep:" "$work/err" | grep -Evq "^sweep: [0-9]+/1500 runs \([0-9]+ %\), [0-9.]+ runs/s, [0-9]+ s(, about .* left)?\$"' 
run sweep "$work/two_s.toml" --vary controller.kp_v_per_m=100:1000:1500 --plot none \
  --out "$work/quiet_sweep"
check "and without it prints none" not grep -q "^sweep:" "$work/err"
rm -rf "$work/progress_sweep" "$work/quiet_sweep"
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

# The linearization to the piston force and the chamber pressures (--output) at 5 cm/s: the
# force has no integrator (a finite DC gain); all gives each output's transfer function and Bode
# columns, whose low-frequency magnitude is the DC gain; the default is the position, unchanged.
run analyze --linearize "$examples/press_single_rod.toml" --velocity-m-s 0.05 --output force --json
check "--output force takes the plant and the loop to the piston force" \
  eval '[ "$code" -eq 0 ] && /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); \
sys.exit(not (j[\"output\"] == \"force\" and \"to piston force N\" in j[\"plant\"] and j[\"open_loop\"][\"dc_gain\"] > 0))" "$work/out"'
run analyze --linearize "$examples/press_single_rod.toml" --velocity-m-s 0.05 --output all --json \
  --bode 1e-3,1,100 --bode-file "$work/outputs_bode.csv"
check "--output all: each output's DC gain is its Bode magnitude at 1e-3 rad/s" \
  eval '[ "$code" -eq 0 ] && /usr/bin/python3 -c "import csv,json,math,sys; o=json.load(open(sys.argv[1]))[\"outputs\"]; \
r=next(csv.DictReader(open(sys.argv[2]))); names=[\"force\",\"cap_pressure\",\"rod_pressure\",\"load_pressure\"]; \
sys.exit(not (list(o) == [\"position\"] + names and o[\"position\"][\"dc_gain\"] is None and \
all(abs(20*math.log10(abs(o[n][\"dc_gain\"])) - float(r[n + \"_magnitude_db\"])) < 1e-3 for n in names)))" "$work/out" "$work/outputs_bode.csv"'
run analyze --linearize "$examples/press_single_rod.toml" --velocity-m-s 0.05 --pd 400,0
cp "$work/out" "$work/position_default.txt"
run analyze --linearize "$examples/press_single_rod.toml" --velocity-m-s 0.05 --pd 400,0 --output position
check "--output position is the default, byte for byte" cmp -s "$work/out" "$work/position_default.txt"
run analyze --linearize "$examples/paper_mcu.toml" --output cap_pressure
check "an output the paper's plant has not is refused with the allowed ones" \
  fails_with "--output cap_pressure: the load_pressure plant of .* has no such output; allowed: position, force, load_pressure, all"
run analyze --output force
check "--output other than the position needs --linearize" fails_with "--output force needs --linearize"

# The press's summary and metrics.json carry the chamber pressures, the piston force and the dwell.
run simulate "$examples/press_single_rod.toml" --out "$work/press_metrics"
check "the press summary prints the dwell's workpiece force" grep -q "press dwell .*workpiece force 499[0-9].[0-9] N mean" "$work/out"
check "metrics.json holds the chambers and the dwell" \
  eval '/usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1]))[\"chambers\"]; \
sys.exit(not (abs(c[\"dwell\"][\"mean_external_force_n\"]-5000)<20 and c[\"max_cap_pressure_pa\"]<10e6))" "$work/press_metrics/metrics.json"'
run simulate --json
check "the paper plant's metrics have no chambers" not grep -q chambers "$work/out"

# A press-cycle sweep: run 0 is the example as it is, so its chamber and press columns equal the
# single run's metrics.json (a differential test); the heavier tool of run 1 changes them; its
# summary figure is drawn (press cycles have no step for the rise and settling panels).
run sweep "$examples/press_single_rod.toml" --vary plant.mass_kg=20,60 --jobs 2 --out "$work/press_sweep"
check "sweep.csv's press columns equal the single run's metrics.json" \
  eval '[ "$code" -eq 0 ] && /usr/bin/python3 -c "import csv,json,sys; \
rows=list(csv.DictReader(open(sys.argv[1]))); m=json.load(open(sys.argv[2])); c, p = m[\"chambers\"], m[\"press\"]; \
want={\"max_cap_pressure_pa\": c[\"max_cap_pressure_pa\"], \"max_rod_pressure_pa\": c[\"max_rod_pressure_pa\"], \
\"max_abs_piston_force_n\": c[\"max_abs_piston_force_n\"], \"press_worst_error_n\": p[\"worst_error_n\"], \
\"press_peak_force_n\": p[\"peak_force_n\"]}; \
sys.exit(not (all(float(rows[0][k]) == v for k, v in want.items()) and rows[0][\"press_verdict\"] == p[\"verdict\"] \
and rows[1][\"max_cap_pressure_pa\"] != rows[0][\"max_cap_pressure_pa\"]))" "$work/press_sweep/sweep.csv" "$work/press_metrics/metrics.json"'
check "a press-cycle sweep draws its summary figure, with the verdicts and the band" \
  eval 'grep -q "press cycles: 2 held" "$work/press_sweep/sweep_summary.svg" && grep -q "band +-50 N" "$work/press_sweep/sweep_summary.svg"'
run sweep "$examples/press_single_rod.toml" --vary plant.mass_kg=20,60 --jobs 2 --plot all --out "$work/press_family"
check "--plot all draws a press sweep's force over time with the band" \
  eval '[ "$code" -eq 0 ] && grep -q "external force of the press cycles" "$work/press_family/sweep_responses.svg" && \
grep -q "band 5000 +- 50 N (nominal)" "$work/press_family/sweep_responses.svg"'
check "the paper plant's sweep leaves the chamber and press cells empty" \
  eval 'run sweep --vary plant.mass_kg=5,9 --plot none --out "$work/paper_cells" && \
/usr/bin/python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); \
sys.exit(not all(x[k] == \"\" for x in r for k in (\"max_cap_pressure_pa\", \"press_worst_error_n\", \"press_peak_force_n\")))" "$work/paper_cells/sweep.csv"'

# An initial state beyond the stroke or the spool's stops is refused at its key, before any run.
printf '[initial]\nposition_m = 0.5\n' >"$work/initial_out.toml"
run simulate "$work/initial_out.toml" --out "$work/initial_out"
check "an initial position beyond the stroke names its line and key" \
  fails_with 'initial_out.toml:2:14: \[initial\] position_m: initial position_m = 0.5 lies outside the stroke \[-0.1, 0.1\] m'
printf '[pressure_sensors]\nadc_bits = 12\n' >"$work/unused_sensors.toml"
run simulate "$work/unused_sensors.toml" --out "$work/unused_sensors"
check "pressure transducers no controller reads are refused" \
  fails_with 'unused_sensors.toml:1:1: pressure_sensors: is read by the press_cycle controller only'

finish "cli studies"
