/* Two-slot parameter storage over the board's flash (mcu_params.h). */
#include "mcu_params.h"

#include <string.h>

#include "board.h"
#include "common/it2_crc32.h"
#include "it2_err.h"

#define HEADER_WORDS (MCU_SLOT_HEADER / 4u)

static uint32_t slot_crc(uint32_t seq, uint32_t len, const void *data)
{
    uint32_t head[2] = { seq, len };
    return it2_crc32(it2_crc32(0u, head, sizeof head), data, len);
}

/* 1 if slot s holds a whole, unaltered copy. */
static int slot_good(unsigned s)
{
    const uint32_t *w = board_flash_slot(s);
    size_t room = board_flash_slot_size() - MCU_SLOT_HEADER;

    return w[0] == MCU_SLOT_MAGIC && w[2] <= room &&
           w[3] == slot_crc(w[1], w[2], w + HEADER_WORDS);
}

int mcu_params_newest(uint32_t *seq)
{
    int best = -1;
    uint32_t best_seq = 0;

    for (unsigned s = 0; s < BOARD_FLASH_SLOTS; s++) {
        if (!slot_good(s)) {
            continue;
        }
        uint32_t q = board_flash_slot(s)[1];
        if (best < 0 || (int32_t)(q - best_seq) > 0) {
            best = (int)s;
            best_seq = q;
        }
    }
    if (best >= 0) {
        *seq = best_seq;
    }
    return best;
}

/* Data bytes as words, the last one padded with erased bytes. */
static int program_data(unsigned s, const uint8_t *data, size_t n)
{
    for (size_t off = 0; off < n; off += 4) {
        uint32_t word = BOARD_FLASH_ERASED;
        size_t k = n - off < 4 ? n - off : 4;
        memcpy(&word, data + off, k);
        int err = board_flash_program(s, HEADER_WORDS + off / 4, &word, 1);
        if (err < 0) {
            return err;
        }
    }
    return IT2_OK;
}

int mcu_params_store(const void *data, size_t n)
{
    if (n > board_flash_slot_size() - MCU_SLOT_HEADER) {
        return IT2_E_NOMEM;
    }
    uint32_t seq = 0;
    int newest = mcu_params_newest(&seq);
    unsigned s = newest == 0 ? 1u : 0u;
    uint32_t head[3] = { seq + 1u, (uint32_t)n, slot_crc(seq + 1u, (uint32_t)n, data) };
    uint32_t magic = MCU_SLOT_MAGIC;

    int err = board_flash_erase(s);
    if (err == IT2_OK) {
        err = program_data(s, data, n);
    }
    if (err == IT2_OK) {
        err = board_flash_program(s, 1, head, 3);
    }
    if (err == IT2_OK) {
        err = board_flash_program(s, 0, &magic, 1);
    }
    return err;
}

int mcu_params_load(void *buf, size_t cap, size_t *n)
{
    uint32_t seq = 0;
    int s = mcu_params_newest(&seq);

    if (s < 0) {
        return IT2_E_NODATA;
    }
    const uint32_t *w = board_flash_slot((unsigned)s);
    if (w[2] > cap) {
        return IT2_E_NOMEM;
    }
    memcpy(buf, w + HEADER_WORDS, w[2]);
    *n = w[2];
    return IT2_OK;
}
