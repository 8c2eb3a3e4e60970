/* The servo loop on a PIC18F458, a skeleton to flash: at every sample instant it reads the
 * potentiometer, runs the firmware's step (firmware/hs_pid.c) with the scenario's gains and writes
 * the command as a PWM duty and a direction bit. The gains, the sample period and the delay come
 * from the hs_pid_config.h that `hydroservo firmware SCENARIO --out DIR` writes (build with
 * firmware/pic18/Makefile, CONFIG_DIR=DIR).
 *
 * Hardware (PIC18F458 data sheet, DS41159):
 *   clock      10 MHz crystal, HS oscillator with the x4 PLL: Fosc = 40 MHz, 10 MIPS
 *   sample     Timer0 (16 bits, Fosc/4) overflows once a sample period: the interrupt reloads it
 *              with the period less the cycles from the overflow to the reload
 *              (HS_SERVO_RELOAD_LATENCY, measured in gpsim by tests/pic18_test.sh). (ECCP1's
 *              special event trigger on Timer3 would need no reload, but gpsim 0.31 crashes on
 *              it next to CCP1's PWM.)
 *   position   the potentiometer's wiper on AN0 (RA0), Vref = Vdd and Vss, 10 bits, Tad = Fosc/64
 *   command    |u| as the 10-bit duty of CCP1 (RC2) with Timer2 at PR2 = 255: 39.06 kHz; the
 *              direction on RB1 (HS_SERVO_DIRECTION_BIT), high for u < 0 (retract)
 *   reference  HS_SERVO_REFERENCE_COUNTS, a constant in ADC counts (default: mid-stroke); put
 *              your trajectory in hs_servo_reference()
 * The command computed at one sample is applied HS_PID_DELAY_SAMPLES samples later (the delay
 * line of the scenario's microcontroller), at the start of the interrupt, so its timing does not
 * depend on how long the step took.
 *
 * Only the high-priority vector is used (RCON.IPEN = 0). The main line sleeps in an idle loop:
 * add work there, the interrupt takes precedence. */
#include <stdint.h>

#include "hs_pid.h"
#include "hs_pid_config.h"
#include "p18f458_sfr.h"

#pragma config OSC = HSPLL, OSCS = OFF
#pragma config PWRT = ON, BOR = ON, BORV = 42
#pragma config WDT = OFF
#pragma config LVP = OFF, STVR = ON

#define HS_SERVO_INSTRUCTION_HZ 10000000.0 /* Fosc / 4 */
/* The sample period in instruction cycles, rounded; at most 65536 (Timer3 is 16 bits):
 * a sample period of at most 6.5 ms at 10 MIPS. */
#define HS_SERVO_PERIOD_CYCLES ((uint16_t)(HS_PID_SAMPLE_PERIOD_S * HS_SERVO_INSTRUCTION_HZ + 0.5))

#ifndef HS_SERVO_REFERENCE_COUNTS
#define HS_SERVO_REFERENCE_COUNTS 512 /* mid-stroke on the 10-bit ADC */
#endif
#define HS_SERVO_DIRECTION_BIT 0x02u /* RB1 */

/* The delay line: the commands computed but not yet applied. */
#define HS_SERVO_QUEUE (HS_PID_DELAY_SAMPLES > 0 ? HS_PID_DELAY_SAMPLES : 1)

typedef struct {
  hs_pid_config config;
  hs_pid_state state;
  int16_t pending[HS_SERVO_QUEUE];
  uint8_t next; /* the queue's oldest entry */
  uint16_t samples;
  int16_t last_measured; /* the latest ADC reading, for a debugger (and the gpsim test) */
} hs_servo;

/* The one instance (an interrupt handler takes no arguments), its gains set by crt0i's copy of
 * the initialised data. */
static hs_servo servo = {HS_PID_CONFIG};

/* The reference at sample k, in ADC counts. */
static int16_t hs_servo_reference(uint16_t k) {
  (void)k;
  return HS_SERVO_REFERENCE_COUNTS;
}

/* u as a duty of |u| counts (CCPR1L: the 8 high bits, CCP1CON.DC1B: the 2 low ones) and the sign
 * on the direction pin. */
static void hs_servo_apply(int16_t u) {
  const uint16_t duty = (uint16_t)(u < 0 ? -u : u);
  CCPR1L = (uint8_t)(duty >> 2);
  CCP1CON = (uint8_t)(HS_CCP_PWM | (uint8_t)((duty & 3u) << HS_CCP1CON_DC1B_SHIFT));
  if (u < 0) {
    LATB |= HS_SERVO_DIRECTION_BIT;
  } else {
    LATB &= (uint8_t)~HS_SERVO_DIRECTION_BIT;
  }
}

/* One conversion of AN0, right-justified: 0 .. 1023. About 12 Tad = 19.2 us; the channel stays
 * selected, so its acquisition time has passed since the previous conversion. */
static int16_t hs_servo_read_position(void) {
  ADCON0 |= HS_ADCON0_GO;
  while (ADCON0 & HS_ADCON0_GO) {
  }
  return (int16_t)((uint16_t)ADRESH << 8 | ADRESL);
}

static void hs_servo_sample(void) {
  int16_t u;
  int16_t y;
  hs_servo_apply(servo.pending[servo.next]);
  y = hs_servo_read_position();
  servo.last_measured = y;
  u = hs_pid_step(&servo.config, &servo.state, hs_servo_reference(servo.samples), y);
#if HS_PID_DELAY_SAMPLES == 0
  hs_servo_apply(u);
#else
  servo.pending[servo.next] = u;
  servo.next = (uint8_t)(servo.next + 1u == HS_SERVO_QUEUE ? 0u : servo.next + 1u);
#endif
  ++servo.samples;
}

/* Cycles from Timer0's overflow to the reload below: interrupt entry and SDCC's context save. */
#define HS_SERVO_RELOAD_LATENCY 34u
#define HS_SERVO_RELOAD ((uint16_t)(0u - HS_SERVO_PERIOD_CYCLES + HS_SERVO_RELOAD_LATENCY))

void hs_servo_isr(void) __interrupt(1) {
  if (INTCON & HS_INTCON_TMR0IF) {
    TMR0H = (uint8_t)(HS_SERVO_RELOAD >> 8); /* buffered until TMR0L is written */
    TMR0L = (uint8_t)HS_SERVO_RELOAD;
    INTCON &= (uint8_t)~HS_INTCON_TMR0IF;
    hs_servo_sample();
  }
}

static void hs_servo_init(void) {
  uint8_t k;
  hs_pid_init(&servo.state);
  for (k = 0; k < HS_SERVO_QUEUE; ++k) servo.pending[k] = 0;
  servo.next = 0;
  servo.samples = 0;
  servo.last_measured = 0;

  /* Outputs: zero duty, direction low. */
  LATB &= (uint8_t)~HS_SERVO_DIRECTION_BIT;
  TRISB &= (uint8_t)~HS_SERVO_DIRECTION_BIT;
  TRISC &= (uint8_t)~0x04u; /* RC2/CCP1 */

  /* PWM: Timer2 at Fosc/4, PR2 = 255: 10-bit duty at 39.06 kHz. */
  PR2 = 0xFF;
  CCPR1L = 0;
  CCP1CON = HS_CCP_PWM;
  T2CON = HS_T2CON_ON;

  /* ADC: AN0 only, right-justified, Fosc/64. */
  TRISA |= 0x01u;
  ADCON1 = HS_ADCON1_ADFM | HS_ADCON1_ADCS2 | HS_ADCON1_AN0_ONLY;
  ADCON0 = HS_ADCON0_ADCS_64TOSC | (0u << HS_ADCON0_CHS_SHIFT) | HS_ADCON0_ADON;

  /* The sample clock: Timer0 at Fosc/4, overflowing once a period. */
  TMR0H = (uint8_t)(HS_SERVO_RELOAD >> 8);
  TMR0L = (uint8_t)HS_SERVO_RELOAD;
  RCON &= (uint8_t)~HS_RCON_IPEN;
  INTCON = HS_INTCON_TMR0IE;
  T0CON = HS_T0CON_ON_16BIT_NO_PRESCALER;
  INTCON |= HS_INTCON_GIEH;
}

void main(void) {
  hs_servo_init();
  for (;;) {
  }
}
