#!/usr/bin/env bash
# The firmware on the paper's PIC18F458: built with SDCC's pic16 port (scripts/build-sdcc-pic16.sh)
# and run in gpsim, which simulates the p18f458.
#  1. every register address of firmware/pic18/p18f458_sfr.h against gputils' p18f458.inc;
#  2. the MULWF products (hs_mul_pic18.asm) and the C byte products of the plain build
#     (firmware/hs_mul_bytes.h) on extremes and random operands, against Python;
#  3. the recorded closed-loop sequence of make_pil_inputs (the ATmega328P test's) on the plain C
#     build and the MULWF build: every output bit for bit against the host build (this also guards
#     against SDCC's pic16 miscompiles, such as its (int16_t)(x >> 15) of an int32_t), and the
#     cycles per step from the simulated Timer1. Budget at 10 MIPS (40 MHz): each build's longest
#     step within 20 % of the 1 kHz period (2,000 cycles); the 10 kHz period (1,000 cycles) for the
#     PD is reported, met or not;
#  4. the servo skeleton with the header `hydroservo firmware` writes: the sample interrupt's
#     period, and after N samples the PWM duty and direction pin against the host's step on the ADC
#     readings the PIC took.
#   pic18_test.sh MAKE_PIL_INPUTS HYDROSERVO SOURCE_DIR SDCC_PREFIX
# Without SDCC_PREFIX the test is skipped (exit 77), except under CI=true, where it fails.
set -u
maker=$1
bin=$2
src=$3
prefix=${4:-}
if [ -z "$prefix" ]; then
  if [ "${CI:-}" = true ]; then
    echo "FAILED: no SDCC pic16 prefix under CI (scripts/test.sh passes HYDROSERVO_SDCC_PIC16)"
    exit 1
  fi
  echo "skipped: configure with -DHYDROSERVO_SDCC_PIC16=\$(scripts/build-sdcc-pic16.sh) to run it"
  exit 77
fi
for tool in "$prefix/bin/sdcc" gpsim gpasm gplink python3 make cc; do
  command -v "$tool" >/dev/null || {
    echo "FAILED: $tool is missing"
    exit 1
  }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fw="$src/firmware/pic18"
passed=0
failed=0
check() { # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else
    failed=$((failed + 1))
    echo "FAILED: $name"
  fi
}
build() { # build OUT TARGET [VAR=VALUE...]
  local out=$1 target=$2
  shift 2
  make -s -C "$fw" SDCC_PREFIX="$prefix" OUT="$out" "$@" "$target" >"$out.log" 2>&1 || {
    grep -v 'Message\[' "$out.log" | head -20
    return 1
  }
}
# gpsim_run COD STOP LOG REGISTER...: runs to the symbol or cycle STOP, logging writes.
gpsim_run() {
  local cod=$1 stop=$2 log=$3
  shift 3
  {
    echo "load s $cod"
    echo "log on $log"
    for r in "$@"; do echo "log w $r"; done
    case $stop in
    [0-9]*) echo "break c $stop" ;;
    *) echo "break e $stop" ;;
    esac
    echo run
    echo "dump r"
    echo quit
  } >"$log.stc"
  timeout 600 gpsim -i -c "$log.stc" >"$log.out" 2>&1
}

# 1. Register addresses.
python3 - "$fw/p18f458_sfr.h" /usr/share/gputils/header/p18f458.inc >"$work/sfr.txt" <<'EOF'
import re, sys
ours = re.findall(r'^HS_P18F458_SFR\((\w+), (0x[0-9A-F]+)\);', open(sys.argv[1]).read(), re.M)
inc = {m[0]: int(m[1], 16) for m in re.findall(r"^(\w+)\s+EQU\s+H'([0-9A-F]+)'", open(sys.argv[2]).read(), re.M)}
bad = [f"{n} {a} (p18f458.inc: {hex(inc[n]) if n in inc else 'none'})" for n, a in ours if inc.get(n) != int(a, 16)]
print(len(ours), "registers;", "all match" if not bad else "differ: " + ", ".join(bad))
sys.exit(1 if bad or not ours else 0)
EOF
sfr_ok=$?
cat "$work/sfr.txt"
check "p18f458_sfr.h's addresses are the data sheet's (gputils p18f458.inc)" [ $sfr_ok -eq 0 ]

# 2. The MULWF products.
python3 - "$work/mul_inputs.h" "$work/mul_expected.txt" <<'EOF'
import random, sys
rng = random.Random(458)
a16 = [-32768, -32767, -1, 0, 1, 32767, -32768, 255, -256, 4096]
b16 = [-32768, 32767, -1, 0, 1, 32767, 32767, 256, -255, -2047]
b32 = [-2**31, 2**31 - 1, -1, 0, 1, 65535, -65535, 2**24 + 7, -2**17, 131071]
for _ in range(100):
    a16.append(rng.randint(-32768, 32767)); b16.append(rng.randint(-32768, 32767))
    b32.append(rng.randint(-2**31, 2**31 - 1))
with open(sys.argv[1], "w") as h:
    h.write("#define MUL_COUNT %d\n" % len(a16))
    for name, t, v in (("kMulA", "int16_t", a16), ("kMulB16", "int16_t", b16), ("kMulB32", "int32_t", b32)):
        h.write("static const %s %s[] = {%s};\n" % (t, name, ", ".join("%dL" % x if t == "int32_t" else str(x) for x in v)))
wrap = lambda x: (x + 2**31) % 2**32 - 2**31
with open(sys.argv[2], "w") as out:
    for _ in ("MULWF", "C byte products"):
        out.writelines("%d\n" % (a * b) for a, b in zip(a16, b16))
        out.writelines("%d\n" % wrap(a * b) for a, b in zip(a16, b32))
EOF
if build "$work/mul" mul_test MUL_INPUTS_DIR="$work"; then
  gpsim_run "$work/mul/pic18_mul_test.cod" _pic18_mul_test_done "$work/mul.log" _LATD
  python3 - "$work/mul.log" >"$work/mul_pic.txt" <<'EOF'
import re, sys
b = [int(x, 16) for x in re.findall(r'Wrote: 0x([0-9A-F]+) to _LATD', open(sys.argv[1]).read())]
for i in range(len(b) // 4):
    v = b[4 * i] | b[4 * i + 1] << 8 | b[4 * i + 2] << 16 | b[4 * i + 3] << 24
    print(v - 2**32 if v >= 2**31 else v)
EOF
  check "the MULWF and the C byte products (16 x 16, 16 x 32) on the PIC18 are exact" \
    cmp -s "$work/mul_pic.txt" "$work/mul_expected.txt"
else
  check "the multiply test builds" false
fi

# 3. The recorded closed loop, plain C and MULWF.
"$maker" "$work/pil_inputs.h" "$work/host.txt" || exit 1
# replay_stats LOG OUTPUTS: writes the outputs, prints "steps min max pd_max" (the first half of
# the steps is make_pil_inputs' PD configuration, the second its PID).
replay_stats() {
  python3 - "$1" "$2" <<'EOF'
import re, sys
b = [int(x, 16) for x in re.findall(r'Wrote: 0x([0-9A-F]+) to _LATD', open(sys.argv[1]).read())]
rest = b[2:]
n = len(rest) // 4
u = [rest[4 * i] | rest[4 * i + 1] << 8 for i in range(n)]
cycles = [rest[4 * i + 2] | rest[4 * i + 3] << 8 for i in range(n)]
open(sys.argv[2], "w").writelines("%d\n" % (x - 65536 if x >= 32768 else x) for x in u)
if n == 0:
    print("0 0 0 0 0 0"); sys.exit()
pd, pid = cycles[: n // 2], cycles[n // 2:]
print(n, min(pd), max(pd), min(pid), max(pid), len(rest) % 4)
EOF
}
steps=$(wc -l <"$work/host.txt")
report=()
for variant in plain mulwf; do
  mulwf=0
  [ $variant = mulwf ] && mulwf=1
  out="$work/replay_$variant"
  if ! build "$out" replay PIL_INPUTS_DIR="$work" MULWF=$mulwf; then
    check "$variant: the replay builds" false
    continue
  fi
  gpsim_run "$out/pic18_replay.cod" _pic18_replay_done "$out.gpsim" _LATD
  read -r n pd_min pd_max pid_min pid_max extra < <(replay_stats "$out.gpsim" "$out.txt")
  check "$variant: gpsim ran all $steps steps" [ "$n" -eq "$steps" -a "$extra" -eq 0 ]
  check "$variant: every output equals the host build's, bit for bit" cmp -s "$out.txt" "$work/host.txt"
  cmp -s "$out.txt" "$work/host.txt" || diff "$out.txt" "$work/host.txt" | head -5
  echo "PIC18F458 $variant: cycles per step, PD $pd_min-$pd_max, PID $pid_min-$pid_max" \
    "($((pd_max / 10)) us and $((pid_max / 10)) us at 10 MIPS)"
  longest=$((pd_max > pid_max ? pd_max : pid_max))
  check "$variant: the longest step ($longest cycles) within 20 % of the 1 kHz period (2000)" \
    [ "$longest" -le 2000 ]
  if [ "$pd_max" -le 1000 ]; then
    echo "$variant: the PD fits the 10 kHz period (1000 cycles) with $((1000 - pd_max)) to spare"
  else
    echo "$variant: the PD misses the 10 kHz period (1000 cycles) by $((pd_max - 1000)) cycles"
  fi
done

# 4. The skeleton: the default scenario's PD, a 39 mm step reference (711 counts), 6 samples.
cfg="$work/config"
printf '[controller]\nkind = "pd_microcontroller"\nfirmware = true\n' >"$work/pd.toml"
"$bin" firmware "$work/pd.toml" --out "$cfg" >/dev/null || exit 1
samples=6
reference=711
if build "$work/skeleton" skeleton CONFIG_DIR="$cfg" SKELETON_CFLAGS=-DHS_SERVO_REFERENCE_COUNTS=$reference; then
  # The interrupts come at 10000-cycle intervals after the set-up: stop after the 6th.
  gpsim_run "$work/skeleton/hs_servo_pic18.cod" $((10000 * samples + 5000)) "$work/skeleton.gpsim" \
    _CCPR1L _CCP1CON _LATB
  servo=$(awk '$1 == "_servo" {print $2; exit}' "$work/skeleton/hs_servo_pic18.map")
  python3 - "$work/skeleton.gpsim" "$work/skeleton.gpsim.out" "$servo" $samples >"$work/skeleton.txt" <<'EOF'
import re, sys
log, dump, servo, n = open(sys.argv[1]).read(), open(sys.argv[2]).read(), int(sys.argv[3], 16), int(sys.argv[4])
ram = {}
for m in re.finditer(r'^([0-9a-f]{4}):  ((?:[0-9a-f]{2} ){16})', dump, re.M):
    for i, x in enumerate(m.group(2).split()):
        ram[int(m.group(1), 16) + i] = int(x, 16)
word = lambda a: ram[a] | ram[a + 1] << 8
# hs_servo: config (11 bytes: five int16, input_frac_bits), state (started 1, y_prev 2, v_q8 4,
# i_q18 4, v_rem_q20 2), pending[1] (2), next (1), samples (2), last_measured (2): SDCC packs
# structs without padding.
samples, measured = word(servo + 27), word(servo + 29)
writes, cycle = [], None  # (cycle, value, register), from each instruction's "Wrote:" lines
for line in log.split('\n'):
    m = re.match(r'(0x[0-9A-F]+) ', line)
    if m:
        cycle = m.group(1)
    m = re.match(r'  Wrote: (0x[0-9A-F]+) to _(CCPR1L|CCP1CON|LATB)\(', line)
    if m:
        writes.append((cycle, m.group(1), m.group(2)))
duty_cycles = sorted({int(c, 16) for c, v, r in writes if r == 'CCPR1L'})
periods = [b - a for a, b in zip(duty_cycles[1:], duty_cycles[2:])]  # the first is the set-up's
last = {}
for c, v, r in writes:
    last[r] = int(v, 16)
duty = last['CCPR1L'] << 2 | (last['CCP1CON'] >> 4 & 3)
direction = last['LATB'] >> 1 & 1
print(samples, measured, duty, direction, ' '.join(map(str, periods)))
EOF
  read -r got_samples measured duty direction periods <"$work/skeleton.txt"
  check "skeleton: $samples sample interrupts ran (got ${got_samples:-none})" [ "${got_samples:-0}" -eq $samples ]
  check "skeleton: the sample period is 10000 cycles, 1 ms at 10 MIPS (got: ${periods:-none})" \
    python3 -c "import sys; p=sys.argv[1:]; sys.exit(0 if p and all(x == '10000' for x in p) else 1)" $periods
  # The host's step on the same readings: the duty applied at sample N is the command of N - 2
  # (one sample of delay).
  cat >"$work/host_skeleton.c" <<EOF
#include <stdio.h>
#include "hs_pid.h"
#include "hs_pid_config.h"
int main(void) {
  const hs_pid_config c = HS_PID_CONFIG;
  hs_pid_state s;
  int16_t u = 0;
  int k;
  hs_pid_init(&s);
  for (k = 0; k + 1 < $samples; ++k) u = hs_pid_step(&c, &s, $reference, ${measured:-0});
  printf("%d %d\n", u < 0 ? -u : u, u < 0);
  return 0;
}
EOF
  cc -std=c99 -Wall -Wextra -Werror -I"$src/firmware" -I"$cfg" -o "$work/host_skeleton" \
    "$work/host_skeleton.c" "$src/firmware/hs_pid.c" &&
    read -r want_duty want_direction < <("$work/host_skeleton")
  echo "skeleton: ADC reading $measured, reference $reference: duty $duty, direction $direction" \
    "(host: duty ${want_duty:-?}, direction ${want_direction:-?})"
  check "skeleton: the PWM duty and direction pin are the host's command" \
    [ "$duty" = "${want_duty:-x}" -a "$direction" = "${want_direction:-x}" ]
else
  check "the skeleton builds" false
fi

echo "pic18: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
