/* Exact signed products from byte products, in portable C, for a compiler whose own code for
 * (int32_t)a * (int32_t)b is a 32 x 32 library call: SDCC's pic16 port calls its __mullong (about
 * 300 PIC18 cycles) where the PIC18 multiplies bytes in hardware. firmware/hs_pid.c takes them
 * under SDCC; other compilers (gcc, avr-gcc) have a widening 16 x 16 multiply of their own, which
 * is faster (on the ATmega328P, avr-gcc -Os, these made the longest step 1561 cycles instead of
 * 1097). tests/pic18_test.sh runs them on the PIC18 against exact products. */
#ifndef HS_MUL_BYTES_H
#define HS_MUL_BYTES_H

#include <stdint.h>

/* The product of two bytes (0 .. 65025). SDCC's pic16 port emits its MULWF only for the product
 * of two unsigned chars (and calls __mulint for 16-bit operands); elsewhere the operands are
 * widened to unsigned 16 bits, so that the product cannot overflow a 16-bit int. Under SDCC the
 * bytes are promoted to its 16-bit int and 255 * 255 overflows it, undefined in ISO C: this
 * relies on SDCC's MULWF giving the 16-bit unsigned product, which tests/pic18_test.sh checks. */
#ifdef __SDCC
#define HS_MUL_U8(a, b) ((uint16_t)((uint8_t)(a) * (uint8_t)(b)))
#else
#define HS_MUL_U8(a, b) ((uint16_t)((uint16_t)(uint8_t)(a) * (uint16_t)(uint8_t)(b)))
#endif

/* a * b, exact, from the byte products of a_u = a mod 2^16 and b_u = b mod 2^16:
 * a b = a_u b_u - 2^16 b_u [a < 0] - 2^16 a_u [b < 0]  (mod 2^32, and a b fits int32_t). */
static inline int32_t hs_mul_bytes_s16_s16(int16_t a, int16_t b) {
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
  return (int32_t)r; /* read back as two's complement, as hs_pid.c's hs_shl */
}

/* a * b modulo 2^32 (the exact product whenever it fits int32_t), with b = 2^16 h + l (l the
 * unsigned low half, h the signed high half): a b = a l + 2^16 (a h mod 2^16), where
 * a l = a_u l - 2^16 l [a < 0] and a h mod 2^16 = a0 h0 + 2^8 (a0 h1 + a1 h0 mod 2^8). */
static inline int32_t hs_mul_bytes_s16_s32(int16_t a, int32_t b) {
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

#endif
