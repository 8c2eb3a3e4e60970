/* For the PIC18 test builds only: the headers make_pil_inputs writes for the ATmega328P name
 * <avr/pgmspace.h> for PROGMEM. SDCC's pic16 port places const data in program memory by itself
 * and reads it with ordinary C. */
#ifndef HS_PIC18_PGMSPACE_SHIM_H
#define HS_PIC18_PGMSPACE_SHIM_H
#define PROGMEM
#define pgm_read_word(address) (*(address))
#endif
