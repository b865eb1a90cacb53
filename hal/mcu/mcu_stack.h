/* Run-time stack measurement: the startup code paints the whole main
 * stack with MCU_STACK_PAINT before main; the deepest word no longer
 * holding it marks the high-water mark. */
#ifndef MCU_STACK_H
#define MCU_STACK_H

#include <stddef.h>

/* Bytes of the main stack ever used since reset. A frame whose deepest
 * word happens to hold MCU_STACK_PAINT reads 4 bytes shallower. */
size_t mcu_stack_used(void);

/* Bytes reserved for the main stack by the linker script. */
size_t mcu_stack_size(void);

#endif /* MCU_STACK_H */
