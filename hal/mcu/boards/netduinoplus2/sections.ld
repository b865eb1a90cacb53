/* The sections of both netduinoplus2 images (link.ld: the real part;
 * link-qemu.ld: QEMU), over the regions FLASH, PARAMS, SRAM and CCM
 * their MEMORY gives.
 *
 * CCM (core-coupled, on the D-bus only: no DMA and no bus master but the
 * core reaches it, zero wait states): the main stack at its bottom (an
 * overflow runs off the start of CCM and faults instead of overwriting
 * data), then .noinit (what a reset other than a power loss keeps).
 * SRAM (112 KiB SRAM1 + 16 KiB SRAM2, where a DMA buffer would have to
 * be): .params_ram (the QEMU image's parameter slots, qemu.c; empty in
 * the real part's), then .data and .bss. No heap.
 *
 * .noinit and .params_ram are NOLOAD and share no ELF segment with
 * .data: at a system reset QEMU writes each segment's file bytes and
 * zeroes the rest of that segment, but leaves segments with no file
 * bytes alone, so both keep their contents across a reset. */

__stack_size__ = DEFINED(__stack_size__) ? __stack_size__ : 2048;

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
    } > CCM

    .noinit (NOLOAD) :
    {
        . = ALIGN(4);
        __noinit_start__ = .;
        *(.noinit .noinit.*)
        . = ALIGN(4);
        __noinit_end__ = .;
    } > CCM

    .params_ram (NOLOAD) :
    {
        . = ALIGN(4);
        *(.params_ram .params_ram.*)
        . = ALIGN(4);
    } > SRAM

    .data :
    {
        . = ALIGN(4);
        __data_start__ = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end__ = .;
    } > SRAM AT > FLASH
    __data_load__ = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start__ = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end__ = .;
    } > SRAM

    /* Flash sectors 10 and 11: the real part's parameter slots (flash.c). */
    .params (NOLOAD) :
    {
        __params_start__ = .;
        . += LENGTH(PARAMS);
        __params_end__ = .;
    } > PARAMS
}
