/* hydroservo firmware: a fixed-point PID (PD with ki = 0) for 8-bit microcontrollers such as the
 * PIC18F458 of the paper, in plain C99 (no float, no heap, no globals, no division in the step).
 *
 * Units are the microcontroller's own: the measured position y and the reference r in ADC counts
 * (0 .. 2^bits - 1, bits from 1 to 16), the output in signed PWM counts (-out_max .. out_max: a
 * duty plus a direction bit). The host converts gains from engineering units (ConvertGains in
 * src/control/firmware_gains.h). An ADC of 12 to 16 bits reads k = bits - 11 bits finer than the
 * 11-bit counts the gains and the velocity are in (input_frac_bits = k): its counts are 11-bit
 * counts in Qk, 0 .. 2^(11 + k) - 1, and every product with them is shifted back by k.
 *
 * Formats (Qn: the integer is the value times 2^n):
 *   kp_q8   output counts per count of error                       int16, Q8   (|Kp| < 128)
 *   ki_q18  output counts per (count of error x sample)            int16, Q18  (|Ki| < 2^-3)
 *   kd_q4   output counts per (count per sample) of velocity       int16, Q4   (|Kd| < 2048)
 *   a_q12   derivative filter pole exp(-T / tau)                    int16, Q12  (0 .. 4096)
 *   v_q8    filtered velocity, counts per sample                    int32, Q8, saturated at
 *                                                                   +-HS_V_MAX_Q8 (256 counts)
 *   i_q18   integral, output counts                                 int32, Q18, clamped to
 *                                                                   +-out_max (anti-windup)
 *
 * Scaling and overflow, for k = 0 (inputs clamped to 0 .. 2047, so |e|, |dy| <= 2047;
 * out_max <= 2047):
 *   a_q12 v_q8 + (4096 - a_q12) dy 2^8   a convex combination scaled by 2^12 of |v_q8| <= 2^16
 *    + v_rem_q20                         and |dy 2^8| <= 524032: at most 4096 * 524032
 *                                        = 2146435072, + 2048 of carried remainder + 2048 to
 *                                        round, < 2^31 - 1 (the step forms it as
 *                                        a_q12 (v_q8 - dy 2^8) + dy 2^20 + v_rem_q20, one
 *                                        product, whose terms may leave int32: modulo 2^32)
 *   kp_q8 e                              <= 32768 * 2047 < 2^26
 *   kd_q4 v_q8                           within [-32768 * 65535, 32767 * 65535]
 *                                        = [-2147450880, 2147385345], inside int32
 *   ki_q18 e                             <= 2^26 per sample; i_q18 <= 2047 * 2^18 < 2^29, and
 *                                        i + step is saturated before it is formed
 * so no intermediate leaves int32 but the velocity filter's two terms, whose sum is formed modulo
 * 2^32 and is inside int32 (the tests run every (e, dy) pair at the extreme states against a
 * 64-bit reference). For k = 1 .. 5 the inputs are clamped to 0 .. 2^(11 + k) - 1, so |e|, |dy|
 * < 2^(11 + k) <= 65536 in Qk, and the bounds are the same ones in Qk:
 *   dy 2^(8 - k)                         |.| <= (2^(11 + k) - 1) 2^(8 - k) <= 524280 (k = 5),
 *                                        the Q8 velocity step (exact: k <= 8); the filter's
 *                                        convex combination is at most 4096 * 524280 + 4096
 *                                        = 2147454976 < 2^31 - 1
 *   kp_q8 e                              <= 32768 * 65535 = 2147450880 < 2^31 - 1 in Q(8 + k),
 *                                        shifted by k to Q8: |kp_q8 e / 2^k| < 2^26 as above
 *   ki_q18 e                             likewise in Q(18 + k), shifted by k to Q18
 * The filtered velocity is rounded to Q8 and its remainder (|.| <= 2048 in Q20) carried into the
 * next step: it stays within one Q8 count of the exact filter's and has no dead band at rest.
 * Shifts of negative values round toward minus infinity (hs_asr), as the 64-bit reference of the
 * tests does, the same on every compiler, whatever it does with >> on a negative int.
 */
#ifndef HS_PID_H
#define HS_PID_H

#include <stdint.h>

/* A memory-space qualifier for the pointers the functions take, empty in standard C. A compiler
 * whose plain pointers are generic can be told where the structs live: the PIC18 builds
 * (firmware/pic18/Makefile) pass -DHS_PID_DATA=__data, so that SDCC reads them through FSR
 * registers rather than its generic-pointer routines (the structs must then be in data RAM). */
#ifndef HS_PID_DATA
#define HS_PID_DATA
#endif

#define HS_V_MAX_Q8 ((int32_t)65535)
#define HS_INPUT_MAX 2047        /* the largest input in 11-bit counts: 2^(11 + k) - 1 in Qk */
#define HS_INPUT_FRAC_BITS_MAX 5 /* a 16-bit ADC */

typedef struct {
  int16_t kp_q8;
  int16_t ki_q18;
  int16_t kd_q4;
  int16_t a_q12;
  int16_t out_max; /* output saturation, PWM counts (1023 for a 10-bit duty), <= 2047 */
  /* k: the inputs' fraction bits, adc_bits - 11 for a 12- to 16-bit ADC, 0 for up to 11 bits;
   * at most HS_INPUT_FRAC_BITS_MAX (the step takes a larger one as that). */
  uint8_t input_frac_bits;
} hs_pid_config;

typedef struct {
  uint8_t started;
  uint16_t y_prev;
  int32_t v_q8;
  int32_t i_q18;
  int16_t v_rem_q20; /* what rounding v_q8 left, Q20, -2048 .. 2047: carried into the next step */
} hs_pid_state;

/* Clears the state: the first step takes no derivative. */
void hs_pid_reset(HS_PID_DATA hs_pid_state* s);
/* Same as reset; kept as the CMSIS-style entry point. */
void hs_pid_init(HS_PID_DATA hs_pid_state* s);
/* One sample: returns the output in PWM counts, saturated to +-out_max. The inputs, ADC counts
 * (never negative), are clamped to at most 2^(11 + input_frac_bits) - 1. */
int16_t hs_pid_step(const HS_PID_DATA hs_pid_config* c, HS_PID_DATA hs_pid_state* s,
                    uint16_t reference, uint16_t measured);

#endif
