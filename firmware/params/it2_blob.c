#include "params/it2_blob.h"

#include <string.h>

#include "common/it2_crc32.h"
#include "hal.h"
#include "it2_config.h"
#include "it2_err.h"

/* Sizes that change the meaning of a payload; a blob saved under other
 * sizes must not load. IT2_STREAMQ_HIDDEN is not among them: every other
 * width gives StreamQ's payload another length, which the blob checks
 * too, and adding it would change the shape of every blob already saved. */
static uint32_t it2_blob_shape(void)
{
    const uint32_t sizes[] = { IT2_N_IN, IT2_N_OUT, IT2_SETS, IT2_RULE_BASE,
                               FNN_SETS, FNN_RULE_BASE, MLP_HIDDEN };
    return it2_crc32(0u, sizes, sizeof sizes);
}

static void it2_put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static uint32_t it2_get32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

void it2_blob_header(enum it2_algo kind, size_t n, uint8_t out[IT2_BLOB_HEADER])
{
    it2_put32(out, IT2_BLOB_MAGIC);
    it2_put32(out + 4, IT2_BLOB_VERSION | ((uint32_t)kind << 16));
    it2_put32(out + 8, it2_blob_shape());
    it2_put32(out + 12, (uint32_t)n);
}

void it2_blob_trailer(uint32_t crc, uint8_t out[IT2_BLOB_TRAILER])
{
    it2_put32(out, crc);
}

int it2_blob_header_check(const uint8_t header[IT2_BLOB_HEADER], size_t len)
{
    if (len < IT2_BLOB_SIZE(0u) || it2_get32(header) != IT2_BLOB_MAGIC) {
        return IT2_E_CORRUPT;
    }
    size_t stored = it2_get32(header + 12);
    if (stored > len - IT2_BLOB_SIZE(0u) || len != IT2_BLOB_SIZE(stored)) {
        return IT2_E_CORRUPT;
    }
    return IT2_OK;
}

int it2_blob_trailer_check(const uint8_t trailer[IT2_BLOB_TRAILER], uint32_t crc)
{
    return it2_get32(trailer) == crc ? IT2_OK : IT2_E_CORRUPT;
}

void it2_blob_header_fields(const uint8_t header[IT2_BLOB_HEADER],
                            struct it2_blob_fields *out)
{
    uint32_t vk = it2_get32(header + 4);
    out->version = vk & 0xffffu;
    out->kind = vk >> 16;
    out->shape = it2_get32(header + 8);
    out->length = it2_get32(header + 12);
}

int it2_blob_header_match(const uint8_t header[IT2_BLOB_HEADER], enum it2_algo kind,
                          size_t n)
{
    if (it2_get32(header + 4) != (IT2_BLOB_VERSION | ((uint32_t)kind << 16)) ||
        it2_get32(header + 8) != it2_blob_shape() || it2_get32(header + 12) != n) {
        return IT2_E_VERSION;
    }
    return IT2_OK;
}

int it2_blob_write(enum it2_algo kind, const void *payload, size_t n,
                   uint8_t *out, size_t cap)
{
    size_t total = IT2_BLOB_SIZE(n);
    if (cap < total || total > 0x7fffffffu) {
        return IT2_E_NOMEM;
    }
    it2_blob_header(kind, n, out);
    memcpy(out + IT2_BLOB_HEADER, payload, n);
    it2_blob_trailer(it2_crc32(0u, out, total - IT2_BLOB_TRAILER),
                     out + total - IT2_BLOB_TRAILER);
    return (int)total;
}

int it2_blob_read(enum it2_algo kind, const uint8_t *blob, size_t len,
                  void *payload, size_t n)
{
    int err = it2_blob_header_check(blob, len);
    if (err == IT2_OK) {
        err = it2_blob_trailer_check(blob + len - IT2_BLOB_TRAILER,
                                     it2_crc32(0u, blob, len - IT2_BLOB_TRAILER));
    }
    if (err == IT2_OK) {
        err = it2_blob_header_match(blob, kind, n);
    }
    if (err == IT2_OK) {
        memcpy(payload, blob + IT2_BLOB_HEADER, n);
    }
    return err;
}

int it2_blob_save(enum it2_algo kind, const void *payload, size_t n,
                  uint8_t *scratch, size_t cap)
{
    size_t total = IT2_BLOB_SIZE(n);
    if (cap < IT2_BLOB_HEADER || total > 0x7fffffffu) {
        return IT2_E_NOMEM;
    }
    it2_blob_header(kind, n, scratch);
    uint32_t crc = it2_crc32(it2_crc32(0u, scratch, IT2_BLOB_HEADER), payload, n);
    int err = hal_params_write(total, 0u, scratch, IT2_BLOB_HEADER);
    if (err == IT2_OK) {
        err = hal_params_write(total, IT2_BLOB_HEADER, payload, n);
    }
    if (err == IT2_OK) {
        it2_blob_trailer(crc, scratch);
        err = hal_params_write(total, total - IT2_BLOB_TRAILER, scratch, IT2_BLOB_TRAILER);
    }
    return err;
}

/* One stored copy, checked whole (its CRC computed through scratch a
 * piece at a time) before a byte of it reaches payload. */
static int it2_blob_load_copy(unsigned copy, enum it2_algo kind, void *payload,
                              size_t n, uint8_t *scratch, size_t cap)
{
    uint8_t head[IT2_BLOB_HEADER];
    size_t len = 0;
    int err = hal_params_read(copy, 0u, head, sizeof head, &len); /* picks the copy */
    if (err == IT2_E_INVAL) {
        err = IT2_E_CORRUPT; /* shorter than a header */
    }
    if (err == IT2_OK) {
        err = it2_blob_header_check(head, len);
    }
    uint32_t crc = it2_crc32(0u, head, sizeof head);
    for (size_t off = sizeof head; err == IT2_OK && off < len - IT2_BLOB_TRAILER;) {
        size_t k = len - IT2_BLOB_TRAILER - off < cap ? len - IT2_BLOB_TRAILER - off : cap;
        err = hal_params_read(copy, off, scratch, k, &len);
        crc = it2_crc32(crc, scratch, k);
        off += k;
    }
    if (err == IT2_OK) {
        err = hal_params_read(copy, len - IT2_BLOB_TRAILER, scratch, IT2_BLOB_TRAILER, &len);
    }
    if (err == IT2_OK) {
        err = it2_blob_trailer_check(scratch, crc);
    }
    if (err == IT2_OK) {
        err = it2_blob_header_match(head, kind, n);
    }
    if (err == IT2_OK) {
        err = hal_params_read(copy, IT2_BLOB_HEADER, payload, n, &len);
    }
    return err;
}

/* Bindings keep one or two copies; the bound only guards against one
 * that never says IT2_E_NODATA. */
#define IT2_BLOB_COPIES_MAX 8u

int it2_blob_load(enum it2_algo kind, void *payload, size_t n,
                  uint8_t *scratch, size_t cap)
{
    if (cap < IT2_BLOB_HEADER) {
        return IT2_E_NOMEM;
    }
    int newest = IT2_E_NODATA;
    for (unsigned copy = 0; copy < IT2_BLOB_COPIES_MAX; copy++) {
        int err = it2_blob_load_copy(copy, kind, payload, n, scratch, cap);
        if (err == IT2_OK) {
            return IT2_OK;
        }
        if (copy == 0u) {
            newest = err;
        }
        if (err != IT2_E_CORRUPT && err != IT2_E_VERSION) {
            break; /* no older copy, or storage failing */
        }
    }
    return newest;
}
