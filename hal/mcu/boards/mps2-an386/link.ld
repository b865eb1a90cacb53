/* mps2-an386 under QEMU: 4 MiB of code memory at 0 (SSRAM1; the image
 * treats it as flash: read-only but for the parameter region), 4 MiB of
 * data RAM at 0x20000000.
 *
 * RAM from the bottom: the main stack (an overflow runs off the start of
 * RAM and faults instead of overwriting data), .data, .bss. No heap.
 * 2.5 KiB of stack: the control step needs under 1 KiB, parameter
 * load/save 2.1 KiB (a whole-blob buffer; docs/mcu.md).
 * The last 32 KiB of code memory hold the two 16 KiB parameter slots
 * (the size of an STM32F4 small sector), not loaded by the ELF. */

__stack_size__ = DEFINED(__stack_size__) ? __stack_size__ : 2560;
__params_size__ = 32K;

MEMORY
{
    FLASH  (rx)  : ORIGIN = 0x00000000, LENGTH = 4M - 32K
    PARAMS (r)   : ORIGIN = 0x00400000 - 32K, LENGTH = 32K
    RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.isr_vector))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        __stack_start__ = .;
        . += __stack_size__;
        . = ALIGN(8);
        __stack_end__ = .;
    } > RAM

    .data :
    {
        . = ALIGN(4);
        __data_start__ = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end__ = .;
    } > RAM AT > FLASH
    __data_load__ = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start__ = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end__ = .;
    } > RAM

    .params (NOLOAD) :
    {
        __params_start__ = .;
        . += __params_size__;
        __params_end__ = .;
    } > PARAMS

}
