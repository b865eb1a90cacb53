/* Learned parameters as a fixed-size, versioned blob with a CRC-32, so the
 * HAL can persist them and a later boot can trust what it reloads.
 *
 * Layout, little-endian (both targets are):
 *   offset  0  uint32 magic "IT2P"
 *   offset  4  uint16 layout version (IT2_BLOB_VERSION)
 *   offset  6  uint16 model kind (enum it2_algo)
 *   offset  8  uint32 shape: a hash of the sizes in it2_config.h
 *   offset 12  uint32 payload length in bytes
 *   offset 16  payload (the model's parameter struct, floats)
 *   end - 4    uint32 CRC-32 of everything before it
 */
#ifndef IT2_BLOB_H
#define IT2_BLOB_H

#include <stddef.h>
#include <stdint.h>

#include "it2_algo.h"

#define IT2_BLOB_MAGIC 0x50325449u /* "IT2P" */
#define IT2_BLOB_VERSION 1u
#define IT2_BLOB_HEADER 16u
#define IT2_BLOB_TRAILER 4u
#define IT2_BLOB_SIZE(payload) (IT2_BLOB_HEADER + (payload) + IT2_BLOB_TRAILER)

/* Write a blob of `kind` around n payload bytes into out (capacity cap).
 * Returns its size (> 0), or IT2_E_NOMEM when cap is too small. */
int it2_blob_write(enum it2_algo kind, const void *payload, size_t n,
                   uint8_t *out, size_t cap);

/* Check a blob of size len and copy its payload (exactly n bytes) out.
 * IT2_E_CORRUPT: bad magic, size or CRC; IT2_E_VERSION: another layout
 * version, kind or shape. payload is untouched on any error. */
int it2_blob_read(enum it2_algo kind, const uint8_t *blob, size_t len,
                  void *payload, size_t n);

/* ---- The same blob in pieces, for storage that takes or gives it a
 * piece at a time (the MCU's flash): nothing holds the whole blob. ----
 * Writing: it2_blob_header, then the payload as it is, then
 * it2_blob_trailer with the CRC-32 of header and payload chained
 * (it2_crc32(it2_crc32(0, header, 16), payload, n)).
 * Reading: it2_blob_header_check on the first 16 bytes and the stored
 * length, the CRC of everything before the trailer, it2_blob_trailer_check,
 * then it2_blob_header_match before taking the payload: the same checks
 * in the same order as it2_blob_read. */

/* The header of a blob of `kind` around n payload bytes. */
void it2_blob_header(enum it2_algo kind, size_t n, uint8_t out[IT2_BLOB_HEADER]);

/* The trailer carrying crc. */
void it2_blob_trailer(uint32_t crc, uint8_t out[IT2_BLOB_TRAILER]);

/* A header read from a blob of len bytes in all: IT2_OK, or IT2_E_CORRUPT
 * for a bad magic or a payload length that does not make len. */
int it2_blob_header_check(const uint8_t header[IT2_BLOB_HEADER], size_t len);

/* IT2_OK if a trailer carries crc, else IT2_E_CORRUPT. */
int it2_blob_trailer_check(const uint8_t trailer[IT2_BLOB_TRAILER], uint32_t crc);

/* What a header says, its fields as stored (to name what a file holds). */
struct it2_blob_fields {
    uint32_t version; /* layout version */
    uint32_t kind;    /* model kind, enum it2_algo if below IT2_ALGO_COUNT */
    uint32_t shape;
    uint32_t length;  /* payload bytes */
};
void it2_blob_header_fields(const uint8_t header[IT2_BLOB_HEADER],
                            struct it2_blob_fields *out);

/* A checked header of the layout version, kind and shape of this build,
 * around exactly n payload bytes: IT2_OK, else IT2_E_VERSION. */
int it2_blob_header_match(const uint8_t header[IT2_BLOB_HEADER], enum it2_algo kind,
                          size_t n);

/* ---- Through the HAL's streaming pair (hal_params_write/read) ----
 * scratch is caller storage of cap >= IT2_BLOB_HEADER bytes for the
 * header, the trailer and the pieces the CRC is checked on (larger means
 * fewer HAL calls); the payload goes to and from storage in place. */

/* Store the blob of `kind` around n payload bytes. IT2_E_NOMEM when
 * scratch is too small, else the HAL's result. */
int it2_blob_save(enum it2_algo kind, const void *payload, size_t n,
                  uint8_t *scratch, size_t cap);

/* Load the newest stored copy that is whole and of this kind, shape and
 * size into payload, trying older copies (where the HAL keeps them) when
 * the newest is damaged or of another layout. payload is untouched
 * unless IT2_OK. Otherwise the newest copy's reason: IT2_E_NODATA
 * (nothing stored), IT2_E_CORRUPT, IT2_E_VERSION, or the HAL's error. */
int it2_blob_load(enum it2_algo kind, void *payload, size_t n,
                  uint8_t *scratch, size_t cap);

#endif /* IT2_BLOB_H */
