/* ARM semihosting (BKPT 0xAB on M-profile): output and exit status to
 * the debugger or emulator. Only for images run under one (QEMU with
 * -semihosting-config enable=on): on a bare core with no debugger the
 * BKPT faults. */
#ifndef SEMIHOST_H
#define SEMIHOST_H

/* Write a NUL-terminated string (SYS_WRITE0). */
void semihost_write0(const char *s);

/* End the program with exit status code (SYS_EXIT_EXTENDED, which QEMU
 * passes through as its own exit status). */
void semihost_exit(int code) __attribute__((noreturn));

#endif /* SEMIHOST_H */
