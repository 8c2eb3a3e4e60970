/* The products of firmware/hs_pid.c on the PIC18's 8 x 8 hardware multiplier (MULWF) rather than
 * SDCC's 32 x 32 __mullong: the port header of the MULWF build (firmware/pic18/Makefile, MULWF=1,
 * passes -DHS_PID_PORT_HEADER='"hs_pid_pic18_mulwf.h"'). The products are exact, so the outputs
 * are those of the plain C build bit for bit (tests/pic18_test.sh checks it). */
#ifndef HS_PID_PIC18_MULWF_H
#define HS_PID_PIC18_MULWF_H

#include "hs_mul_pic18.h"

#define HS_MUL_S16_S16(a, b) hs_mul_s16_s16((int16_t)(a), (int16_t)(b))
#define HS_MUL_S16_S32(a, b) hs_mul_s16_s32((int16_t)(a), (int32_t)(b))

#endif
