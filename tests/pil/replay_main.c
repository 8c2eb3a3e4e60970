/* The firmware with the header `hydroservo firmware` wrote (HS_PID_CONFIG) on a scenario's
 * recorded references and ADC readings (pil_inputs.h from make_pil_inputs --replay): prints each
 * output, one per line. Built for the host (stdout) and for the ATmega328P (UART, in simavr). */
#include <stdint.h>

#include "hs_pid.h"
#include "hs_pid_config.h"
#include "pil_inputs.h"

#ifdef __AVR__
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

static void put(char c) {
  while (!(UCSR0A & (1 << UDRE0))) {
  }
  UDR0 = c;
}

static void put_number(int32_t v) {
  char digits[12];
  uint8_t n = 0;
  uint32_t m = v < 0 ? (uint32_t)(-(v + 1)) + 1u : (uint32_t)v;
  if (v < 0) put('-');
  do {
    digits[n++] = (char)('0' + m % 10u);
    m /= 10u;
  } while (m != 0u);
  while (n != 0u) put(digits[--n]);
  put('\n');
}
#define READ(table, k) ((int16_t)pgm_read_word(&(table)[k]))
#else
#include <stdio.h>

static void put_number(int32_t v) { printf("%ld\n", (long)v); }
#define READ(table, k) ((table)[k])
#endif

int main(void) {
  const hs_pid_config config = HS_PID_CONFIG;
  hs_pid_state state;
  uint16_t k;
#ifdef __AVR__
  UBRR0 = 0;
  UCSR0B = (1 << TXEN0);
  UCSR0C = (3 << UCSZ00);
#endif
  hs_pid_init(&state);
  for (k = 0; k < PIL_STEPS; ++k)
    put_number(hs_pid_step(&config, &state, READ(kPilReference, k), READ(kPilMeasured, k)));
#ifdef __AVR__
  cli();
  sleep_mode();
#endif
  return 0;
}
