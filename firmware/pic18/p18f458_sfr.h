/* The PIC18F458's special function registers that hydroservo's PIC18 code uses, at the addresses
 * of Microchip's data sheet (PIC18FXX8, DS41159, "Special function register map"), so that no
 * non-free device header is needed. SDCC only (__sfr, __at). One list: this header declares them,
 * p18f458_sfr.c defines them (the linker's symbols, as a device library would), and
 * tests/pic18_test.sh checks every address against gputils' p18f458.inc.
 *
 * The bit masks below are those of the same data sheet's register descriptions. */
#ifndef HS_P18F458_SFR_H
#define HS_P18F458_SFR_H

#ifndef HS_P18F458_SFR
#define HS_P18F458_SFR(name, address) extern __sfr __at(address) name
#endif

HS_P18F458_SFR(PORTA, 0xF80);
HS_P18F458_SFR(PORTB, 0xF81);
HS_P18F458_SFR(LATB, 0xF8A);
HS_P18F458_SFR(LATC, 0xF8B);
HS_P18F458_SFR(LATD, 0xF8C);
HS_P18F458_SFR(TRISA, 0xF92);
HS_P18F458_SFR(TRISB, 0xF93);
HS_P18F458_SFR(TRISC, 0xF94);
HS_P18F458_SFR(TRISD, 0xF95);
HS_P18F458_SFR(PIE1, 0xF9D);
HS_P18F458_SFR(PIR1, 0xF9E);
HS_P18F458_SFR(IPR1, 0xF9F);
HS_P18F458_SFR(PIE2, 0xFA0);
HS_P18F458_SFR(PIR2, 0xFA1);
HS_P18F458_SFR(IPR2, 0xFA2);
HS_P18F458_SFR(T3CON, 0xFB1);
HS_P18F458_SFR(TMR3L, 0xFB2);
HS_P18F458_SFR(TMR3H, 0xFB3);
HS_P18F458_SFR(ECCP1CON, 0xFBA);
HS_P18F458_SFR(ECCPR1L, 0xFBB);
HS_P18F458_SFR(ECCPR1H, 0xFBC);
HS_P18F458_SFR(CCP1CON, 0xFBD);
HS_P18F458_SFR(CCPR1L, 0xFBE);
HS_P18F458_SFR(CCPR1H, 0xFBF);
HS_P18F458_SFR(ADCON1, 0xFC1);
HS_P18F458_SFR(ADCON0, 0xFC2);
HS_P18F458_SFR(ADRESL, 0xFC3);
HS_P18F458_SFR(ADRESH, 0xFC4);
HS_P18F458_SFR(T2CON, 0xFCA);
HS_P18F458_SFR(PR2, 0xFCB);
HS_P18F458_SFR(TMR2, 0xFCC);
HS_P18F458_SFR(T1CON, 0xFCD);
HS_P18F458_SFR(TMR1L, 0xFCE);
HS_P18F458_SFR(TMR1H, 0xFCF);
HS_P18F458_SFR(RCON, 0xFD0);
HS_P18F458_SFR(T0CON, 0xFD5);
HS_P18F458_SFR(TMR0L, 0xFD6);
HS_P18F458_SFR(TMR0H, 0xFD7);
HS_P18F458_SFR(INTCON, 0xFF2);
/* Registers SDCC's own libraries name (crt0i, the generic-pointer and EEPROM access routines of
 * libsdcc): a device library would define them. */
HS_P18F458_SFR(EECON1, 0xFA6);
HS_P18F458_SFR(EECON2, 0xFA7);
HS_P18F458_SFR(EEDATA, 0xFA8);
HS_P18F458_SFR(EEADR, 0xFA9);
HS_P18F458_SFR(PREINC1, 0xFE4);
HS_P18F458_SFR(WREG, 0xFE8);
HS_P18F458_SFR(FSR0L, 0xFE9);
HS_P18F458_SFR(FSR0H, 0xFEA);
HS_P18F458_SFR(POSTINC0, 0xFEE);
HS_P18F458_SFR(INDF0, 0xFEF);
HS_P18F458_SFR(PRODL, 0xFF3);
HS_P18F458_SFR(PRODH, 0xFF4);
HS_P18F458_SFR(TABLAT, 0xFF5);
HS_P18F458_SFR(TBLPTRL, 0xFF6);
HS_P18F458_SFR(TBLPTRH, 0xFF7);
HS_P18F458_SFR(TBLPTRU, 0xFF8);

/* INTCON */
#define HS_INTCON_GIEH 0x80u /* GIE/GIEH: global (high-priority) interrupt enable */
/* INTCON: Timer0 */
#define HS_INTCON_TMR0IE 0x20u
#define HS_INTCON_TMR0IF 0x04u
/* T0CON: on, 16 bits, Fosc/4, no prescaler (PSA = 1) */
#define HS_T0CON_ON_16BIT_NO_PRESCALER 0x88u
/* RCON */
#define HS_RCON_IPEN 0x80u /* interrupt priority levels on */
/* T1CON */
#define HS_TCON_RD16 0x80u /* 16-bit reads and writes in one operation */
#define HS_TCON_ON 0x01u   /* TMRxON */
/* T2CON */
#define HS_T2CON_ON 0x04u /* TMR2ON, prescaler 1:1 with T2CKPS = 00 */
/* CCP1CON */
#define HS_CCP_PWM 0x0Cu        /* CCP1M = 11xx: PWM */
#define HS_CCP1CON_DC1B_SHIFT 4 /* DC1B1:DC1B0, the duty's two low bits */
/* ADCON0 */
#define HS_ADCON0_ADCS_64TOSC 0x80u /* ADCS1:ADCS0 = 10, with ADCS2 = 1: Fosc/64 */
#define HS_ADCON0_CHS_SHIFT 3       /* CHS2:CHS0 */
#define HS_ADCON0_GO 0x04u          /* GO/DONE */
#define HS_ADCON0_ADON 0x01u
/* ADCON1 */
#define HS_ADCON1_ADFM 0x80u     /* right-justified result */
#define HS_ADCON1_ADCS2 0x40u    /* with ADCS1:ADCS0 = 10: Fosc/64 */
#define HS_ADCON1_AN0_ONLY 0x0Eu /* PCFG3:PCFG0 = 1110: AN0 analog, Vref = Vdd, Vss */

#endif
