/* The CMSDK APB watchdog of mps2-an386, and why the board last started.
 *
 * QEMU 7.2 models the watchdog at 0x40008000 on SYSCLK (25 MHz) with its
 * interrupt on the NMI: the first expiry raises the interrupt, the second
 * (one more period unkicked) resets the machine, which QEMU does by
 * default (-action watchdog=reset): RAM and the emulated flash keep their
 * contents, the ELF's sections are loaded again. So a hang is reset
 * within two periods of the last kick.
 *
 * Nothing in this board's registers says why it reset, so RAM does: a
 * word the startup code leaves alone (.noinit) reads MPS2_BOOTED after any
 * start but the first (QEMU starts with RAM zeroed; after a real power
 * loss it would hold anything, and matches by a 2^-32 chance), and the
 * NMI marks the reset to come as the watchdog's. */
#include "board.h"
#include "hal.h"
#include "mps2.h"

void NMI_Handler(void);
void mps2_fault(void);

#define MPS2_BOOTED 0x544F4F42u   /* "BOOT" */
#define MPS2_BY_WATCHDOG 0x474F4457u /* "WDOG" */

static BOARD_NOINIT volatile uint32_t mps2_boot[2]; /* MPS2_BOOTED, why */
static int mps2_cause;
static uint8_t mps2_wdog_on;

void mps2_reset_cause_init(void)
{
    if (mps2_boot[0] != MPS2_BOOTED) {
        mps2_cause = BOARD_RESET_POWER;
    } else {
        mps2_cause = mps2_boot[1] == MPS2_BY_WATCHDOG ? BOARD_RESET_WATCHDOG : BOARD_RESET_OTHER;
    }
    mps2_boot[0] = MPS2_BOOTED;
    mps2_boot[1] = 0u;
}

int board_reset_cause(void)
{
    return mps2_cause;
}

void board_watchdog_start(uint32_t timeout_ms)
{
    WDOG_LOCK = WDOG_UNLOCK;
    WDOG_LOAD = timeout_ms * (MPS2_SYSCLK_HZ / 1000u);
    WDOG_CTRL = WDOG_CTRL_INTEN | WDOG_CTRL_RESEN;
    WDOG_LOCK = 0u; /* a stray write cannot stop it now */
    mps2_wdog_on = 1;
}

/* Clearing the interrupt reloads the counter. */
void board_watchdog_kick(void)
{
    if (mps2_wdog_on) {
        WDOG_LOCK = WDOG_UNLOCK;
        WDOG_INTCLR = 1u;
        WDOG_LOCK = 0u;
    }
}

/* The first expiry: the core is stuck somewhere that does not kick. Mark
 * why, stop the motors, and wait for the reset one period later. Any
 * other NMI is a fault.
 * The stop is hal_motors_stop's COMMAND of zero speeds (seq -1) on the
 * bridge's line: bytes the binding encoded at hal_init, sent as they are
 * (a few words of stack), so it reads nothing the stuck code may be
 * halfway through changing, and the stuck code never resumes to send
 * another command after it. No frame of that code can be
 * half sent here: a frame takes milliseconds of its putc and nothing
 * else, so only a putc whose transmitter never empties stays in one for a
 * period, and then this stop cannot leave either (the reset still
 * comes). The cause is marked first, so a stop that hangs so keeps it. */
void NMI_Handler(void)
{
    if (!(WDOG_RIS & 1u)) {
        mps2_fault();
    }
    mps2_boot[1] = MPS2_BY_WATCHDOG;
    hal_motors_stop();
    for (;;) {
    }
}
