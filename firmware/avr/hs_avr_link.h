/* The link between the simulator and the firmware on the ATmega328P in the closed loop
 * ([controller] target = "atmega328p"): what the host writes, where the firmware reads it, and
 * where the command comes back. Shared by firmware/avr/hs_avr_main.c and the host
 * (src/mcu/avr_target.cc), so the two cannot disagree.
 *
 * Clock: F_CPU = HS_AVR_F_CPU, declared in the ELF's .mmcu section (simavr reads it).
 *
 * EEPROM (written by the host before reset, as a programmer would flash it; little endian):
 *   0..1   HS_AVR_EEPROM_MAGIC
 *   2      HS_AVR_EEPROM_VERSION
 *   3      timer 2 clock select, TCCR2B CS22:0 (1..7: prescaler 1, 8, 32, 64, 128, 256, 1024)
 *   4      OCR2A: the sample period is prescaler * (OCR2A + 1) cycles (timer 2 in CTC mode)
 *   5      0
 *   6..15  hs_pid_config: kp_q8, ki_q18, kd_q4, a_q12, out_max (int16 each); its
 *          input_frac_bits is 0, that of the ATmega328P's 10-bit ADC
 *
 * Each sample (the timer 2 compare interrupt starts it):
 *   in     ADC0, AVCC reference: the potentiometer's reading (10 bits)
 *          GPIOR1 (low byte), GPIOR2 (high byte): the reference in ADC counts (the mailbox)
 *   out    OCR1A: |command| in PWM counts (timer 1, phase-correct PWM, TOP = ICR1 = out_max)
 *          PB0 (the direction bit): 1 when the command is negative
 *          GPIOR0: the count of samples done, modulo 256, incremented last
 */
#ifndef HS_AVR_LINK_H
#define HS_AVR_LINK_H

#define HS_AVR_F_CPU 16000000UL
#define HS_AVR_EEPROM_MAGIC 0x5348u /* "HS" */
#define HS_AVR_EEPROM_VERSION 1u
#define HS_AVR_EEPROM_CLOCK_SELECT 3u
#define HS_AVR_EEPROM_COMPARE 4u
#define HS_AVR_EEPROM_CONFIG 6u
#define HS_AVR_EEPROM_SIZE 16u

/* Data-space addresses of the registers the host reads and writes (ATmega328P datasheet,
 * register summary; avr-libc's iom328p.h: I/O address + 0x20). */
#define HS_AVR_ADDR_PORTB 0x25u
#define HS_AVR_PORTB_DIRECTION_BIT 0u
#define HS_AVR_ADDR_GPIOR0 0x3Eu
#define HS_AVR_ADDR_GPIOR1 0x4Au
#define HS_AVR_ADDR_GPIOR2 0x4Bu
#define HS_AVR_ADDR_OCR1AL 0x88u
#define HS_AVR_ADDR_OCR1AH 0x89u
/* AVCC in millivolts: the ADC's reference (simavr converts an input of v mV to
 * v * 1023 / AVCC counts, rounded down). */
#define HS_AVR_AVCC_MV 5000u

#endif
