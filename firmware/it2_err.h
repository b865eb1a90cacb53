/* it2nav error codes: 0 on success, a negative value on failure, mirroring
 * errno meanings where one fits so `if (err < 0) return err;` propagates. */
#ifndef IT2_ERR_H
#define IT2_ERR_H

enum it2_err {
    IT2_OK = 0,
    IT2_E_IO = -5,          /* the HAL could not read or write */
    IT2_E_NOMEM = -12,      /* a caller buffer is too small */
    IT2_E_INVAL = -22,      /* an argument is out of its documented range */
    IT2_E_RANGE = -34,      /* a value is not finite or is out of range */
    IT2_E_NODATA = -61,     /* nothing to load (no stored parameters) */
    IT2_E_TIMEOUT = -62,    /* a peer did not answer in time */
    IT2_E_VERSION = -71,    /* a blob of another layout version */
    IT2_E_CORRUPT = -84,    /* a blob or message failed its checks */
    IT2_E_NOFIRE = -200,    /* type reduction: every firing upper bound is 0 */
    IT2_E_NOCONV = -201,    /* an iteration hit its bound (broken invariant) */
};

/* A short English name of err ("ok", "corrupt data", ...); never NULL. */
const char *it2_strerror(int err);

#endif /* IT2_ERR_H */
