/* What hal/host signs: each stdin line "KEY MESSAGE" (hex; KEY "-" for
 * none, as --insecure) is sealed by hal_host_seal under that key and
 * printed back in hex, its last 12 bytes (tag, crc) rewritten. For
 * check_tags.py, which holds the result against Python's hmac. */
#include <stdio.h>
#include <string.h>

#include "hal_host.h"

static int from_hex(const char *s, size_t len, unsigned char *out, size_t cap)
{
    if (len % 2 || len / 2 > cap) {
        return -1;
    }
    for (size_t i = 0; i < len / 2; i++) {
        unsigned v;
        if (sscanf(s + 2 * i, "%2x", &v) != 1) {
            return -1;
        }
        out[i] = (unsigned char)v;
    }
    return (int)(len / 2);
}

int main(void)
{
    static char line[4096];
    unsigned char key[HAL_HOST_KEY_BYTES], msg[1024];
    while (fgets(line, sizeof line, stdin)) {
        char *sp = strchr(line, ' ');
        if (!sp) {
            return 2;
        }
        int keyed = !(sp - line == 1 && line[0] == '-');
        if (keyed && from_hex(line, (size_t)(sp - line), key, sizeof key) != HAL_HOST_KEY_BYTES) {
            return 2;
        }
        char *m = sp + 1;
        int n = from_hex(m, strcspn(m, "\n"), msg, sizeof msg);
        if (n < 0 || hal_host_set_key(keyed ? key : NULL) < 0 || hal_host_seal(msg, n) < 0) {
            return 1;
        }
        for (int i = 0; i < n; i++) {
            printf("%02x", msg[i]);
        }
        putchar('\n');
    }
    return 0;
}
