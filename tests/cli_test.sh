#!/usr/bin/env bash
# The hydroservo command as a user runs it, one part of four (tests/cli/lib.sh has the rest):
# identify's model kinds, tune's files, the firmware's gains and the
# messages new users found.
#   cli_test.sh HYDROSERVO EXAMPLES_DIR
# shellcheck source=tests/cli/lib.sh
source "$(dirname "$0")/cli/lib.sh" "$@"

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

finish "cli"
