/* CRC-32 (IEEE 802.3, reflected 0xEDB88320, as zlib's crc32). */
#ifndef IT2_CRC32_H
#define IT2_CRC32_H

#include <stddef.h>
#include <stdint.h>

/* Continue a CRC over n more bytes; start with crc = 0. */
uint32_t it2_crc32(uint32_t crc, const void *data, size_t n);

#endif /* IT2_CRC32_H */
