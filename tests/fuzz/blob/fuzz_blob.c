/* libFuzzer target: the parameter-blob loader (firmware/params/it2_blob.c)
 * on arbitrary bytes: it2_blob_read against a reference check written
 * here (its own bitwise CRC-32), it2_blob_load through a fake HAL storage
 * of one or two copies against it2_blob_read, and it2_blob_write read back.
 *
 * Input: byte 0 flags (bits 0-1 the kind asked for, 0 = none; bits 2-3
 * the payload size asked for: IT2FNN-Q's, FNN-Q's, BP-Q's parameters or a
 * u16 from the input; bit 4 set magic, version and kind, shape and length
 * right; bit 5 set the CRC right; bit 6 a second, older copy in storage,
 * bit 7 that copy damaged), byte 1 the load's scratch size (16 + byte),
 * [u16 size], then the blob.
 *
 * Properties (it2_blob.h): it2_blob_read's result is exactly the
 * reference's (CORRUPT for a bad magic, size or CRC, then VERSION for
 * another version, kind, shape or payload size, else OK), the payload
 * untouched on error and the blob's on success; it2_blob_load on the same
 * bytes as the newest copy gives the same result and payload, or the older
 * copy's payload when the newest is refused as CORRUPT or VERSION and the
 * older is whole; a blob written is read back. */
#include "fuzz.h"
#include "hal.h"
#include "it2_err.h"
#include "net/fnn.h"
#include "net/it2fnn.h"
#include "net/mlp.h"
#include "params/it2_blob.h"

#define MAX_PAYLOAD 32768u /* > sizeof(struct fnn_params), 26 KB */
#define MAX_BLOB (MAX_PAYLOAD + IT2_BLOB_SIZE(0u))

/* ---- fake storage: hal_params_read as hal.h specifies it ---- */
static const uint8_t *copy_data[2];
static size_t copy_len[2];
static unsigned copies;
static int picked = -1;

int hal_params_read(unsigned copy, size_t off, void *piece, size_t n, size_t *total)
{
    if (copy >= copies) {
        return IT2_E_NODATA;
    }
    *total = copy_len[copy];
    if (off == 0u) {
        picked = (int)copy;
    } else if ((int)copy != picked) {
        return IT2_E_INVAL;
    }
    if (off > copy_len[copy] || n > copy_len[copy] - off) {
        return IT2_E_INVAL;
    }
    memcpy(piece, copy_data[copy] + off, n);
    return IT2_OK;
}

int hal_params_write(size_t total, size_t off, const void *piece, size_t n)
{
    (void)total;
    (void)off;
    (void)piece;
    (void)n;
    return IT2_E_IO;
}

/* ---- the reference ---- */
static uint32_t ref_crc32(const uint8_t *p, size_t n)
{
    uint32_t crc = 0xffffffffu;
    for (size_t i = 0; i < n; i++) {
        crc ^= p[i];
        for (int b = 0; b < 8; b++) {
            crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
        }
    }
    return ~crc;
}

static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static void put32(uint8_t *p, uint32_t v)
{
    for (int b = 0; b < 4; b++) {
        p[b] = (uint8_t)(v >> (8 * b));
    }
}

/* The shape word of this build: from a header the firmware writes. */
static uint32_t shape(void)
{
    uint8_t h[IT2_BLOB_HEADER];
    it2_blob_header(IT2_ALGO_IT2FNN_Q, 0u, h);
    return get32(h + 8);
}

static int ref_read(unsigned kind, const uint8_t *b, size_t len, size_t n)
{
    if (len < 20u || get32(b) != IT2_BLOB_MAGIC) {
        return IT2_E_CORRUPT;
    }
    uint32_t stored = get32(b + 12);
    if ((uint64_t)len != (uint64_t)stored + 20u) {
        return IT2_E_CORRUPT;
    }
    if (ref_crc32(b, len - 4u) != get32(b + len - 4u)) {
        return IT2_E_CORRUPT;
    }
    if (get32(b + 4) != (1u | (kind << 16)) || get32(b + 8) != shape() || stored != n) {
        return IT2_E_VERSION;
    }
    return IT2_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t blob[MAX_BLOB], older[MAX_BLOB], scratch[16u + 256u];
    static uint8_t p1[MAX_PAYLOAD], p2[MAX_PAYLOAD], sentinel[MAX_PAYLOAD];
    static const size_t sizes[3] = { sizeof(struct it2fnn_params), sizeof(struct fnn_params),
                                     sizeof(struct mlp_params) };
    struct fuzz_in in = { data, size };
    uint8_t flags = fuzz_u8(&in);
    unsigned kind = flags & 3u;
    unsigned nsel = (flags >> 2) & 3u;
    size_t cap = 16u + fuzz_u8(&in);
    size_t n = nsel < 3u ? sizes[nsel] : fuzz_u16(&in) % MAX_PAYLOAD;
    size_t len = in.n < MAX_BLOB ? in.n : MAX_BLOB;
    int err, want;

    memcpy(blob, in.p, len);
    if ((flags & 0x10u) && len >= 20u) {
        put32(blob, IT2_BLOB_MAGIC);
        put32(blob + 4, 1u | (kind << 16));
        put32(blob + 8, shape());
        put32(blob + 12, (uint32_t)(len - 20u));
    }
    if ((flags & 0x20u) && len >= 4u) {
        put32(blob + len - 4u, ref_crc32(blob, len - 4u));
    }

    /* it2_blob_read against the reference */
    memset(sentinel, 0x5A, n);
    memcpy(p1, sentinel, n);
    err = it2_blob_read((enum it2_algo)kind, blob, len, p1, n);
    want = ref_read(kind, blob, len, n);
    FUZZ_CHECK(err == want, "it2_blob_read %d, reference %d (len %zu, n %zu)", err, want, len,
               n);
    if (err == IT2_OK) {
        FUZZ_CHECK(memcmp(p1, blob + IT2_BLOB_HEADER, n) == 0, "payload is not the blob's");
    } else {
        FUZZ_CHECK(memcmp(p1, sentinel, n) == 0, "payload written on error %d", err);
    }

    /* it2_blob_load: the same bytes as the newest copy, maybe an older one */
    size_t olen = 0;
    if (flags & 0x40u) {
        int w = it2_blob_write((enum it2_algo)kind, data, n < size ? n : size, older,
                               sizeof older);
        FUZZ_CHECK(w > 0, "it2_blob_write: %d", w);
        olen = (size_t)w;
        if (flags & 0x80u) {
            older[olen / 2] ^= 0x01u;
        }
    }
    copy_data[0] = blob;
    copy_len[0] = len;
    copy_data[1] = older;
    copy_len[1] = olen;
    copies = (flags & 0x40u) ? 2u : 1u;
    picked = -1;
    memcpy(p2, sentinel, n);
    int lerr = it2_blob_load((enum it2_algo)kind, p2, n, scratch, cap);
    int oerr = copies == 2u ? ref_read(kind, older, olen, n) : IT2_E_NODATA;
    if (err == IT2_OK) {
        FUZZ_CHECK(lerr == IT2_OK && memcmp(p2, p1, n) == 0,
                   "it2_blob_load %d where it2_blob_read took the blob", lerr);
    } else if ((err == IT2_E_CORRUPT || err == IT2_E_VERSION) && oerr == IT2_OK) {
        FUZZ_CHECK(lerr == IT2_OK && memcmp(p2, older + IT2_BLOB_HEADER, n) == 0,
                   "it2_blob_load %d: the older copy not taken (newest %d)", lerr, err);
    } else {
        FUZZ_CHECK(lerr == err, "it2_blob_load %d, it2_blob_read %d", lerr, err);
        FUZZ_CHECK(memcmp(p2, sentinel, n) == 0, "it2_blob_load wrote the payload on %d",
                   lerr);
    }

    /* what is written is read back */
    {
        size_t m = n < in.n ? n : in.n;
        int w = it2_blob_write((enum it2_algo)kind, in.p, m, older, sizeof older);
        FUZZ_CHECK(w == (int)IT2_BLOB_SIZE(m), "it2_blob_write: %d", w);
        err = it2_blob_read((enum it2_algo)kind, older, (size_t)w, p1, m);
        FUZZ_CHECK(err == IT2_OK && memcmp(p1, in.p, m) == 0, "write then read: %d", err);
        FUZZ_CHECK(it2_blob_write((enum it2_algo)kind, in.p, m, older, (size_t)w - 1u) ==
                       IT2_E_NOMEM,
                   "it2_blob_write past its capacity");
    }
    return 0;
}

/* Seeds: a blob of each model's parameters as the firmware initialises
 * them, one of another kind, one truncated, one with a bad CRC, an
 * empty one, and two-copy loads. */
static size_t seed(uint8_t *out, uint8_t flags, uint8_t scratch, unsigned kind,
                   const void *payload, size_t n)
{
    out[0] = flags;
    out[1] = scratch;
    int w = it2_blob_write((enum it2_algo)kind, payload, n, out + 2, MAX_BLOB);
    return 2u + (size_t)w;
}

int LLVMFuzzerInitialize(int *argc, char ***argv);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *dir = getenv("FUZZ_WRITE_SEEDS");
    static uint8_t out[MAX_BLOB + 2];
    static struct it2fnn net;
    static struct fnn fnet;
    static struct mlp mnet;
    struct it2_rng rng;
    size_t w;

    (void)argc;
    (void)argv;
    if (dir == NULL) {
        return 0;
    }
    it2_rng_seed(&rng, 1);
    it2fnn_init(&net, &rng);
    fnn_init(&fnet, IT2_ALGO_FNN_Q, &rng);
    mlp_init(&mnet, &rng);
    w = seed(out, 1u | (0u << 2), 240, IT2_ALGO_IT2FNN_Q, &net.p, sizeof net.p);
    fuzz_write_seed(dir, "it2fnn-q", out, w);
    w = seed(out, 2u | (1u << 2), 0, IT2_ALGO_FNN_Q, &fnet.p, sizeof fnet.p);
    fuzz_write_seed(dir, "fnn-q", out, w);
    w = seed(out, 3u | (2u << 2), 7, IT2_ALGO_BP_Q, &mnet.p, sizeof mnet.p);
    fuzz_write_seed(dir, "bp-q", out, w);
    w = seed(out, 3u | (0u << 2), 64, IT2_ALGO_IT2FNN_Q, &net.p, sizeof net.p);
    fuzz_write_seed(dir, "other-kind", out, w);
    w = seed(out, 1u | (0u << 2) | 0x40u, 3, IT2_ALGO_IT2FNN_Q, &net.p, sizeof net.p);
    out[100] ^= 0x80u;
    fuzz_write_seed(dir, "bad-crc-older-copy", out, w);
    w = seed(out, 3u | (2u << 2) | 0xC0u, 0, IT2_ALGO_BP_Q, &mnet.p, sizeof mnet.p);
    fuzz_write_seed(dir, "truncated-older-damaged", out, w - 9u);
    out[0] = 1u | (3u << 2) | 0x30u;
    out[1] = 0;
    out[2] = 8;
    out[3] = 0;
    memset(out + 4, 0, 28);
    fuzz_write_seed(dir, "fixed-up-8", out, 32);
    w = seed(out, 1u | (3u << 2), 0, IT2_ALGO_IT2FNN_Q, &net.p, 0);
    fuzz_write_seed(dir, "empty", out, w);
    exit(0);
}
