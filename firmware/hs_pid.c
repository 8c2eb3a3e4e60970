#include "hs_pid.h"

/* A port may name a header (-DHS_PID_PORT_HEADER='"file.h"') that defines the products below
 * with an exact multiply of its own: firmware/pic18/hs_pid_pic18_mulwf.h puts them on the PIC18's
 * hardware multiplier in assembly. */
#ifdef HS_PID_PORT_HEADER
#include HS_PID_PORT_HEADER
#endif

/* The product of two bytes (0 .. 65025), the brick of the products below: an 8-bit MCU multiplies
 * bytes in hardware, and a compiler that sees int32_t * int32_t calls its 32 x 32 routine (SDCC's
 * __mullong: about 300 PIC18 cycles). SDCC's pic16 port emits its MULWF only for the product of
 * two unsigned chars, and __mulint for 16-bit operands; elsewhere the operands are widened to
 * unsigned 16 bits, so that the product cannot overflow a 16-bit int (the ATmega328P's). */
#ifdef __SDCC
#define HS_MUL_U8(a, b) ((uint16_t)((uint8_t)(a) * (uint8_t)(b)))
#else
#define HS_MUL_U8(a, b) ((uint16_t)((uint16_t)(uint8_t)(a) * (uint16_t)(uint8_t)(b)))
#endif

#ifndef HS_MUL_S16_S16
/* a * b, exact, from the byte products of a_u = a mod 2^16 and b_u = b mod 2^16:
 * a b = a_u b_u - 2^16 b_u [a < 0] - 2^16 a_u [b < 0]  (mod 2^32, and a b fits int32_t). */
static inline int32_t hs_mul_s16_s16(int16_t a, int16_t b) {
  const uint16_t au = (uint16_t)a;
  const uint16_t bu = (uint16_t)b;
  const uint8_t a0 = (uint8_t)au;
  const uint8_t a1 = (uint8_t)(au >> 8);
  const uint8_t b0 = (uint8_t)bu;
  const uint8_t b1 = (uint8_t)(bu >> 8);
  uint16_t high = HS_MUL_U8(a1, b1);
  uint32_t r;
  if (a < 0) high = (uint16_t)(high - bu);
  if (b < 0) high = (uint16_t)(high - au);
  r = (uint32_t)high << 16 | HS_MUL_U8(a0, b0);
  r += (uint32_t)HS_MUL_U8(a0, b1) << 8;
  r += (uint32_t)HS_MUL_U8(a1, b0) << 8;
  return (int32_t)r; /* modulo 2^32, as hs_shl's conversion */
}
#define HS_MUL_S16_S16(a, b) hs_mul_s16_s16((int16_t)(a), (int16_t)(b))
#endif

#ifndef HS_MUL_S16_S32
/* a * b modulo 2^32 (the exact product whenever it fits int32_t), with b = 2^16 h + l (l the
 * unsigned low half, h the signed high half): a b = a l + 2^16 (a h mod 2^16), where
 * a l = a_u l - 2^16 l [a < 0] and a h mod 2^16 = a0 h0 + 2^8 (a0 h1 + a1 h0 mod 2^8). */
static inline int32_t hs_mul_s16_s32(int16_t a, int32_t b) {
  const uint16_t au = (uint16_t)a;
  const uint16_t l = (uint16_t)(uint32_t)b;
  const uint16_t h = (uint16_t)((uint32_t)b >> 16);
  const uint8_t a0 = (uint8_t)au;
  const uint8_t a1 = (uint8_t)(au >> 8);
  const uint8_t l0 = (uint8_t)l;
  const uint8_t l1 = (uint8_t)(l >> 8);
  const uint8_t h0 = (uint8_t)h;
  const uint8_t h1 = (uint8_t)(h >> 8);
  uint16_t high = (uint16_t)(HS_MUL_U8(a1, l1) + HS_MUL_U8(a0, h0) +
                             ((uint16_t)(uint8_t)(HS_MUL_U8(a0, h1) + HS_MUL_U8(a1, h0)) << 8));
  uint32_t r;
  if (a < 0) high = (uint16_t)(high - l);
  r = (uint32_t)high << 16 | HS_MUL_U8(a0, l0);
  r += (uint32_t)HS_MUL_U8(a0, l1) << 8;
  r += (uint32_t)HS_MUL_U8(a1, l0) << 8;
  return (int32_t)r;
}
#define HS_MUL_S16_S32(a, b) hs_mul_s16_s32((int16_t)(a), (int32_t)(b))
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

/* An input clamped to 0 .. HS_INPUT_MAX, in 16 bits (the differences of two fit too). */
static inline int16_t hs_clamp_input(int16_t x) {
  return x < 0 ? 0 : (x > HS_INPUT_MAX ? HS_INPUT_MAX : x);
}

void hs_pid_reset(HS_PID_DATA hs_pid_state* s) {
  s->started = 0;
  s->y_prev = 0;
  s->v_q8 = 0;
  s->i_q18 = 0;
}

void hs_pid_init(HS_PID_DATA hs_pid_state* s) { hs_pid_reset(s); }

int16_t hs_pid_step(const HS_PID_DATA hs_pid_config* c, HS_PID_DATA hs_pid_state* s,
                    int16_t reference, int16_t measured) {
  const int16_t y = hs_clamp_input(measured);
  const int16_t e = (int16_t)(hs_clamp_input(reference) - y);
  const int16_t out_max = c->out_max;
  int32_t v_q8 = s->v_q8;
  int32_t u_q8;
  if (s->started) {
    /* a v + (4096 - a) dy 2^8 = a (v - dy 2^8) + dy 2^20: one product. Its two terms may leave
     * int32_t where their sum does not, so the sum is formed modulo 2^32 (as hs_shl does). */
    const int32_t dy_q8 = hs_shl((int16_t)(y - s->y_prev), 8);
    const int32_t filtered = (int32_t)((uint32_t)HS_MUL_S16_S32(c->a_q12, v_q8 - dy_q8) +
                                       ((uint32_t)dy_q8 << 12));
    v_q8 = hs_clamp(hs_asr(filtered + 2048, 12), -HS_V_MAX_Q8, HS_V_MAX_Q8); /* rounded */
    s->v_q8 = v_q8;
  }
  s->started = 1;
  s->y_prev = y;
  /* P and D in Q8 output counts; the derivative acts on the measurement, not on the error. */
  u_q8 = HS_MUL_S16_S16(c->kp_q8, e) - hs_asr(HS_MUL_S16_S32(c->kd_q4, v_q8), 4);
  if (c->ki_q18 != 0) {
    /* Integrate unless the output is saturated and the error would push it further (clamping
     * anti-windup); the integral itself stays within the output range. The P and D part is
     * clamped to 4 out_max first, so that these sums stay within int32_t (without the
     * integral, that clamp cannot change the output: the final one is tighter). */
    const int32_t out_max_q8 = hs_shl(out_max, 8);
    int32_t i_q18 = s->i_q18;
    int32_t u_now;
    const int32_t step = HS_MUL_S16_S16(c->ki_q18, e);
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
