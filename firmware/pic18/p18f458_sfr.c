/* What the non-free device library would give a PIC18F458 program, from the data sheet: the
 * special function registers of p18f458_sfr.h as linker symbols, and libsdcc's generic-pointer
 * access to data EEPROM bound to its 8-bit-address routines (the 18F458 has 256 bytes of EEPROM,
 * EEADR alone addresses them). */
#define HS_P18F458_SFR(name, address) __sfr __at(address) name
#include "p18f458_sfr.h"

/* Each one a jump, as the device library's own aliases are. */
#define HS_EEPROM_ALIAS(alias, routine) \
  void alias(void) __naked { __asm extern routine goto routine __endasm; }
HS_EEPROM_ALIAS(__eeprom_gptrget1, ___eeprom8_gptrget1)
HS_EEPROM_ALIAS(__eeprom_gptrget2, ___eeprom8_gptrget2)
HS_EEPROM_ALIAS(__eeprom_gptrget3, ___eeprom8_gptrget3)
HS_EEPROM_ALIAS(__eeprom_gptrget4, ___eeprom8_gptrget4)
HS_EEPROM_ALIAS(__eeprom_gptrput1, ___eeprom8_gptrput1)
HS_EEPROM_ALIAS(__eeprom_gptrput2, ___eeprom8_gptrput2)
HS_EEPROM_ALIAS(__eeprom_gptrput3, ___eeprom8_gptrput3)
HS_EEPROM_ALIAS(__eeprom_gptrput4, ___eeprom8_gptrput4)
