/* The firmware's step on a PIC18F458 (in gpsim), on the recorded input sequence of pil_inputs.h
 * (tests/pil/make_pil_inputs): for each configuration and sample, writes the output and the
 * cycles the step took to LATD, low byte first (tests/pic18_test.sh reads gpsim's log of those
 * writes), then stops in pic18_replay_done.
 *
 * Timer1 counts instruction cycles (Fosc/4, prescaler 1:1), on from just before the call to just
 * after it (stopped, so that its two bytes are read without a carry between them); the count of an
 * empty on-off pair is taken off, so a step's count is the call alone, argument passing
 * included. */
#include <stdint.h>

#include "hs_pid.h"
#include "p18f458_sfr.h"
#include "pil_inputs.h"

static void timer1_clear(void) {
  TMR1H = 0; /* buffered until TMR1L is written */
  TMR1L = 0;
}

static uint16_t timer1_read(void) {
  const uint8_t low = TMR1L; /* latches TMR1H (RD16) */
  return (uint16_t)((uint16_t)TMR1H << 8 | low);
}

static void emit16(uint16_t v) {
  LATD = (uint8_t)v;
  LATD = (uint8_t)(v >> 8);
}

/* gpsim's breakpoint: the run is over. */
void pic18_replay_done(void) {
  for (;;) {
  }
}

void main(void) {
  hs_pid_state state;
  hs_pid_config config;
  uint16_t k;
  uint16_t overhead;
  uint8_t c;
  TRISD = 0;
  T1CON = HS_TCON_RD16;
  timer1_clear();
  T1CON = HS_TCON_RD16 | HS_TCON_ON;
  T1CON = HS_TCON_RD16;
  overhead = timer1_read();
  emit16(overhead);
  for (c = 0; c < PIL_CONFIGS; ++c) {
    /* Field by field: SDCC turns a struct assignment into a call of __memcpy. */
    config.kp_q8 = kPilConfigs[c].kp_q8;
    config.ki_q18 = kPilConfigs[c].ki_q18;
    config.kd_q4 = kPilConfigs[c].kd_q4;
    config.a_q12 = kPilConfigs[c].a_q12;
    config.out_max = kPilConfigs[c].out_max;
    config.input_frac_bits = kPilConfigs[c].input_frac_bits;
    hs_pid_init(&state);
    for (k = 0; k < PIL_STEPS; ++k) {
      const int16_t r = kPilReference[k];
      const int16_t y = kPilMeasured[k];
      int16_t u;
      uint16_t cycles;
      timer1_clear();
      T1CON = HS_TCON_RD16 | HS_TCON_ON;
      u = hs_pid_step(&config, &state, r, y);
      T1CON = HS_TCON_RD16;
      cycles = (uint16_t)(timer1_read() - overhead);
      emit16((uint16_t)u);
      emit16(cycles);
    }
  }
  pic18_replay_done();
}
