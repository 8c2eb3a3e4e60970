/* What the non-free device library would give a PIC18F458 program, from the data sheet: the
 * special function registers of p18f458_sfr.h as linker symbols, and libsdcc's generic-pointer
 * access to data EEPROM bound to its 8-bit-address routines (the 18F458 has 256 bytes of EEPROM,
 * EEADR alone addresses them). */
#define HS_P18F458_SFR(name, address) __sfr __at(address) name
#include "p18f458_sfr.h"

/* Each one a jump, as the device library's own aliases are (one instruction a line: SDCC's
 * inline assembly). */
// clang-format off
void __eeprom_gptrget1(void) __naked {
  __asm
    extern ___eeprom8_gptrget1
    goto ___eeprom8_gptrget1
  __endasm;
}
void __eeprom_gptrget2(void) __naked {
  __asm
    extern ___eeprom8_gptrget2
    goto ___eeprom8_gptrget2
  __endasm;
}
void __eeprom_gptrget3(void) __naked {
  __asm
    extern ___eeprom8_gptrget3
    goto ___eeprom8_gptrget3
  __endasm;
}
void __eeprom_gptrget4(void) __naked {
  __asm
    extern ___eeprom8_gptrget4
    goto ___eeprom8_gptrget4
  __endasm;
}
void __eeprom_gptrput1(void) __naked {
  __asm
    extern ___eeprom8_gptrput1
    goto ___eeprom8_gptrput1
  __endasm;
}
void __eeprom_gptrput2(void) __naked {
  __asm
    extern ___eeprom8_gptrput2
    goto ___eeprom8_gptrput2
  __endasm;
}
void __eeprom_gptrput3(void) __naked {
  __asm
    extern ___eeprom8_gptrput3
    goto ___eeprom8_gptrput3
  __endasm;
}
void __eeprom_gptrput4(void) __naked {
  __asm
    extern ___eeprom8_gptrput4
    goto ___eeprom8_gptrput4
  __endasm;
}
// clang-format on
