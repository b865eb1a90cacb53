/* netduinoplus2 under QEMU 7.2: the flash as on the part (read-only, at
 * 0x08000000, aliased at 0), but one 192 KiB block of RAM at 0x20000000
 * and nothing at 0x10000000, where the part has its CCM. The image keeps
 * the part's layout: its first 64 KiB stand for the CCM (the stack
 * at the bottom of RAM, so an overflow still faults), the 128 KiB above
 * for the SRAM. The same sections (sections.ld); the parameter slots are
 * in SRAM (.params_ram, qemu.c). */
MEMORY
{
    FLASH  (rx)  : ORIGIN = 0x08000000, LENGTH = 768K
    PARAMS (r)   : ORIGIN = 0x080C0000, LENGTH = 256K
    CCM    (rw)  : ORIGIN = 0x20000000, LENGTH = 64K
    SRAM   (rwx) : ORIGIN = 0x20010000, LENGTH = 128K
}

INCLUDE sections.ld
