/* A board for running hal/mcu on the host: scripted UART input, captured
 * UART output, a clock that advances by a fixed step per read, and a
 * NOR flash in RAM that can lose power after a given number of words. */
#ifndef MCU_FAKE_BOARD_H
#define MCU_FAKE_BOARD_H

#include <stddef.h>
#include <stdint.h>

#define MCU_FAKE_SLOT_WORDS 1024u  /* 4 KiB slots */
#define MCU_FAKE_IO_MAX 8192u

/* Erase nothing (flash reads as zeros, as QEMU's RAM), no input, clock 0
 * advancing 1000 ticks (1 ms at 1 MHz) per read, no power cut. */
void mcu_fake_reset(void);

/* Append bytes the UART will receive. */
void mcu_fake_rx(const uint8_t *bytes, size_t n);

/* Bytes sent so far; mcu_fake_tx_clear forgets them. */
const uint8_t *mcu_fake_tx(size_t *n);
void mcu_fake_tx_clear(void);

/* Stop programming (and erasing) after n more words: the flash keeps
 * what it had, every later call fails with IT2_E_IO. (size_t)-1: never. */
void mcu_fake_power_cut_after(size_t n);

/* Direct access to a slot, for a test to damage it. */
uint32_t *mcu_fake_slot(unsigned s);

#endif /* MCU_FAKE_BOARD_H */
