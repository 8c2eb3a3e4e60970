/* Processor in the loop: the firmware's step on an ATmega328P (in simavr), on a recorded input
 * sequence from pil_inputs.h. Prints each output, then the cycles of the longest and of all steps,
 * on the UART; sleeps with interrupts off at the end, which stops simavr. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "hs_pid.h"
#include "pil_inputs.h"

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

int main(void) {
  hs_pid_state state;
  uint16_t longest = 0;
  uint32_t total = 0;
  uint16_t k;
  uint8_t c;
  UBRR0 = 0;
  UCSR0B = (1 << TXEN0);
  UCSR0C = (3 << UCSZ00);
  TCCR1B = (1 << CS10); /* timer 1 counts CPU cycles */
  for (c = 0; c < PIL_CONFIGS; ++c) {
    const hs_pid_config config = kPilConfigs[c];
    hs_pid_init(&state);
    for (k = 0; k < PIL_STEPS; ++k) {
      const int16_t r = (int16_t)pgm_read_word(&kPilReference[k]);
      const int16_t y = (int16_t)pgm_read_word(&kPilMeasured[k]);
      const uint16_t start = TCNT1;
      const int16_t u = hs_pid_step(&config, &state, r, y);
      const uint16_t cycles = (uint16_t)(TCNT1 - start);
      if (cycles > longest) longest = cycles;
      total += cycles;
      put_number(u);
    }
  }
  put('c');
  put_number(longest);
  put('t');
  put_number((int32_t)total);
  cli();
  sleep_mode();
  return 0;
}
