#include "hs_pid.h"

/* A port may name a header (-DHS_PID_PORT_HEADER='"file.h"') that defines the products below
 * with an exact multiply of its own: firmware/pic18/hs_pid_pic18_mulwf.h puts them on the PIC18's
 * hardware multiplier in assembly. Its HS_MUL_S16_S32 is a product modulo 2^32. */
#ifdef HS_PID_PORT_HEADER
#include HS_PID_PORT_HEADER
#endif

/* Without one: SDCC's byte products (hs_mul_bytes.h), the compiler's own multiply elsewhere. */
#if !defined(HS_MUL_S16_S16) && defined(__SDCC)
#include "hs_mul_bytes.h"
#define HS_MUL_S16_S16(a, b) hs_mul_bytes_s16_s16((int16_t)(a), (int16_t)(b))
#define HS_MUL_S16_S32(a, b) hs_mul_bytes_s16_s32((int16_t)(a), (int32_t)(b))
#endif
/* a * b for 16-bit a and b. */
#ifndef HS_MUL_S16_S16
#define HS_MUL_S16_S16(a, b) ((int32_t)(a) * (int32_t)(b))
#endif
/* a * b modulo 2^32 for a 16-bit a and a 32-bit b (in unsigned arithmetic: hs_pid_step sums a
 * product that may leave int32_t with a term that brings it back). */
#ifndef HS_MUL_S16_S32
#define HS_MUL_S16_S32(a, b) ((int32_t)((uint32_t)(int32_t)(a) * (uint32_t)(int32_t)(b)))
#endif

/* x / 2^n rounded toward minus infinity, for any sign of x: what an arithmetic shift does,
 * written so that it does not depend on the compiler's choice for negative values (for x < 0,
 * ~x = -x - 1 >= 0 and ~(~x >> n) = -floor((-x - 1) / 2^n) - 1 = floor(x / 2^n)). */
static inline int32_t hs_asr(int32_t x, uint8_t n) { return x >= 0 ? (x >> n) : ~(~x >> n); }

/* x * 2^n, for any sign of x, the product within int32_t: the bits shifted as unsigned (a signed
 * left shift of a negative value is undefined) and read back as two's complement (conversion of
 * an unsigned value above INT32_MAX is implementation-defined in C99 6.3.1.3; gcc, clang, avr-gcc
 * and SDCC wrap it modulo 2^32). SDCC compiles it to byte moves, where x * 256 calls __mullong. */
static inline int32_t hs_shl(int32_t x, uint8_t n) { return (int32_t)((uint32_t)x << n); }

static inline int32_t hs_clamp(int32_t x, int32_t lo, int32_t hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

/* gain * (r - y) / 2^k, the error in Qk times a gain, rounded toward minus infinity: up to 11
 * bits (k = 0) the error fits 16 bits and needs no shift; above, the product is formed in 32. */
static inline int32_t hs_mul_error(int16_t gain, uint16_t r, uint16_t y, uint8_t k) {
  if (k == 0) return HS_MUL_S16_S16(gain, (int16_t)(r - y));
  return hs_asr(HS_MUL_S16_S32(gain, (int32_t)r - (int32_t)y), k);
}

void hs_pid_reset(HS_PID_DATA hs_pid_state* s) {
  s->started = 0;
  s->y_prev = 0;
  s->v_q8 = 0;
  s->i_q18 = 0;
  s->v_rem_q20 = 0;
}

void hs_pid_init(HS_PID_DATA hs_pid_state* s) { hs_pid_reset(s); }

int16_t hs_pid_step(const HS_PID_DATA hs_pid_config* c, HS_PID_DATA hs_pid_state* s,
                    uint16_t reference, uint16_t measured) {
  const uint8_t k =
      c->input_frac_bits < HS_INPUT_FRAC_BITS_MAX ? c->input_frac_bits : HS_INPUT_FRAC_BITS_MAX;
  /* In 16 bits, where an 8-bit core's compares cost half those of 32 (2^(11 + k) - 1 <= 65535). */
  const uint16_t in_max =
      k == 0 ? HS_INPUT_MAX : (uint16_t)((((uint32_t)HS_INPUT_MAX + 1u) << k) - 1u);
  const uint16_t y = measured > in_max ? in_max : measured;
  const uint16_t r = reference > in_max ? in_max : reference;
  const int16_t out_max = c->out_max;
  int32_t v_q8 = s->v_q8;
  int32_t u_q8;
  if (s->started) {
    /* a v + (4096 - a) dy 2^(8 - k) = a (v - dy 2^(8 - k)) + dy 2^(20 - k): one product. Its two
     * terms may leave int32_t where their sum does not, so the sum is formed modulo 2^32 (as
     * hs_shl does). Up to 11 bits (k = 0) dy fits 16 bits and dy 2^20 is (dy 2^4 mod 2^16) 2^16:
     * a shift by 16 is a move of bytes, where an 8-bit core loops over a shift by a count. */
    int32_t filtered;
    int16_t rem_q20;
    if (k == 0) {
      const int16_t dy = (int16_t)(y - s->y_prev);
      filtered = (int32_t)((uint32_t)HS_MUL_S16_S32(c->a_q12, v_q8 - hs_shl(dy, 8)) +
                           ((uint32_t)(uint16_t)((uint16_t)dy << 4) << 16) +
                           (uint32_t)(int32_t)s->v_rem_q20);
    } else {
      const int32_t dy = (int32_t)y - (int32_t)s->y_prev;
      filtered = (int32_t)((uint32_t)HS_MUL_S16_S32(c->a_q12, v_q8 - hs_shl(dy, (uint8_t)(8 - k))) +
                           ((uint32_t)dy << (20 - k)) + (uint32_t)(int32_t)s->v_rem_q20);
    }
    /* Rounded to Q8, the rest carried into the next step (error feedback): the velocity stays
     * within one Q8 count of the exact filter's for any pole, and decays to 0 with no input.
     * Rounded alone, a v / 4096 rounds back to v once |v| <= 2^11 / (4096 - a): a dead band (10
     * Q8 counts at a = 3896) whose constant D term stalled a PD 0.35 mm short of its target. */
    v_q8 = hs_asr(filtered + 2048, 12);
    /* filtered + 2048 = 2^12 v_q8 + m with 0 <= m < 2^12: m is its low 12 bits, a 16-bit sum. */
    rem_q20 = (int16_t)(((uint16_t)filtered + 2048u) & 0x0FFFu) - 2048;
    if (v_q8 > HS_V_MAX_Q8) {
      v_q8 = HS_V_MAX_Q8;
      rem_q20 = 0;
    } else if (v_q8 < -HS_V_MAX_Q8) {
      v_q8 = -HS_V_MAX_Q8;
      rem_q20 = 0;
    }
    s->v_q8 = v_q8;
    s->v_rem_q20 = rem_q20;
  }
  s->started = 1;
  s->y_prev = y;
  /* P and D in Q8 output counts; the derivative acts on the measurement, not on the error. */
  u_q8 = hs_mul_error(c->kp_q8, r, y, k) - hs_asr(HS_MUL_S16_S32(c->kd_q4, v_q8), 4);
  if (c->ki_q18 != 0) {
    /* Integrate unless the output is saturated and the error would push it further (clamping
     * anti-windup); the integral itself stays within the output range. The P and D part is
     * clamped to 4 out_max first, so that these sums stay within int32_t (without the
     * integral, that clamp cannot change the output: the final one is tighter). */
    const int32_t out_max_q8 = hs_shl(out_max, 8);
    int32_t i_q18 = s->i_q18;
    int32_t u_now;
    const int32_t step = hs_mul_error(c->ki_q18, r, y, k);
    int pushes_out;
    u_q8 = hs_clamp(u_q8, -hs_shl(out_max_q8, 2), hs_shl(out_max_q8, 2));
    u_now = u_q8 + hs_asr(i_q18, 10);
    pushes_out = (u_now >= out_max_q8 && step > 0) || (u_now <= -out_max_q8 && step < 0);
    if (!pushes_out) {
      /* i + step saturated at +-out_max (Q18) without forming a sum beyond it. */
      const int32_t limit = hs_shl(out_max, 18);
      if (step > 0) {
        i_q18 = i_q18 > limit - step ? limit : i_q18 + step;
      } else {
        i_q18 = i_q18 < -limit - step ? -limit : i_q18 + step;
      }
      s->i_q18 = i_q18;
    }
    u_q8 += hs_asr(i_q18, 10);
  }
  /* Round to the nearest count (halves up), then saturate. */
  return (int16_t)hs_clamp(hs_asr(u_q8 + 128, 8), -out_max, out_max);
}
