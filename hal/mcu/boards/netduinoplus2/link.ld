/* netduinoplus2, the real part: an STM32F405RG's memory. 1 MiB of flash
 * at 0x08000000 (sectors 0-3 16 KiB, 4 64 KiB, 5-11 128 KiB): the image
 * in sectors 0-9, the parameter slots in sectors 10 and 11; 128 KiB of
 * SRAM at 0x20000000; 64 KiB of CCM at 0x10000000. Sections:
 * sections.ld. */
MEMORY
{
    FLASH  (rx)  : ORIGIN = 0x08000000, LENGTH = 768K
    PARAMS (r)   : ORIGIN = 0x080C0000, LENGTH = 256K
    SRAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
    CCM    (rw)  : ORIGIN = 0x10000000, LENGTH = 64K
}

INCLUDE sections.ld
