/* Parameter blobs: CRC-32, round trip, and refusal of anything damaged;
 * the same blob streamed through the HAL's piece calls (hal_fake). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "common/it2_crc32.h"
#include "hal_fake.h"
#include "it2_err.h"
#include "app/it2_models.h"
#include "params/it2_blob.h"

struct payload { float a[37]; };

static uint8_t buf[IT2_BLOB_SIZE(sizeof(struct payload))];

static int write_sample(struct payload *p)
{
    for (int i = 0; i < 37; i++) {
        p->a[i] = 0.25f * (float)i - 3.0f;
    }
    return it2_blob_write(IT2_ALGO_IT2FNN_Q, p, sizeof *p, buf, sizeof buf);
}

static void test_crc32_matches_the_standard_check_value(void **state)
{
    assert_int_equal(it2_crc32(0u, "123456789", 9), 0xCBF43926u);
    uint32_t part = it2_crc32(0u, "1234", 4);
    assert_int_equal(it2_crc32(part, "56789", 5), 0xCBF43926u);
}

static void test_blob_round_trips_its_payload(void **state)
{
    struct payload p, q;
    memset(&q, 0, sizeof q);
    assert_int_equal(write_sample(&p), (int)sizeof buf);
    assert_int_equal(it2_blob_read(IT2_ALGO_IT2FNN_Q, buf, sizeof buf, &q, sizeof q), IT2_OK);
    assert_memory_equal(&p, &q, sizeof p);
}

static void test_blob_write_refuses_a_small_buffer(void **state)
{
    struct payload p = {{0}};
    assert_int_equal(it2_blob_write(IT2_ALGO_IT2FNN_Q, &p, sizeof p, buf, sizeof buf - 1),
                     IT2_E_NOMEM);
}

static void test_blob_with_any_flipped_bit_is_corrupt_and_payload_untouched(void **state)
{
    struct payload p, q;
    write_sample(&p);
    for (size_t byte = 0; byte < sizeof buf; byte++) {
        buf[byte] ^= 0x10u;
        memset(&q, 0x5a, sizeof q);
        int err = it2_blob_read(IT2_ALGO_IT2FNN_Q, buf, sizeof buf, &q, sizeof q);
        assert_true(err == IT2_E_CORRUPT);
        for (size_t i = 0; i < sizeof q; i++) {
            assert_int_equal(((uint8_t *)&q)[i], 0x5a);
        }
        buf[byte] ^= 0x10u;
    }
}

static void test_truncated_blob_is_corrupt(void **state)
{
    struct payload p, q;
    write_sample(&p);
    for (size_t len = 0; len < sizeof buf; len += 7) {
        assert_int_equal(it2_blob_read(IT2_ALGO_IT2FNN_Q, buf, len, &q, sizeof q), IT2_E_CORRUPT);
    }
}

static void test_blob_of_another_model_kind_is_refused(void **state)
{
    struct payload p, q;
    write_sample(&p);
    assert_int_equal(it2_blob_read(IT2_ALGO_BP_Q, buf, sizeof buf, &q, sizeof q), IT2_E_VERSION);
}

static void test_a_header_reads_back_the_kind_layout_and_length_written(void **state)
{
    uint8_t h[IT2_BLOB_HEADER];
    struct it2_blob_fields f;
    it2_blob_header(IT2_ALGO_BP_Q, 680u, h);
    it2_blob_header_fields(h, &f);
    assert_int_equal(f.kind, IT2_ALGO_BP_Q);
    assert_int_equal(f.version, IT2_BLOB_VERSION);
    assert_int_equal(f.length, 680u);
    assert_int_equal(it2_blob_header_match(h, IT2_ALGO_BP_Q, 680u), IT2_OK);
    f.shape ^= 1u; /* a header of another shape no longer matches */
    h[8] = (uint8_t)f.shape;
    assert_int_equal(it2_blob_header_match(h, IT2_ALGO_BP_Q, 680u), IT2_E_VERSION);
}

static void test_blob_of_another_payload_size_is_refused(void **state)
{
    struct payload p, q;
    write_sample(&p);
    assert_int_equal(it2_blob_read(IT2_ALGO_IT2FNN_Q, buf, sizeof buf, &q, sizeof q - 4),
                     IT2_E_VERSION);
}

/* A network's own parameters through a blob of its kind: FNN-Q81's come
 * back whole, and neither it nor FNN-Q (same storage, same payload size)
 * takes the other's. */
static void test_fnn_q81_parameters_round_trip_and_fnn_q_refuses_them(void **state)
{
    static uint8_t blob[IT2_BLOB_SIZE(IT2_MODELS_MAX_BLOB)];
    static uint8_t saved[IT2_MODELS_MAX_BLOB];
    struct it2_model m;
    assert_int_equal(it2_models_create(IT2_ALGO_FNN_Q81, 5u, &m), IT2_OK);
    assert_int_equal(m.algo, IT2_ALGO_FNN_Q81);
    memcpy(saved, m.params, m.params_size);
    int n = it2_blob_write(m.algo, m.params, m.params_size, blob, sizeof blob);
    assert_true(n > 0);
    memset(m.params, 0, m.params_size);
    assert_int_equal(it2_blob_read(IT2_ALGO_FNN_Q81, blob, (size_t)n, m.params, m.params_size),
                     IT2_OK);
    assert_memory_equal(saved, m.params, m.params_size);
    assert_int_equal(it2_blob_read(IT2_ALGO_FNN_Q, blob, (size_t)n, m.params, m.params_size),
                     IT2_E_VERSION);
    assert_int_equal(it2_models_create(IT2_ALGO_FNN_Q, 5u, &m), IT2_OK);
    n = it2_blob_write(m.algo, m.params, m.params_size, blob, sizeof blob);
    assert_true(n > 0);
    assert_int_equal(it2_blob_read(IT2_ALGO_FNN_Q81, blob, (size_t)n, m.params, m.params_size),
                     IT2_E_VERSION);
}

/* StreamQ's parameters, trained (weights and its input and return
 * statistics), through a blob of its kind into a network of another seed:
 * it gives the same Q as the one they came from; IT2FNN-Q, which shares
 * its storage, does not take the blob. */
static void test_stream_q_parameters_round_trip_to_the_same_q(void **state)
{
    static uint8_t blob[IT2_BLOB_SIZE(IT2_MODELS_MAX_BLOB)];
    static uint8_t saved[IT2_MODELS_MAX_BLOB];
    const float x[IT2_N_IN] = {0.3f, 0.7f, 0.2f, -0.4f};
    float q0[IT2_N_OUT], q1[IT2_N_OUT], e;
    struct it2_model m;
    assert_int_equal(it2_models_create(IT2_ALGO_STREAM_Q, 5u, &m), IT2_OK);
    assert_int_equal(m.algo, IT2_ALGO_STREAM_Q);
    for (int i = 0; i < 20; i++) {
        const float xi[IT2_N_IN] = {0.05f * (float)i, 0.5f, 0.9f - 0.02f * (float)i, 0.1f};
        const struct it2_transition t = {xi, (unsigned)i % IT2_N_OUT, 0.1f, 0.9f, 0.2f, 0, 0};
        assert_int_equal(m.update(m.net, &t, &e), IT2_OK);
    }
    assert_int_equal(m.forward(m.net, x, q0), IT2_OK);
    memcpy(saved, m.params, m.params_size);
    int n = it2_blob_write(m.algo, m.params, m.params_size, blob, sizeof blob);
    assert_true(n > 0);
    assert_int_equal(it2_models_create(IT2_ALGO_STREAM_Q, 6u, &m), IT2_OK);
    assert_int_equal(it2_blob_read(IT2_ALGO_STREAM_Q, blob, (size_t)n, m.params, m.params_size),
                     IT2_OK);
    m.params_written(m.net);
    assert_memory_equal(saved, m.params, m.params_size);
    assert_int_equal(m.forward(m.net, x, q1), IT2_OK);
    assert_memory_equal(q0, q1, sizeof q0);
    assert_int_equal(it2_models_create(IT2_ALGO_IT2FNN_Q, 5u, &m), IT2_OK);
    assert_int_equal(it2_blob_read(IT2_ALGO_IT2FNN_Q, blob, (size_t)n, m.params, m.params_size),
                     IT2_E_VERSION);
}

/* ---- streamed through the HAL ---- */

static int reset_fake(void **state)
{
    hal_fake_reset();
    return 0;
}

static void test_streamed_save_stores_the_bytes_of_the_whole_blob_writer(void **state)
{
    struct payload p;
    uint8_t scratch[IT2_BLOB_HEADER];
    size_t n = 0;
    assert_int_equal(write_sample(&p), (int)sizeof buf);
    assert_int_equal(it2_blob_save(IT2_ALGO_IT2FNN_Q, &p, sizeof p, scratch, sizeof scratch),
                     IT2_OK);
    const uint8_t *stored = hal_fake_params(&n);
    assert_int_equal(n, sizeof buf);
    assert_memory_equal(stored, buf, sizeof buf);
    /* header, the payload from where it lies, trailer: never a whole copy */
    assert_int_equal(hal_fake_params_pieces(), 3);
}

static void test_streamed_save_refuses_scratch_smaller_than_a_header(void **state)
{
    struct payload p = {{0}};
    uint8_t scratch[IT2_BLOB_HEADER];
    assert_int_equal(it2_blob_save(IT2_ALGO_IT2FNN_Q, &p, sizeof p, scratch, sizeof scratch - 1),
                     IT2_E_NOMEM);
    assert_int_equal(it2_blob_load(IT2_ALGO_IT2FNN_Q, &p, sizeof p, scratch, sizeof scratch - 1),
                     IT2_E_NOMEM);
}

static void test_streamed_load_round_trips_through_any_scratch_size(void **state)
{
    struct payload p, q;
    uint8_t scratch[200];
    write_sample(&p);
    assert_int_equal(it2_blob_save(IT2_ALGO_IT2FNN_Q, &p, sizeof p, scratch, sizeof scratch),
                     IT2_OK);
    for (size_t cap = IT2_BLOB_HEADER; cap <= sizeof scratch; cap += 13) {
        memset(&q, 0, sizeof q);
        assert_int_equal(it2_blob_load(IT2_ALGO_IT2FNN_Q, &q, sizeof q, scratch, cap), IT2_OK);
        assert_memory_equal(&p, &q, sizeof p);
    }
}

static void test_streamed_load_of_nothing_stored_is_nodata(void **state)
{
    struct payload q;
    uint8_t scratch[IT2_BLOB_HEADER];
    assert_int_equal(it2_blob_load(IT2_ALGO_IT2FNN_Q, &q, sizeof q, scratch, sizeof scratch),
                     IT2_E_NODATA);
}

/* Every bit of the stored blob flipped in turn: refused, and the payload
 * keeps what it had (nothing of the damaged copy reaches it). */
static void test_streamed_load_refuses_any_flipped_bit_and_leaves_the_payload(void **state)
{
    struct payload p, q;
    uint8_t scratch[32];
    size_t n = 0;
    write_sample(&p);
    it2_blob_save(IT2_ALGO_IT2FNN_Q, &p, sizeof p, scratch, sizeof scratch);
    uint8_t *stored = hal_fake_params(&n);
    for (size_t bit = 0; bit < 8 * n; bit++) {
        stored[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        memset(&q, 0x5a, sizeof q);
        int err = it2_blob_load(IT2_ALGO_IT2FNN_Q, &q, sizeof q, scratch, sizeof scratch);
        /* a flip in the length field changes the size the CRC covers */
        assert_true(err == IT2_E_CORRUPT);
        for (size_t i = 0; i < sizeof q; i++) {
            assert_int_equal(((uint8_t *)&q)[i], 0x5a);
        }
        stored[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    }
}

static void test_streamed_load_refuses_another_layout_version_kind_or_size(void **state)
{
    struct payload p, q;
    uint8_t scratch[32];
    size_t n = 0;
    write_sample(&p);
    it2_blob_save(IT2_ALGO_IT2FNN_Q, &p, sizeof p, scratch, sizeof scratch);
    /* A blob of layout version 2 with its own CRC right: whole, but not ours. */
    uint8_t *stored = hal_fake_params(&n);
    stored[4] = 2u;
    uint32_t crc = it2_crc32(0u, stored, n - IT2_BLOB_TRAILER);
    memcpy(stored + n - IT2_BLOB_TRAILER, &crc, sizeof crc); /* little-endian host */
    memset(&q, 0x5a, sizeof q);
    assert_int_equal(it2_blob_load(IT2_ALGO_IT2FNN_Q, &q, sizeof q, scratch, sizeof scratch),
                     IT2_E_VERSION);
    assert_int_equal(((uint8_t *)&q)[0], 0x5a);
    it2_blob_save(IT2_ALGO_IT2FNN_Q, &p, sizeof p, scratch, sizeof scratch);
    assert_int_equal(it2_blob_load(IT2_ALGO_BP_Q, &q, sizeof q, scratch, sizeof scratch),
                     IT2_E_VERSION);
    assert_int_equal(it2_blob_load(IT2_ALGO_IT2FNN_Q, &q, sizeof q - 4, scratch, sizeof scratch),
                     IT2_E_VERSION);
}

static void test_a_streamed_store_cut_short_leaves_the_blob_before(void **state)
{
    struct payload p, q, r;
    uint8_t scratch[32];
    write_sample(&p);
    it2_blob_save(IT2_ALGO_IT2FNN_Q, &p, sizeof p, scratch, sizeof scratch);
    memset(&r, 0x11, sizeof r);
    it2_blob_header(IT2_ALGO_IT2FNN_Q, sizeof r, scratch);
    assert_int_equal(hal_params_write(IT2_BLOB_SIZE(sizeof r), 0, scratch, IT2_BLOB_HEADER), IT2_OK);
    assert_int_equal(hal_params_write(IT2_BLOB_SIZE(sizeof r), IT2_BLOB_HEADER, &r, 10), IT2_OK);
    /* ... and the rest never comes */
    assert_int_equal(it2_blob_load(IT2_ALGO_IT2FNN_Q, &q, sizeof q, scratch, sizeof scratch), IT2_OK);
    assert_memory_equal(&p, &q, sizeof p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc32_matches_the_standard_check_value),
        cmocka_unit_test(test_blob_round_trips_its_payload),
        cmocka_unit_test(test_blob_write_refuses_a_small_buffer),
        cmocka_unit_test(test_a_header_reads_back_the_kind_layout_and_length_written),
        cmocka_unit_test(test_blob_with_any_flipped_bit_is_corrupt_and_payload_untouched),
        cmocka_unit_test(test_truncated_blob_is_corrupt),
        cmocka_unit_test(test_blob_of_another_model_kind_is_refused),
        cmocka_unit_test(test_blob_of_another_payload_size_is_refused),
        cmocka_unit_test(test_fnn_q81_parameters_round_trip_and_fnn_q_refuses_them),
        cmocka_unit_test(test_stream_q_parameters_round_trip_to_the_same_q),
        cmocka_unit_test_setup(test_streamed_save_stores_the_bytes_of_the_whole_blob_writer, reset_fake),
        cmocka_unit_test_setup(test_streamed_save_refuses_scratch_smaller_than_a_header, reset_fake),
        cmocka_unit_test_setup(test_streamed_load_round_trips_through_any_scratch_size, reset_fake),
        cmocka_unit_test_setup(test_streamed_load_of_nothing_stored_is_nodata, reset_fake),
        cmocka_unit_test_setup(test_streamed_load_refuses_any_flipped_bit_and_leaves_the_payload, reset_fake),
        cmocka_unit_test_setup(test_streamed_load_refuses_another_layout_version_kind_or_size, reset_fake),
        cmocka_unit_test_setup(test_a_streamed_store_cut_short_leaves_the_blob_before, reset_fake),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
