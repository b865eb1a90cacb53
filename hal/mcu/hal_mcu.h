/* What the MCU binding offers beyond hal.h, for the firmware's main
 * (hal/mcu/main.c) and the test images: the run configuration sent by the
 * bridge, the end-of-run report, and the binding's counters. */
#ifndef HAL_MCU_H
#define HAL_MCU_H

#include <stdint.h>

#include "mcu_proto.h"

/* Announce the firmware (HELLO, repeated every second) and wait for the
 * bridge's CONFIG, taking the pieces of a parameter upload (PARAMS, each
 * answered with PARAMS_ACK) that may come first. Returns IT2_OK,
 * IT2_E_INVAL for a CONFIG with a field outside its range (call again to
 * wait for a better one), or IT2_E_TIMEOUT after timeout_ms (0: wait for
 * ever). After an upload began, hal_params_read gives that blob, whole
 * and checked, or fails: the upload's error, or IT2_E_NODATA when it is
 * not whole or an older copy is asked for. */
int hal_mcu_config_read(struct mcu_config *cfg, uint32_t timeout_ms);

/* Answer the CONFIG (READY): result 0, the run starts; else it is
 * refused (BYE follows). params: the parameters' load result. */
void hal_mcu_ready(int32_t result, int32_t params);

/* The binding's counters so far into the matching fields of *bye (frames,
 * repeats, stale, corrupt, ignored, stack_bytes, step_ticks_max,
 * clock_hz); the other fields are left alone. */
void hal_mcu_stats(struct mcu_bye *bye);

/* Send the end-of-run report: *bye, its result (0 or an IT2_E_* code)
 * and counters. */
void hal_mcu_bye(const struct mcu_bye *bye);

#endif /* HAL_MCU_H */
