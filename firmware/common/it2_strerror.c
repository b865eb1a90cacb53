#include "it2_err.h"

const char *it2_strerror(int err)
{
    switch (err) {
    case IT2_OK: return "ok";
    case IT2_E_IO: return "input/output error";
    case IT2_E_NOMEM: return "buffer too small";
    case IT2_E_INVAL: return "invalid argument";
    case IT2_E_RANGE: return "value not finite or out of range";
    case IT2_E_NODATA: return "nothing stored";
    case IT2_E_TIMEOUT: return "peer timed out";
    case IT2_E_VERSION: return "other version, kind or shape";
    case IT2_E_CORRUPT: return "corrupt data";
    case IT2_E_NOFIRE: return "no rule fires";
    case IT2_E_NOCONV: return "iteration bound reached";
    default: return "unknown error";
    }
}
