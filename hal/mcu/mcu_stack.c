#include "mcu_stack.h"

#include <stdint.h>

#include "board.h"

extern uint32_t __stack_start__[];
extern uint32_t __stack_end__[];

size_t mcu_stack_used(void)
{
    const uint32_t *p = __stack_start__;
    while (p < __stack_end__ && *p == MCU_STACK_PAINT) {
        p++;
    }
    return (size_t)((const uint8_t *)__stack_end__ - (const uint8_t *)p);
}

size_t mcu_stack_size(void)
{
    return (size_t)((const uint8_t *)__stack_end__ - (const uint8_t *)__stack_start__);
}
