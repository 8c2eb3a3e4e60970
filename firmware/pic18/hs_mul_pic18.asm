; Signed products on the PIC18's 8 x 8 hardware multiplier (MULWF), for SDCC's pic16 port, whose
; own code calls its 32 x 32 __mullong for every product of two 16-bit numbers (the plain build
; forms them from byte products in C instead, firmware/hs_mul_bytes.h: exact too, slower):
;   int32_t hs_mul_s16_s16(int16_t a, int16_t b);   a * b, exact
;   int32_t hs_mul_s16_s32(int16_t a, int32_t b);   a * b modulo 2^32: exact whenever it fits
;
; hs_mul_s16_s16, with a_u = a mod 2^16 and b_u = b mod 2^16 (the data sheet's signed 16 x 16
; multiply): a b = a_u b_u - 2^16 b_u [a < 0] - 2^16 a_u [b < 0]   (mod 2^32); a_u b_u takes the
; four byte products.
; hs_mul_s16_s32, two's complement modulo 2^32, with B = b mod 2^32:
;   a * b = (a_u - 2^16 [a < 0]) B = a_u B - 2^16 B [a < 0]   (mod 2^32)
; a_u B takes the seven byte products a_i b_j with i + j <= 3 (of a0 b3 and a1 b2 only the low
; byte counts); for a < 0 the low half of B is taken from the upper half of the result.
;
; SDCC's calling convention (small stack model): the caller pushes the arguments last first and
; high byte first through POSTDEC1, so on entry a0 a1 b0 b1 (b2 b3) sit at FSR1 + 1, + 2, ..., and
; the caller pops them; a 32-bit result goes back in FSR0L:PRODH:PRODL:WREG. The operands are
; copied to access RAM of this module: not reentrant (call it from the interrupt or from the main
; line, not from both), as SDCC's own non-reentrant helpers.

        list    p=18f458
        radix   dec

WREG    equ     0xFE8
PRODL   equ     0xFF3
PRODH   equ     0xFF4
FSR0L   equ     0xFE9
PLUSW1  equ     0xFE3

        global  _hs_mul_s16_s16
        global  _hs_mul_s16_s32

hs_mul_scratch  udata_acs
a0      res     1
a1      res     1
b0      res     1
b1      res     1
b2      res     1
b3      res     1
p0      res     1
p1      res     1
p2      res     1
p3      res     1

hs_mul_code     code
_hs_mul_s16_s16:
        movlw   1
        movff   PLUSW1, a0
        movlw   2
        movff   PLUSW1, a1
        movlw   3
        movff   PLUSW1, b0
        movlw   4
        movff   PLUSW1, b1
        ; a0 b0 -> p1:p0, a1 b1 -> p3:p2
        movf    a0, W, A
        mulwf   b0, A
        movff   PRODL, p0
        movff   PRODH, p1
        movf    a1, W, A
        mulwf   b1, A
        movff   PRODL, p2
        movff   PRODH, p3
        ; + a0 b1 and + a1 b0 at byte 1
        movf    a0, W, A
        mulwf   b1, A
        movf    PRODL, W, A
        addwf   p1, F, A
        movf    PRODH, W, A
        addwfc  p2, F, A
        movlw   0
        addwfc  p3, F, A
        movf    a1, W, A
        mulwf   b0, A
        movf    PRODL, W, A
        addwf   p1, F, A
        movf    PRODH, W, A
        addwfc  p2, F, A
        movlw   0
        addwfc  p3, F, A
        ; a < 0: - 2^16 b_u; b < 0: - 2^16 a_u
        btfss   a1, 7, A
        bra     a_positive
        movf    b0, W, A
        subwf   p2, F, A
        movf    b1, W, A
        subwfb  p3, F, A
a_positive:
        btfss   b1, 7, A
        bra     result
        movf    a0, W, A
        subwf   p2, F, A
        movf    a1, W, A
        subwfb  p3, F, A
        bra     result

_hs_mul_s16_s32:
        movlw   1
        movff   PLUSW1, a0
        movlw   2
        movff   PLUSW1, a1
        movlw   3
        movff   PLUSW1, b0
        movlw   4
        movff   PLUSW1, b1
        movlw   5
        movff   PLUSW1, b2
        movlw   6
        movff   PLUSW1, b3
        ; a0 b0 -> p1:p0, a0 b2 -> p3:p2, low(a0 b3) -> p3
        movf    a0, W, A
        mulwf   b0, A
        movff   PRODL, p0
        movff   PRODH, p1
        mulwf   b2, A
        movff   PRODL, p2
        movff   PRODH, p3
        mulwf   b3, A
        movf    PRODL, W, A
        addwf   p3, F, A
        ; + a0 b1 at byte 1
        movf    a0, W, A
        mulwf   b1, A
        movf    PRODL, W, A
        addwf   p1, F, A
        movf    PRODH, W, A
        addwfc  p2, F, A
        movlw   0
        addwfc  p3, F, A
        ; + a1 b0 at byte 1
        movf    a1, W, A
        mulwf   b0, A
        movf    PRODL, W, A
        addwf   p1, F, A
        movf    PRODH, W, A
        addwfc  p2, F, A
        movlw   0
        addwfc  p3, F, A
        ; + a1 b1 at byte 2, + low(a1 b2) at byte 3
        movf    a1, W, A
        mulwf   b1, A
        movf    PRODL, W, A
        addwf   p2, F, A
        movf    PRODH, W, A
        addwfc  p3, F, A
        movf    a1, W, A
        mulwf   b2, A
        movf    PRODL, W, A
        addwf   p3, F, A
        ; a < 0: - 2^16 B
        btfss   a1, 7, A
        bra     result
        movf    b0, W, A
        subwf   p2, F, A
        movf    b1, W, A
        subwfb  p3, F, A
result:
        movff   p3, FSR0L
        movff   p2, PRODH
        movff   p1, PRODL
        movf    p0, W, A
        return

        end
