/* The STM32F405's flash controller, and the two parameter slots on it:
 * sectors 10 and 11 (128 KiB each, at 0x080C0000 and 0x080E0000), which
 * the linker script keeps out of the image. The real part's image links
 * this file; QEMU's netduinoplus2 maps the flash read-only and stubs the
 * controller (it reads 0), so the QEMU image keeps its slots in RAM
 * instead (qemu.c) and this code is tested against a register-level
 * fake on the host (tests/mcu/test_nd2_regs.c).
 *
 * Every operation: wait until the controller is idle, clear the error
 * flags an earlier operation left, unlock with the key sequence, run the
 * operation at x32 parallelism (2.7-3.6 V), wait for BSY to clear (a
 * bounded number of polls), read the error flags, lock again. A wrong
 * key sequence locks the controller until the next reset, so a refused
 * unlock is an error, not something to retry. */
#include "board.h"
#include "it2_err.h"
#include "nd2.h"

/* IT2_OK once BSY is clear, IT2_E_TIMEOUT after polls reads of it. */
static int wait_idle(uint32_t polls)
{
    struct nd2_flash *fl = ND2_FLASH;
    for (uint32_t i = 0; i < polls; i++) {
        if (!(ND2_RD(fl->SR) & FLASH_SR_BSY)) {
            return IT2_OK;
        }
    }
    return IT2_E_TIMEOUT;
}

/* The error flags of the operation that just ended (cleared), as a
 * result: any of them is IT2_E_IO. */
static int take_errors(void)
{
    struct nd2_flash *fl = ND2_FLASH;
    uint32_t err = ND2_RD(fl->SR) & FLASH_SR_ERRORS;
    ND2_WR(fl->SR, err | FLASH_SR_EOP); /* write 1 to clear */
    return err ? IT2_E_IO : IT2_OK;
}

int nd2_flash_unlock(void)
{
    struct nd2_flash *fl = ND2_FLASH;
    if (ND2_RD(fl->CR) & FLASH_CR_LOCK) {
        ND2_WR(fl->KEYR, FLASH_KEY1);
        ND2_WR(fl->KEYR, FLASH_KEY2);
    }
    return (ND2_RD(fl->CR) & FLASH_CR_LOCK) ? IT2_E_IO : IT2_OK;
}

/* The data cache keeps flash words the core read before an erase or a
 * programming changed them (RM0090 3.5.2), and the slots are read as
 * memory: reset it after each. It may only be reset while disabled. */
static void flush_data_cache(void)
{
    struct nd2_flash *fl = ND2_FLASH;
    uint32_t acr = ND2_RD(fl->ACR);
    if (acr & FLASH_ACR_DCEN) {
        ND2_WR(fl->ACR, acr & ~FLASH_ACR_DCEN);
        ND2_WR(fl->ACR, (acr & ~FLASH_ACR_DCEN) | FLASH_ACR_DCRST);
        ND2_WR(fl->ACR, acr);
    }
}

void nd2_flash_lock(void)
{
    struct nd2_flash *fl = ND2_FLASH;
    ND2_WR(fl->CR, FLASH_CR_LOCK);
    flush_data_cache();
}

/* Start of an operation: idle, no stale flags, unlocked. */
static int begin(uint32_t polls)
{
    int err = wait_idle(polls);
    if (err < 0) {
        return err;
    }
    (void)take_errors();
    return nd2_flash_unlock();
}

int nd2_flash_erase_sector(unsigned sector)
{
    struct nd2_flash *fl = ND2_FLASH;
    if (sector > 11u) {
        return IT2_E_INVAL;
    }
    int err = begin(ND2_FLASH_ERASE_POLLS);
    if (err < 0) {
        nd2_flash_lock();
        return err;
    }
    uint32_t cr = FLASH_CR_PSIZE_X32 | FLASH_CR_SER | ((uint32_t)sector << FLASH_CR_SNB_SHIFT);
    ND2_WR(fl->CR, cr);
    ND2_WR(fl->CR, cr | FLASH_CR_STRT);
    err = wait_idle(ND2_FLASH_ERASE_POLLS);
    int flags = take_errors();
    nd2_flash_lock(); /* also clears SER */
    return err < 0 ? err : flags;
}

int nd2_flash_program_words(nd2_reg *dst, const uint32_t *src, size_t n)
{
    struct nd2_flash *fl = ND2_FLASH;
    int err = begin(ND2_FLASH_WORD_POLLS);
    if (err < 0) {
        nd2_flash_lock();
        return err;
    }
    ND2_WR(fl->CR, FLASH_CR_PSIZE_X32 | FLASH_CR_PG);
    for (size_t i = 0; i < n && err == IT2_OK; i++) {
        ND2_WR(dst[i], src[i]);
        err = wait_idle(ND2_FLASH_WORD_POLLS);
        if (err == IT2_OK) {
            err = take_errors();
        }
        flush_data_cache(); /* the read-back below must see the cell */
        /* A cell that was not erased keeps old AND new: the controller
         * raises no flag for it, the read-back does. */
        if (err == IT2_OK && ND2_RD(dst[i]) != src[i]) {
            err = IT2_E_IO;
        }
    }
    nd2_flash_lock(); /* also clears PG */
    return err;
}

/* ---- board.h's parameter slots ---- */

size_t board_flash_slot_size(void)
{
    return ND2_SECTOR_BYTES;
}

static nd2_reg *slot_words(unsigned s)
{
    return ND2_PARAMS_BASE + (size_t)s * (ND2_SECTOR_BYTES / 4u);
}

const uint32_t *board_flash_slot(unsigned s)
{
    return (const uint32_t *)slot_words(s);
}

/* The core stalls on every flash fetch while a sector erases (one bank),
 * so nothing kicks the watchdog for up to 2 s: its period is lengthened
 * for the erase and set back after. */
int board_flash_erase(unsigned s)
{
    if (s >= BOARD_FLASH_SLOTS) {
        return IT2_E_INVAL;
    }
    uint32_t period = nd2_iwdg_timeout();
    int err = IT2_OK;
    if (period != 0u) {
        err = nd2_iwdg_set_timeout(ND2_ERASE_WATCHDOG_MS);
    }
    if (err == IT2_OK) {
        err = nd2_flash_erase_sector(ND2_PARAMS_SECTOR + s);
    }
    if (period != 0u) {
        int e = nd2_iwdg_set_timeout(period);
        err = err < 0 ? err : e;
    }
    return err;
}

int board_flash_program(unsigned s, size_t w, const uint32_t *words, size_t n)
{
    size_t slot_n = ND2_SECTOR_BYTES / 4u;
    if (s >= BOARD_FLASH_SLOTS || w > slot_n || n > slot_n - w) {
        return IT2_E_INVAL;
    }
    return nd2_flash_program_words(slot_words(s) + w, words, n);
}
