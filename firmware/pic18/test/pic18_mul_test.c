/* The products of hs_mul_pic18.asm (MULWF) and of hs_mul_bytes.h (C, as SDCC compiles it for the
 * plain build) on a PIC18F458 (in gpsim), for the operand table of mul_inputs.h (tests/pic18_test.sh
 * writes it, extremes included): writes each product of hs_mul_s16_s16, then of hs_mul_s16_s32,
 * then the same two of the C versions, to LATD, low byte first, then stops in
 * pic18_mul_test_done. */
#include <stdint.h>

#include "hs_mul_bytes.h"
#include "hs_mul_pic18.h"
#include "mul_inputs.h"
#include "p18f458_sfr.h"

static void emit32(int32_t v) {
  const uint32_t u = (uint32_t)v;
  LATD = (uint8_t)u;
  LATD = (uint8_t)(u >> 8);
  LATD = (uint8_t)(u >> 16);
  LATD = (uint8_t)(u >> 24);
}

/* gpsim's breakpoint: the run is over. */
void pic18_mul_test_done(void) {
  for (;;) {
  }
}

void main(void) {
  uint16_t k;
  TRISD = 0;
  for (k = 0; k < MUL_COUNT; ++k) emit32(hs_mul_s16_s16(kMulA[k], kMulB16[k]));
  for (k = 0; k < MUL_COUNT; ++k) emit32(hs_mul_s16_s32(kMulA[k], kMulB32[k]));
  for (k = 0; k < MUL_COUNT; ++k) emit32(hs_mul_bytes_s16_s16(kMulA[k], kMulB16[k]));
  for (k = 0; k < MUL_COUNT; ++k) emit32(hs_mul_bytes_s16_s32(kMulA[k], kMulB32[k]));
  pic18_mul_test_done();
}
