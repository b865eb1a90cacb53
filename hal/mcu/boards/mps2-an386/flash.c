/* The parameter "flash": on QEMU's mps2-an386 the code memory is RAM, so
 * NOR semantics are emulated on it: erase sets a slot to ones,
 * programming can only clear bits (the cell ends as old AND new), and a
 * word that does not read back as written is an error, as it would be
 * after programming a word that was not erased. */
#include "board.h"
#include "it2_err.h"

extern uint32_t __params_start__[];
extern uint32_t __params_end__[];

size_t board_flash_slot_size(void)
{
    return (size_t)((uint8_t *)__params_end__ - (uint8_t *)__params_start__) /
           BOARD_FLASH_SLOTS;
}

static volatile uint32_t *slot_words(unsigned s)
{
    return (volatile uint32_t *)((uint8_t *)__params_start__ +
                                 (size_t)s * board_flash_slot_size());
}

const uint32_t *board_flash_slot(unsigned s)
{
    return (const uint32_t *)slot_words(s);
}

int board_flash_erase(unsigned s)
{
    if (s >= BOARD_FLASH_SLOTS) {
        return IT2_E_INVAL;
    }
    volatile uint32_t *w = slot_words(s);
    for (size_t i = 0; i < board_flash_slot_size() / 4u; i++) {
        w[i] = BOARD_FLASH_ERASED;
    }
    return IT2_OK;
}

int board_flash_program(unsigned s, size_t w, const uint32_t *words, size_t n)
{
    size_t slot_n = board_flash_slot_size() / 4u;
    if (s >= BOARD_FLASH_SLOTS || w > slot_n || n > slot_n - w) {
        return IT2_E_INVAL;
    }
    volatile uint32_t *cell = slot_words(s) + w;
    int err = IT2_OK;
    for (size_t i = 0; i < n; i++) {
        cell[i] &= words[i];
        if (cell[i] != words[i]) {
            err = IT2_E_IO;
        }
    }
    return err;
}
