/* Reset for a Cortex-M4F (every board of hal/mcu/boards): FPU on before
 * the first float instruction (any C code may use the FP registers, even
 * to copy structs), stack painted for the high-water mark, .data copied,
 * .bss zeroed, main, then board_exit with main's result. Plain loops in
 * assembly, so the compiler cannot turn them into memcpy/memset calls
 * that would run before .data exists. A board's clocks are set up later,
 * in its board_init; its linker script names the symbols used here. */
    .syntax unified
    .cpu cortex-m4
    .thumb

    .section .text.Reset_Handler, "ax", %progbits
    .global Reset_Handler
    .type Reset_Handler, %function
Reset_Handler:
    ldr r0, =0xE000ED88         /* SCB->CPACR */
    ldr r1, [r0]
    orr r1, r1, #(0xF << 20)    /* CP10, CP11: full access */
    str r1, [r0]
    dsb
    isb

    ldr r0, =__stack_start__    /* paint everything below sp */
    mov r1, sp
    ldr r2, =0xA5A5A5A5         /* MCU_STACK_PAINT (hal/mcu/board.h) */
1:  cmp r0, r1
    bhs 2f
    str r2, [r0], #4
    b 1b

2:  ldr r0, =__data_start__
    ldr r1, =__data_end__
    ldr r2, =__data_load__
3:  cmp r0, r1
    bhs 4f
    ldr r3, [r2], #4
    str r3, [r0], #4
    b 3b

4:  ldr r0, =__bss_start__
    ldr r1, =__bss_end__
    movs r2, #0
5:  cmp r0, r1
    bhs 6f
    str r2, [r0], #4
    b 5b

6:  bl main
    b board_exit
    .size Reset_Handler, . - Reset_Handler
    .ltorg
