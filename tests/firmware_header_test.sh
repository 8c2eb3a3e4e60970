#!/usr/bin/env bash
# `hydroservo firmware` against the simulated loop: the header it writes, compiled with
# firmware/hs_pid.c for the host and for the ATmega328P (run in simavr), must give on a scenario's
# recorded references and ADC readings exactly the outputs that the scenario's firmware = true run
# gave, sample for sample.
#   firmware_header_test.sh HYDROSERVO MAKE_PIL_INPUTS SOURCE_DIR
set -u
bin=$1
maker=$2
src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
check() {  # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}

# The paper's PD, and a PID with its filter and a sine that keeps the integral busy.
printf '[controller]\nkind = "pd_microcontroller"\nfirmware = true\n' >"$work/pd.toml"
printf '%s\n' '[controller]' 'kind = "pid_microcontroller"' 'firmware = true' \
  'kp_v_per_m = 1500' 'ki_v_per_m_s = 800' 'kd_v_s_per_m = 5' \
  'velocity_feedforward_v_s_per_m = 0' 'derivative_filter_time_constant_s = 0.002' \
  '[reference]' 'kind = "sine"' 'amplitude_m = 0.03' 'frequency_hz = 2' \
  '[simulation]' 'duration_s = 1.5' >"$work/pid.toml"
for name in pd pid; do
  dir="$work/$name"
  "$bin" firmware "$work/$name.toml" --out "$dir" >/dev/null
  check "$name: firmware writes the header" [ -s "$dir/hs_pid_config.h" ]
  check "$name: the header holds the quantization report" grep -q "kp_v_per_m (V/m)" "$dir/hs_pid_config.h"
  "$maker" --replay "$work/$name.toml" "$dir/pil_inputs.h" "$dir/simulated.txt"
  check "$name: the simulated loop commands the valve" \
    [ "$(grep -cv '^0$' "$dir/simulated.txt")" -gt 100 ]
  cc -std=c99 -pedantic -Wall -Wextra -Werror -I"$src/firmware" -I"$dir" -o "$dir/host" \
    "$src/tests/pil/replay_main.c" "$src/firmware/hs_pid.c" &&
    "$dir/host" >"$dir/host.txt"
  check "$name: the header on the host gives the simulated loop's outputs" \
    cmp -s "$dir/host.txt" "$dir/simulated.txt"
  avr-gcc -mmcu=atmega328p -Os -std=c99 -Wall -Wextra -Werror -I"$src/firmware" -I"$dir" \
    -o "$dir/avr.elf" "$src/tests/pil/replay_main.c" "$src/firmware/hs_pid.c" &&
    timeout 300 simavr -m atmega328p -f 16000000 "$dir/avr.elf" >"$dir/raw.txt" 2>&1
  # simavr prints each UART line in colour with the newline as a dot.
  sed -e 's/\x1b\[[0-9;]*m//g' -e 's/\.$//' "$dir/raw.txt" | grep -E '^-?[0-9]+$' >"$dir/avr.txt"
  check "$name: the header on the ATmega328P gives the simulated loop's outputs" \
    cmp -s "$dir/avr.txt" "$dir/simulated.txt"
done
echo "firmware header: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
