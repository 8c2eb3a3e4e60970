/* Signed products on the PIC18's 8 x 8 hardware multiplier (MULWF), in hs_mul_pic18.asm, for
 * SDCC's pic16 port. Not reentrant (their operands go through access RAM): call them from the
 * interrupt or from the main line, not from both. */
#ifndef HS_MUL_PIC18_H
#define HS_MUL_PIC18_H

#include <stdint.h>

/* a * b, exact. */
int32_t hs_mul_s16_s16(int16_t a, int16_t b);
/* a * b modulo 2^32: the exact product whenever it fits int32_t. */
int32_t hs_mul_s16_s32(int16_t a, int32_t b);

#endif
