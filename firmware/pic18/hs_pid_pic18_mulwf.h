/* The products of firmware/hs_pid.c on the PIC18's 8 x 8 hardware multiplier (MULWF) in
 * assembly, rather than the plain build's byte products in C (firmware/hs_mul_bytes.h, which
 * SDCC compiles to MULWF too, with more moves): the port header of the MULWF build
 * (firmware/pic18/Makefile, MULWF=1, passes -DHS_PID_PORT_HEADER='"hs_pid_pic18_mulwf.h"'). The
 * products are exact (HS_MUL_S16_S32 modulo 2^32), so the outputs are those of the plain C build
 * bit for bit (tests/pic18_test.sh checks it). */
#ifndef HS_PID_PIC18_MULWF_H
#define HS_PID_PIC18_MULWF_H

#include "hs_mul_pic18.h"

#define HS_MUL_S16_S16(a, b) hs_mul_s16_s16((int16_t)(a), (int16_t)(b))
#define HS_MUL_S16_S32(a, b) hs_mul_s16_s32((int16_t)(a), (int32_t)(b))

#endif
