# hydroservo's firmware for the PIC18F458 (the paper's controller), with SDCC's pic16 port and
# gputils. Debian's sdcc has no PIC ports: scripts/build-sdcc-pic16.sh builds one and prints its
# prefix.
#
#   make -C firmware/pic18 SDCC_PREFIX=$(scripts/build-sdcc-pic16.sh) CONFIG_DIR=DIR [MULWF=1]
#
# builds OUT/hs_servo_pic18.hex (and .cod for gpsim), the servo skeleton of skeleton/, with the
# hs_pid_config.h that `hydroservo firmware SCENARIO --out DIR` wrote in DIR. MULWF=1 takes the
# 16 x 16 products of hs_pid.c to the hardware multiplier (hs_mul_pic18.asm): the same outputs,
# fewer cycles. Test programs (tests/pic18_test.sh):
#   replay     PIL_INPUTS_DIR=DIR with make_pil_inputs' pil_inputs.h: test/pic18_replay.c
#   mul_test   MUL_INPUTS_DIR=DIR with mul_inputs.h: test/pic18_mul_test.c
# Everything is written to OUT (default: out/ here, or out-mulwf/).

ifndef SDCC_PREFIX
$(error SDCC_PREFIX is not set: the prefix scripts/build-sdcc-pic16.sh prints)
endif

MULWF ?= 0
ifeq ($(MULWF),1)
OUT ?= out-mulwf
else
OUT ?= out
endif

here := $(dir $(abspath $(lastword $(MAKEFILE_LIST))))
firmware := $(abspath $(here)..)
SDCC := $(SDCC_PREFIX)/bin/sdcc
LIBDIR := $(SDCC_PREFIX)/share/sdcc/lib/pic16
LKR ?= /usr/share/gputils/lkr/18f458_g.lkr
GPASM ?= gpasm
GPLINK ?= gplink

# The structs hs_pid_step reads live in data RAM: 2-byte pointers, not SDCC's generic ones.
# -Wa,-w1: gpasm keeps warnings and errors, not its note on each default destination.
CFLAGS := -mpic16 -p18f458 --std-c99 --no-warn-non-free -Wa,-w1 -DHS_PID_DATA=__data \
  -I$(firmware) -I$(here)
objects := $(OUT)/hs_pid.o $(OUT)/p18f458_sfr.o
ifeq ($(MULWF),1)
CFLAGS += -DHS_PID_PORT_HEADER='"hs_pid_pic18_mulwf.h"'
objects += $(OUT)/hs_mul_pic18.o
endif
# crt0i initialises the static data (crt0iz would also clear RAM up to 0xEFF, beyond the 18F458's
# 1536 bytes); libsdcc has the generic-pointer, shift and __mullong routines.
link = $(GPLINK) -q -m -w -r -I$(LIBDIR) -s $(LKR) -o $@ $(LIBDIR)/crt0i.o $^ \
  $(LIBDIR)/libsdcc.lib $(LIBDIR)/libc18f.lib

.PHONY: skeleton replay mul_test
skeleton: $(OUT)/hs_servo_pic18.hex
replay: $(OUT)/pic18_replay.hex
mul_test: $(OUT)/pic18_mul_test.hex

$(OUT):
	mkdir -p $@

$(OUT)/hs_pid.o: $(firmware)/hs_pid.c $(firmware)/hs_pid.h $(firmware)/hs_mul_bytes.h $(wildcard $(here)*.h) | $(OUT)
	$(SDCC) $(CFLAGS) -c $< -o $@

$(OUT)/p18f458_sfr.o: $(here)p18f458_sfr.c $(here)p18f458_sfr.h | $(OUT)
	$(SDCC) $(CFLAGS) -c $< -o $@

$(OUT)/hs_mul_pic18.o: $(here)hs_mul_pic18.asm | $(OUT)
	$(GPASM) -q -c -o $@ $<

$(OUT)/hs_servo_pic18.o: $(here)skeleton/hs_servo_pic18.c $(wildcard $(here)*.h) | $(OUT)
	$(if $(CONFIG_DIR),,$(error CONFIG_DIR is not set: the folder of `hydroservo firmware --out`))
	$(SDCC) $(CFLAGS) $(SKELETON_CFLAGS) -I$(CONFIG_DIR) -c $< -o $@

$(OUT)/hs_servo_pic18.hex: $(OUT)/hs_servo_pic18.o $(objects)
	$(link)

$(OUT)/pic18_replay.o: $(here)test/pic18_replay.c $(wildcard $(here)*.h) | $(OUT)
	$(if $(PIL_INPUTS_DIR),,$(error PIL_INPUTS_DIR is not set: the folder of pil_inputs.h))
	$(SDCC) $(CFLAGS) -I$(here)test/include -I$(PIL_INPUTS_DIR) -c $< -o $@

$(OUT)/pic18_replay.hex: $(OUT)/pic18_replay.o $(objects)
	$(link)

$(OUT)/pic18_mul_test.o: $(here)test/pic18_mul_test.c $(here)hs_mul_pic18.h $(firmware)/hs_mul_bytes.h \
  | $(OUT)
	$(if $(MUL_INPUTS_DIR),,$(error MUL_INPUTS_DIR is not set: the folder of mul_inputs.h))
	$(SDCC) $(CFLAGS) -I$(MUL_INPUTS_DIR) -c $< -o $@

$(OUT)/pic18_mul_test.hex: $(OUT)/pic18_mul_test.o $(OUT)/hs_mul_pic18.o $(OUT)/p18f458_sfr.o
	$(link)
