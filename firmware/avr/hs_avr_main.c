/* The firmware on the ATmega328P in the closed loop (processor in the loop): hs_pid_step on the
 * ADC's reading and the mailbox's reference, sampled by timer 2, the command out through timer
 * 1's PWM and the direction bit. The link with the simulator is in hs_avr_link.h.
 *
 * A sample: the timer 2 compare interrupt starts the conversion; the CPU sleeps (idle mode:
 * the PWM runs on) until the ADC's interrupt, which runs the step and writes the outputs. The
 * conversion takes 13 ADC clocks at F_CPU / 128 (125 kHz, inside the datasheet's 50-200 kHz
 * for 10 bits), during which the CPU is free. */
#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "avr/avr_mcu_section.h"
#include "hs_avr_link.h"
#include "hs_pid.h"

AVR_MCU(HS_AVR_F_CPU, "atmega328p");

static hs_pid_config config;
static hs_pid_state state;

static int16_t read_word(uint8_t offset) {
  return (int16_t)eeprom_read_word((const uint16_t*)(uintptr_t)offset);
}

/* The configuration the host wrote; stops (sleeping with interrupts off) when there is none. */
static void load_config(void) {
  if (eeprom_read_word((const uint16_t*)0) != HS_AVR_EEPROM_MAGIC ||
      eeprom_read_byte((const uint8_t*)2) != HS_AVR_EEPROM_VERSION) {
    cli();
    sleep_mode();
  }
  config.kp_q8 = read_word(HS_AVR_EEPROM_CONFIG + 0);
  config.ki_q18 = read_word(HS_AVR_EEPROM_CONFIG + 2);
  config.kd_q4 = read_word(HS_AVR_EEPROM_CONFIG + 4);
  config.a_q12 = read_word(HS_AVR_EEPROM_CONFIG + 6);
  config.out_max = read_word(HS_AVR_EEPROM_CONFIG + 8);
}

ISR(TIMER2_COMPA_vect) { ADCSRA |= (1 << ADSC); }

ISR(ADC_vect) {
  const int16_t measured = (int16_t)ADC;
  const int16_t reference = (int16_t)((uint16_t)GPIOR1 | ((uint16_t)GPIOR2 << 8));
  const int16_t u = hs_pid_step(&config, &state, reference, measured);
  if (u < 0) {
    OCR1A = (uint16_t)(-u);
    PORTB |= (1 << PB0);
  } else {
    OCR1A = (uint16_t)u;
    PORTB &= (uint8_t)~(1 << PB0);
  }
  ++GPIOR0;
}

int main(void) {
  load_config();
  hs_pid_init(&state);
  DDRB = (1 << PB0) | (1 << PB1); /* direction bit, OC1A */
  /* Timer 1: phase-correct PWM with TOP = ICR1 (mode 10), OC1A non-inverting, no prescaler. */
  ICR1 = (uint16_t)config.out_max;
  OCR1A = 0;
  TCCR1A = (1 << COM1A1) | (1 << WGM11);
  TCCR1B = (1 << WGM13) | (1 << CS10);
  /* ADC0 against AVCC, F_CPU / 128; one conversion first, which takes 25 ADC clocks. */
  ADMUX = (1 << REFS0);
  ADCSRA = (1 << ADEN) | (1 << ADPS2) | (1 << ADPS1) | (1 << ADPS0);
  ADCSRA |= (1 << ADSC);
  while (ADCSRA & (1 << ADSC)) {
  }
  ADCSRA |= (1 << ADIF) | (1 << ADIE);
  GPIOR0 = 0;
  /* Timer 2: CTC, one compare interrupt per sample. */
  OCR2A = eeprom_read_byte((const uint8_t*)HS_AVR_EEPROM_COMPARE);
  TCCR2A = (1 << WGM21);
  TIMSK2 = (1 << OCIE2A);
  TCCR2B = eeprom_read_byte((const uint8_t*)HS_AVR_EEPROM_CLOCK_SELECT) & 7u;
  set_sleep_mode(SLEEP_MODE_IDLE);
  sei();
  for (;;) sleep_mode();
}
