/* Parameter storage in the board's two flash slots: each store goes to
 * the slot that does not hold the newest good copy, so a power cut during
 * a store leaves the previous copy loadable. The newest good slot wins.
 *
 * Slot layout (32-bit words, little-endian as the core):
 *   0  magic MCU_SLOT_MAGIC, programmed last: the store's commit point
 *   1  sequence number, +1 per store (wraps; compared modulo 2^32)
 *   2  length n of the data in bytes
 *   3  CRC-32 (it2_crc32) of words 1..2 and the n data bytes
 *   4  data, padded with 0xFF to a whole word
 */
#ifndef MCU_PARAMS_H
#define MCU_PARAMS_H

#include <stddef.h>
#include <stdint.h>

#define MCU_SLOT_MAGIC 0x53325449u /* "IT2S" */
#define MCU_SLOT_HEADER 16u        /* bytes before the data */

/* Store n bytes (n <= slot size - MCU_SLOT_HEADER). IT2_OK; IT2_E_NOMEM
 * when they do not fit; IT2_E_IO when the flash failed (the previous
 * copy is then still the newest good one). */
int mcu_params_store(const void *data, size_t n);

/* Copy the newest good copy into buf (capacity cap), its size to *n.
 * IT2_E_NODATA: no slot holds a good copy. IT2_E_NOMEM: it is larger
 * than cap (buf untouched). */
int mcu_params_load(void *buf, size_t cap, size_t *n);

/* Slot of the newest good copy and its sequence number, or -1 (then *seq
 * is left alone) when there is none. */
int mcu_params_newest(uint32_t *seq);

#endif /* MCU_PARAMS_H */
