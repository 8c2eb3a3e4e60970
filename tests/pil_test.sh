#!/usr/bin/env bash
# Processor in the loop: the firmware cross-compiled with avr-gcc for the ATmega328P (16 MHz), run
# in simavr on a recorded input sequence; its outputs must equal the host build's, bit for bit.
# Reports the cycles per control step and whether 1 kHz and 10 kHz fit.
#   pil_test.sh MAKE_PIL_INPUTS SOURCE_DIR
set -u
maker=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$maker" "$work/pil_inputs.h" "$work/host.txt" || exit 1
avr-gcc -mmcu=atmega328p -Os -std=c99 -Wall -Wextra -Werror -I"$src/firmware" -I"$work" \
  -o "$work/pil.elf" "$src/tests/pil/pil_main.c" "$src/firmware/hs_pid.c" || exit 1
avr-size "$work/pil.elf" | tail -1
timeout 300 simavr -m atmega328p -f 16000000 "$work/pil.elf" >"$work/raw.txt" 2>&1
# simavr prints each UART line in colour with the newline as a dot.
sed -e 's/\x1b\[[0-9;]*m//g' -e 's/\.$//' "$work/raw.txt" | grep -E '^[ct]?-?[0-9]+$' >"$work/avr.txt"
grep -E '^-?[0-9]+$' "$work/avr.txt" >"$work/avr_outputs.txt"
longest=$(grep '^c' "$work/avr.txt" | tr -d c)
total=$(grep '^t' "$work/avr.txt" | tr -d t)
steps=$(wc -l <"$work/host.txt")
passed=0
failed=0
if cmp -s "$work/avr_outputs.txt" "$work/host.txt"; then passed=$((passed + 1)); else
  failed=$((failed + 1))
  echo "FAILED: the ATmega328P's outputs differ from the host build's"
  diff "$work/avr_outputs.txt" "$work/host.txt" | head -5
fi
if [ -n "$longest" ] && [ "$steps" -gt 0 ]; then
  mean=$((total / steps))
  echo "cycles per control step at 16 MHz: longest $longest, mean $mean over $steps steps"
  echo "1 kHz (16000 cycles): $([ "$longest" -lt 16000 ] && echo fits || echo does not fit);" \
    "10 kHz (1600 cycles): $([ "$longest" -lt 1600 ] && echo fits || echo does not fit)"
  passed=$((passed + 1))
else
  failed=$((failed + 1))
  echo "FAILED: no cycle count from the simulator"
fi
echo "pil: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
